// The runtime's table lookups under random queries, shared by bench_runtime
// (the simulators' double build of the runtime) and ecu/bench_runtime_ecu
// (the ECU's float build): the same queries, seed and table shapes, so the
// two builds' figures compare. Header only: each program compiles it against
// its own cf_real (runtime/cf_real.h).
#pragma once

#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

#include "cf_table.h"

namespace cf::bench {

// cf_table2_lookup of `t` at random queries over (and a little beyond) the
// regen table: SOC -5..105 %, 0..9000 rpm.
inline void lookup_table2(benchmark::State& state, const cf_table2& t) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> soc(-5.0f, 105.0f), rpm(0.0f, 9000.0f);
  constexpr std::size_t kN = 4096;
  std::vector<float> qs(kN), qr(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    qs[i] = soc(rng);
    qr[i] = rpm(rng);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cf_table2_lookup(&t, qs[i], qr[i]));
    i = (i + 1) & (kN - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// cf_table3_lookup: `t2` stacked over 3 battery temperatures (0, 25, 41 degC;
// each plane t2 scaled, so the values differ), queries as above and
// -10 .. 50 degC.
inline void lookup_table3(benchmark::State& state, const cf_table2& t2) {
  static const std::vector<float> temps = {0.0f, 25.0f, 41.0f};
  std::vector<float> w;
  const std::size_t plane = t2.x.n * t2.y.n;
  for (std::size_t k = 0; k < temps.size(); ++k)
    for (std::size_t i = 0; i < plane; ++i) w.push_back(t2.z[i] * (0.6f + 0.2f * static_cast<float>(k)));
  cf_table3 t;
  if (cf_table3_bind(&t, temps.data(), temps.size(), t2.x.x, t2.x.n, t2.y.x, t2.y.n, w.data(), w.size()) != CF_OK)
    state.SkipWithError("cf_table3_bind refused the stacked table");
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> temp(-10.0f, 50.0f), soc(-5.0f, 105.0f), rpm(0.0f, 9000.0f);
  constexpr std::size_t kN = 4096;
  std::vector<float> qt(kN), qs(kN), qr(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    qt[i] = temp(rng);
    qs[i] = soc(rng);
    qr[i] = rpm(rng);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cf_table3_lookup(&t, qt[i], qs[i], qr[i]));
    i = (i + 1) & (kN - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace cf::bench
