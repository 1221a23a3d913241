// The EV forward simulator on FTP-75 at dt = 0.01 s (187,400 steps), active
// braking, one thread, no trace. Target (issue 3): <= 10 ms per run
// (>= 18.7 M steps/s). The regen table is built once, outside the timing.
#include <benchmark/benchmark.h>

#include "ev/ev_sim.hpp"
#include "pipeline/regen_build.hpp"

namespace {

struct Setup {
  cf::RegenBuild build;
  cf::RegenLimit limit;
  cf::Cycle cycle;
};

const Setup& setup() {
  static const Setup s = [] {
    cf::RegenBuildOptions o;
    o.method = "grid";  // the table's values do not change the cost of a lookup
    Setup x{cf::build_regen(std::string(CF_SOURCE_DIR) + "/calib/ev_thesis.toml", o), {},
            cf::load_cycle_csv(std::string(CF_SOURCE_DIR) + "/calib/cycles/ftp75.csv", "ftp75")};
    x.limit = cf::regen_limit_from_tables(x.build.tables, "bench", 25.0);
    return x;
  }();
  return s;
}

void run(benchmark::State& state, cf::Braking braking) {
  const Setup& s = setup();
  cf::SimOptions o;
  o.braking = braking;
  o.dt_s = 0.01;
  std::size_t steps = 0;
  for (auto _ : state) {
    cf::SimResult r = cf::simulate_ev(s.build.model, s.limit, s.cycle, o);
    steps = r.steps;
    benchmark::DoNotOptimize(r.ledger.e_reg_J);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(steps));
}

void BM_EvSimulateFtp75Active(benchmark::State& state) { run(state, cf::Braking::kActive); }
BENCHMARK(BM_EvSimulateFtp75Active)->Unit(benchmark::kMillisecond);

void BM_EvSimulateFtp75Passive(benchmark::State& state) { run(state, cf::Braking::kPassive); }
BENCHMARK(BM_EvSimulateFtp75Passive)->Unit(benchmark::kMillisecond);

}  // namespace
