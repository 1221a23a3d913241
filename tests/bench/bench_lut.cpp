// Table lookup throughput: cf::Lut2::clamped on uniform and non-uniform axes,
// and the C runtime's cf_lut2. Target: >= 1e8 Lut2 lookups/s on uniform axes
// (Release). Query points are drawn once, before timing, inside the grid.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "cf_lut.h"
#include "core/lut.hpp"

namespace {

constexpr std::size_t kQueries = 4096;

// 21 x 171: 0:5:100 (e.g. pedal %) by 0:50:8500 (motor speed, rpm).
cf::Axis x_uniform() { return cf::Axis::range(0, 100, 5, "pedal_pct"); }
cf::Axis y_uniform() { return cf::Axis::range(0, 8500, 50, "speed_rpm"); }

// Same sizes and spans, breakpoints denser near the low end (x^1.5 spacing).
cf::Axis graded(double span, std::size_t n, const char* what) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = span * std::pow(static_cast<double>(i) / static_cast<double>(n - 1), 1.5);
  return cf::Axis(std::move(v), what);
}

cf::Lut2 make_table(cf::Axis x, cf::Axis y) {
  std::vector<double> z;
  for (double xi : x.values())
    for (double yj : y.values()) z.push_back(std::sin(0.03 * xi) * std::cos(3e-4 * yj) * 200.0 + 0.01 * xi * yj);
  return cf::Lut2(std::move(x), std::move(y), std::move(z), "bench_map");
}

struct Queries {
  std::vector<double> x, y;
};
Queries make_queries(const cf::Lut2& t) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> dx(t.x().front(), t.x().back()), dy(t.y().front(), t.y().back());
  Queries q;
  for (std::size_t k = 0; k < kQueries; ++k) {
    q.x.push_back(dx(rng));
    q.y.push_back(dy(rng));
  }
  return q;
}

void run_lut2(benchmark::State& state, const cf::Lut2& t) {
  const Queries q = make_queries(t);
  for (auto _ : state) {
    for (std::size_t k = 0; k < kQueries; ++k) benchmark::DoNotOptimize(t.clamped(q.x[k], q.y[k]));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(kQueries));
}

void BM_Lut2_Uniform_21x171(benchmark::State& state) {
  const cf::Lut2 t = make_table(x_uniform(), y_uniform());
  if (!t.x().uses_fast_path() || !t.y().uses_fast_path()) state.SkipWithError("axes not on the fast path");
  run_lut2(state, t);
}
BENCHMARK(BM_Lut2_Uniform_21x171);

void BM_Lut2_NonUniform_21x171(benchmark::State& state) {
  const cf::Lut2 t = make_table(graded(100, 21, "x"), graded(8500, 171, "y"));
  if (t.x().uses_fast_path() || t.y().uses_fast_path()) state.SkipWithError("axes unexpectedly uniform");
  run_lut2(state, t);
}
BENCHMARK(BM_Lut2_NonUniform_21x171);

void BM_CfLut2_Uniform_21x171(benchmark::State& state) {
  const cf::Lut2 t = make_table(x_uniform(), y_uniform());
  const std::vector<float> x(t.x().values().begin(), t.x().values().end());
  const std::vector<float> y(t.y().values().begin(), t.y().values().end());
  const std::vector<float> z(t.values().begin(), t.values().end());
  const Queries qd = make_queries(t);
  const std::vector<float> qx(qd.x.begin(), qd.x.end()), qy(qd.y.begin(), qd.y.end());
  for (auto _ : state) {
    for (std::size_t k = 0; k < kQueries; ++k)
      benchmark::DoNotOptimize(cf_lut2(x.data(), x.size(), y.data(), y.size(), z.data(), qx[k], qy[k]));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(kQueries));
}
BENCHMARK(BM_CfLut2_Uniform_21x171);

}  // namespace
