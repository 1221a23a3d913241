// Scooter EMS: 300 x ECE-15 at dt = 1 s (58,500 steps) per strategy (target
// <= 2 ms; the fuzzy one is also the tuner's evaluation), the fuzzy system in
// map form (>= 100 M/s) and rule form (>= 20 M/s), the DP optimum on the same
// run (target <= 5 s, issue 20), one tuner objective evaluation of each
// system, and the default tune of scooter_rex, memoryless then stateful, on
// 2 threads (issue 20: <= 120 s together). Run from a Release build. The
// ctest smoke run (CF_BENCH_SMOKE set) cuts the tune to a few evaluations.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "ems/dp.hpp"
#include "ems/report.hpp"
#include "ems/tuner.hpp"

namespace {

const cf::ScooterModel& model() {
  static const cf::ScooterModel m = cf::load_scooter_config(std::string(CF_SOURCE_DIR) + "/calib/scooter_rex.toml");
  return m;
}

void BM_Strategy300xEce15(benchmark::State& st) {
  const auto kind = static_cast<cf::StrategyKind>(st.range(0));
  setenv("CALFORGE_CALIB_DIR", (std::string(CF_SOURCE_DIR) + "/calib").c_str(), 0);
  static const cf::EmsDemandProfile p = cf::make_ems_profile(model(), cf::EmsRunSpec{"ece15", 300, 5.0, 0.65, 1.0});
  for (auto _ : st) {
    cf::EmsResult r = cf::simulate_ems(model(), p, kind, 0.65);
    benchmark::DoNotOptimize(r.fuel_g);
  }
  st.SetLabel(cf::strategy_name(kind) + ", " + std::to_string(p.steps.size()) + " steps");
}
BENCHMARK(BM_Strategy300xEce15)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_ProfileBuild300xEce15(benchmark::State& st) {
  setenv("CALFORGE_CALIB_DIR", (std::string(CF_SOURCE_DIR) + "/calib").c_str(), 0);
  const cf::Cycle c = cf::with_grade(cf::repeated(cf::load_cycle("ece15"), 300), 5.0);
  for (auto _ : st) {
    auto p = cf::make_ems_demand_profile(model(), c, 1.0, 300, 5.0, "--grade-pct");
    benchmark::DoNotOptimize(p.distance_m);
  }
}
BENCHMARK(BM_ProfileBuild300xEce15)->Unit(benchmark::kMillisecond);

void BM_Dp300xEce15(benchmark::State& st) {
  setenv("CALFORGE_CALIB_DIR", (std::string(CF_SOURCE_DIR) + "/calib").c_str(), 0);
  const cf::EmsDemandProfile p = cf::make_ems_profile(model(), cf::EmsRunSpec{"ece15", 300, 5.0, 0.65, 1.0});
  const cf::DpSettings s{model().config.dp.soc_step, model().config.dp.power_step_W};
  std::string label;
  for (auto _ : st) {
    const cf::DpResult r = cf::solve_dp(model(), p, 0.65, s);
    benchmark::DoNotOptimize(r.run.fuel_soc_corrected_g);
    label = std::to_string(r.stages) + " stages x " + std::to_string(r.soc_points) + " SOC x " +
            std::to_string(r.power_levels) + " powers x on/off (the config's grids)";
  }
  st.SetLabel(label);
}
BENCHMARK(BM_Dp300xEce15)->Unit(benchmark::kSecond)->Iterations(1);

void BM_TunerObjectiveEvaluation(benchmark::State& st) {
  setenv("CALFORGE_CALIB_DIR", (std::string(CF_SOURCE_DIR) + "/calib").c_str(), 0);
  static const cf::TuneObjective obj(model(), model().config.tune.training);
  const cf::FuzzySystem f = cf::FuzzySystem::paper_default();
  for (auto _ : st) benchmark::DoNotOptimize(obj(f));
  st.SetLabel(std::to_string(obj.runs().size()) + " training runs of scooter_rex");
}
BENCHMARK(BM_TunerObjectiveEvaluation)->Unit(benchmark::kMillisecond);

// The stateful system's objective over every training run of the config (3 on scooter_rex).
void BM_StateTunerObjectiveEvaluation(benchmark::State& st) {
  setenv("CALFORGE_CALIB_DIR", (std::string(CF_SOURCE_DIR) + "/calib").c_str(), 0);
  static const cf::TuneObjective obj(model(), model().config.tune.training);
  for (auto _ : st) benchmark::DoNotOptimize(obj(model().fuzzy_state));
  st.SetLabel(std::to_string(obj.runs().size()) + " training runs of scooter_rex");
}
BENCHMARK(BM_StateTunerObjectiveEvaluation)->Unit(benchmark::kMillisecond);

// The default tune of the shipped scooter_rex: range 0 the memoryless system
// (`tuned`), 1 the stateful one (`tuned_state`); both on 2 threads.
void BM_DefaultTune(benchmark::State& st) {
  setenv("CALFORGE_CALIB_DIR", (std::string(CF_SOURCE_DIR) + "/calib").c_str(), 0);
  cf::ScooterModel m = model();
  const bool smoke = std::getenv("CF_BENCH_SMOKE") != nullptr;
  if (smoke) {
    m.config.tune.starts = 1;
    m.config.tune.global_evaluations = 2;
    m.config.tune.local_evaluations = 2;
    m.config.tune.rule_sweeps = 0;
  }
  double objective = 0;
  int evaluations = 0;
  for (auto _ : st) {
    if (st.range(0) == 0) {
      const cf::TuneResult r = cf::tune_fuzzy(m, cf::TuneOptions{1, 2});
      objective = r.objective_tuned;
      evaluations = r.evaluations;
    } else {
      const cf::TuneStateResult r = cf::tune_fuzzy_state(m, cf::TuneOptions{1, 2});
      objective = r.objective_tuned;
      evaluations = r.evaluations;
    }
  }
  std::string label = st.range(0) == 0 ? "tuned" : "tuned_state";
  label += ", ";
  label += std::to_string(evaluations);
  label += " evaluations, objective ";
  label += std::to_string(objective);
  if (smoke) label += " (SMOKE budget)";
  st.SetLabel(label);
}
BENCHMARK(BM_DefaultTune)->DenseRange(0, 1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

template <bool kMap>
void BM_Fuzzy(benchmark::State& st) {
  const cf::FuzzySystem f = cf::FuzzySystem::paper_default();
  const cf::FuzzyMap map(f);
  double soc = 3.0, pm = -0.5, acc = 0;
  for (auto _ : st) {
    acc += kMap ? map.evaluate(soc, pm) : f.evaluate_rules(soc, pm);
    soc += 0.731;
    pm += 0.0573;
    if (soc > 100) soc -= 100;
    if (pm > 5.5) pm -= 6;
  }
  benchmark::DoNotOptimize(acc);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Fuzzy<true>)->Name("BM_FuzzyMapForm");
BENCHMARK(BM_Fuzzy<false>)->Name("BM_FuzzyRuleForm");

}  // namespace
