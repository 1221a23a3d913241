// The runtime's lookups as an ECU runs them (issue 7 target >= 100 M
// lookups/s for cf_table2, issue 21 >= 50 M/s for cf_table3): the runtime
// compiled as an ECU compiles it (cf_real = float, no CF_REAL_DOUBLE; the
// simulators link the double build, whose lookups bench_runtime measures),
// over the ECU's table as flashed, tables/ev_thesis.h (21 x 171).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "cf_table.h"
#include "ev_thesis.h"

static_assert(sizeof(cf_real) == sizeof(float), "the ECU build computes in float");

namespace {

const cf_table2& regen() {
  static const cf_table2 t = [] {
    cf_table2 x;
    if (cf_table2_bind(&x, ev_thesis_soc_pct, EV_THESIS_SOC_PCT_N, ev_thesis_motor_speed_rpm,
                       EV_THESIS_MOTOR_SPEED_RPM_N, ev_thesis_regen_torque_opt_Nm,
                       EV_THESIS_SOC_PCT_N * EV_THESIS_MOTOR_SPEED_RPM_N) != CF_OK)
      throw std::runtime_error("cf_table2_bind refused tables/ev_thesis.h");
    return x;
  }();
  return t;
}

// Random queries over (and a little beyond) the table: SOC -5..105 %, 0..9000 rpm.
void BM_EcuLookupRegenTable(benchmark::State& state) {
  const cf_table2& t = regen();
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
BENCHMARK(BM_EcuLookupRegenTable);

// cf_table3: the table stacked over 3 battery temperatures (0, 25, 41 degC;
// each plane the table scaled), queries as above and -10 .. 50 degC.
void BM_EcuLookupRegenTable3(benchmark::State& state) {
  const cf_table2& t2 = regen();
  static const std::vector<float> temps = {0.0f, 25.0f, 41.0f};
  static std::vector<float> w;
  const std::size_t plane = t2.x.n * t2.y.n;
  if (w.empty())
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
BENCHMARK(BM_EcuLookupRegenTable3);

}  // namespace
