// calforge ems simulate | compare | experiments: the range-extender scooter's
// energy manager (SPEC Part B, Part D). --json prints one JSON object (or
// list) on stdout and nothing else; --trace writes the time series as HDF5
// (atomically, after everything is computed).
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "core/hdf5_io.hpp"
#include "ems/report.hpp"

namespace cf::cli {

namespace {

struct RunOptions {
  std::string config, strategy, cycle, trace;
  std::optional<int> repeat;
  std::optional<double> grade_pct, soc0_pct, dt_s;
  bool json = false;
};

EmsRunSpec spec_of(const ScooterModel& m, const RunOptions& o, const EmsRunSpec& defaults) {
  EmsRunSpec s = defaults;
  if (!o.cycle.empty()) s.cycle = o.cycle;
  if (o.repeat) s.repeat = *o.repeat;
  if (o.grade_pct) s.grade_pct = *o.grade_pct;
  if (o.soc0_pct) s.soc0 = *o.soc0_pct / 100.0;
  if (o.dt_s) s.dt_s = *o.dt_s;
  check_soc0(m, s.soc0);
  if (!(s.dt_s > 0) || !std::isfinite(s.dt_s)) throw UserError("--dt", std::to_string(s.dt_s) + ": must be > 0 s");
  if (s.repeat < 1) throw UserError("--repeat", std::to_string(s.repeat) + ": must be >= 1");
  return s;
}

void run_simulate(const RunOptions& o) {
  const StrategyKind kind = parse_strategy(o.strategy);
  const ScooterModel m = load_scooter_config(o.config);
  const EmsRunSpec s = spec_of(m, o, EmsRunSpec{o.cycle, 1, 0.0, m.config.ems.soc0, m.config.ems.dt_s});
  const EmsDemandProfile prof = make_ems_profile(m, s);
  EmsTrace trace;
  const EmsResult r = simulate_ems(m, prof, kind, s.soc0, o.trace.empty() ? nullptr : &trace);
  if (!o.trace.empty()) write_h5(o.trace, ems_trace_table_set("trace_" + r.strategy, trace, m.provenance));
  if (o.json) {
    std::cout << ems_run_json(r).dump(2) << '\n';
    return;
  }
  std::cout << m.name << ": " << r.strategy << ", " << r.repeat << " x " << r.cycle << ", grade " << r.grade_pct
            << " %, SOC0 " << 100 * r.soc_start << " %, dt " << r.dt_s << " s: " << r.distance_m / 1000 << " km in "
            << r.duration_s << " s\n"
            << ems_runs_table_text({r});
  if (!o.trace.empty()) std::cout << "wrote " << o.trace << "\n";
}

void run_compare(const RunOptions& o) {
  const ScooterModel m = load_scooter_config(o.config);
  const ExperimentParams& x = m.config.experiments;
  const EmsRunSpec s = spec_of(m, o, EmsRunSpec{x.hybrid_cycle, x.hybrid_repeat, x.hybrid_grade_pct, x.hybrid_soc0,
                                          m.config.ems.dt_s});
  const EmsDemandProfile prof = make_ems_profile(m, s);
  std::vector<EmsResult> runs;
  for (const auto& name : strategy_names()) runs.push_back(simulate_ems(m, prof, parse_strategy(name), s.soc0));
  if (o.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& r : runs) j.push_back(ems_run_json(r));
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::cout << m.name << ": " << s.repeat << " x " << runs.front().cycle << ", grade " << s.grade_pct << " %, SOC0 "
            << 100 * s.soc0 << " %, dt " << s.dt_s << " s: " << runs.front().distance_m / 1000 << " km\n"
            << ems_runs_table_text(runs);
}

void run_experiments_cmd(const RunOptions& o) {
  const ScooterModel m = load_scooter_config(o.config);
  const ScooterExperiments e = run_scooter_experiments(m, false);
  if (o.json) {
    std::cout << scooter_experiments_json(e).dump(2) << '\n';
    return;
  }
  std::cout << scooter_experiments_text(e);
}

void add_run_options(CLI::App* c, RunOptions& o, bool cycle_required) {
  auto* cy = c->add_option("--cycle", o.cycle, "Cycle name (ece15, wmtc, ...) or CSV file");
  if (cycle_required) cy->required();
  c->add_option("--repeat", o.repeat, "Consecutive copies of the cycle (>= 1)");
  c->add_option("--grade-pct", o.grade_pct, "Constant road grade, % (rise / run x 100)");
  c->add_option("--soc0-pct", o.soc0_pct, "Initial SOC, % (default: the config's ems.soc0_pct)");
  c->add_option("--dt", o.dt_s, "Simulation step, s (default: the config's ems.dt_s)");
  c->add_flag("--json", o.json, "Print JSON on stdout instead of the table");
}

}  // namespace

void add_ems_command(CLI::App& app) {
  CLI::App* ems = app.add_subcommand("ems", "Range-extender scooter energy management (SPEC Part B)");
  ems->require_subcommand(1);
  std::string names;
  for (const auto& n : strategy_names()) names += (names.empty() ? "" : ", ") + n;

  auto so = std::make_shared<RunOptions>();
  CLI::App* sim = ems->add_subcommand("simulate", "One run of a strategy over a (repeated) cycle");
  sim->add_option("--config", so->config, "Scooter config (TOML), e.g. calib/scooter_rex.toml")->required();
  sim->add_option("--strategy", so->strategy, "Strategy: " + names)->required()->check(CLI::IsMember(strategy_names()));
  add_run_options(sim, *so, true);
  sim->add_option("--trace", so->trace, "Write the time series to this HDF5 file");
  sim->callback([so] { run_simulate(*so); });

  auto co = std::make_shared<RunOptions>();
  CLI::App* cmp = ems->add_subcommand("compare", "Every strategy on the same run (default: experiment 2's run)");
  cmp->add_option("--config", co->config, "Scooter config (TOML)")->required();
  add_run_options(cmp, *co, false);
  cmp->callback([co] { run_compare(*co); });

  auto eo = std::make_shared<RunOptions>();
  CLI::App* ex = ems->add_subcommand("experiments", "The paper's experiments (SPEC B.4)");
  ex->add_option("--config", eo->config, "Scooter config (TOML)")->required();
  ex->add_flag("--json", eo->json, "Print one JSON object on stdout");
  ex->callback([eo] { run_experiments_cmd(*eo); });
}

}  // namespace cf::cli
