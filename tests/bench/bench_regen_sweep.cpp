// The thesis regen sweep on the default grid of calib/ev_thesis.toml
// (21 SOC x 171 speed x 511 torque): production path vs the literal
// reference loop. Targets (issue 2): production <= 50 ms single-threaded,
// and >= 10x faster than the reference.
#include <benchmark/benchmark.h>

#include "components/battery_cells.hpp"
#include "ev/ev_config.hpp"
#include "regen/grid_sweep.hpp"

#include <vector>

#include "core/parallel.hpp"

namespace {

const cf::RegenProblem& problem() {
  static const cf::RegenProblem p = [] {
    cf::EvModel m = cf::load_ev_config(std::string(CF_SOURCE_DIR) + "/calib/ev_thesis.toml");
    return cf::make_regen_problem(m.motor, m.pack, m.config.regen);
  }();
  return p;
}

void points_counter(benchmark::State& state) {
  const auto& p = problem();
  state.SetItemsProcessed(state.iterations() *
                          static_cast<int64_t>(p.soc_pct.size() * p.speed_rpm.size() * p.torque_Nm.size()));
}

// Arg: threads (target: >= 1.7x faster on two threads than on one).
void BM_RegenSweepProduction(benchmark::State& state) {
  const auto threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(cf::sweep_regen_grid(problem(), threads));
  points_counter(state);
}
BENCHMARK(BM_RegenSweepProduction)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// What this machine gives two threads at all: the same thread machinery
// (parallel_for_blocks, blocks of 32 cells) over the sweep's cell count, each
// cell a dependent chain of arithmetic of about the sweep's cost per cell and
// no memory traffic. Its 1-to-2-thread ratio is the ceiling the sweep's
// speed-up is measured against (on a VM whose two vCPUs share a core, or a
// busy host, it is well below 2).
void BM_ParallelCeiling(benchmark::State& state) {
  const auto threads = static_cast<unsigned>(state.range(0));
  const auto& p = problem();
  const std::size_t cells = p.soc_pct.size() * p.speed_rpm.size();
  std::vector<double> out(cells);
  for (auto _ : state) {
    cf::parallel_for_blocks(cells, 32, threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t c = begin; c < end; ++c) {
        double x = 1.0 + 1e-9 * static_cast<double>(c);
        for (int i = 0; i < 300; ++i) x = x * 0.999999 + 1e-7 / x;
        out[c] = x;
      }
    });
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(cells));
}
BENCHMARK(BM_ParallelCeiling)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Issue 21: the sweep of every battery temperature of the tables, as
// build_regen runs it (one plane after the other, the threads inside each).
// Args: temperatures (1: 25 C; 3: 0, 25, 41 C), threads. Targets: 3
// temperatures <= 3.5 x one on one thread, >= 1.7 x faster on two.
void BM_RegenSweepTemperatures(benchmark::State& state) {
  static const std::vector<cf::RegenProblem> planes = [] {
    cf::EvModel m = cf::load_ev_config(std::string(CF_SOURCE_DIR) + "/calib/ev_thesis.toml");
    const cf::CellTableData cells = cf::load_cell_table(m.config.battery.cells);
    std::vector<cf::RegenProblem> v;
    for (double t : {25.0, 0.0, 41.0}) {
      cf::BatteryParams b = m.config.battery;
      b.temperature_C = t;
      v.push_back(cf::make_regen_problem(m.motor, cf::make_battery_pack(cells, b, "bench"), m.config.regen));
    }
    return v;
  }();
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto threads = static_cast<unsigned>(state.range(1));
  for (auto _ : state)
    for (std::size_t k = 0; k < n; ++k) benchmark::DoNotOptimize(cf::sweep_regen_grid(planes[k], threads).torque_Nm.data());
  state.SetLabel(std::to_string(n) + " battery temperature(s), " + std::to_string(threads) + " thread(s)");
}
BENCHMARK(BM_RegenSweepTemperatures)
    ->Args({1, 1})
    ->Args({3, 1})
    ->Args({1, 2})
    ->Args({3, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RegenSweepReference(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(cf::sweep_regen_grid_reference(problem()));
  points_counter(state);
}
BENCHMARK(BM_RegenSweepReference)->Unit(benchmark::kMillisecond);

}  // namespace

#include "regen/refine.hpp"
#include "regen/smooth.hpp"

namespace {

const cf::RegenSweep& grid() {
  static const cf::RegenSweep g = cf::sweep_regen_grid(problem(), 1);
  return g;
}

// Whole-table refinement, one thread (target <= 1 s).
void BM_RegenRefined(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(cf::refine_regen_table(problem(), grid(), {}, 1));
}
BENCHMARK(BM_RegenRefined)->Unit(benchmark::kMillisecond);

// Whole-table Ipopt smoothing from the refined table (target <= 5 s).
void BM_RegenSmooth(benchmark::State& state) {
  const cf::RefinedTable r = cf::refine_regen_table(problem(), grid(), {}, 1);
  std::vector<double> start;
  for (const auto& c : r.cells) start.push_back(c.torque_Nm);
  for (auto _ : state) benchmark::DoNotOptimize(cf::smooth_regen_table(problem(), start, {}));
}
BENCHMARK(BM_RegenSmooth)->Unit(benchmark::kMillisecond);

}  // namespace
