// calforge ems simulate | compare | experiments: the range-extender scooter's
// energy manager (SPEC Part B, Part D). --json prints one JSON object (or
// list) on stdout and nothing else; --trace writes the time series as HDF5
// (atomically, after everything is computed).

#include <cstdio>
#include <fstream>
#include <sstream>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/format.hpp"
#include "core/hdf5_io.hpp"
#include "core/memory_budget.hpp"
#include "core/paths.hpp"
#include "core/progress.hpp"
#include "ems/comparison.hpp"
#include "ems/fuzzy_io.hpp"
#include "ems/report.hpp"
#include "ems/run_memory.hpp"
#include "ems/scooter_plant_tables.hpp"
#include "ems/tuner.hpp"
#include "pipeline/table_outputs.hpp"

namespace cf::cli {

namespace {

struct RunOptions {
  std::string config, strategy, cycle, trace;
  std::vector<std::string> tables;  // tuned systems: .fll (memoryless or stateful) or .h5 (both)
  std::optional<int> repeat;
  std::optional<double> grade_pct, soc0_pct, dt_s;
  std::optional<double> max_memory_GB;  // bound of the run's memory estimate (core/memory_budget)
  bool json = false;
  bool progress = false;  // DP progress lines on stderr when it is not a terminal
  bool cap_envelope = false;  // --cap-motor-envelope: as a [[tune.*]] run's cap_motor_envelope
};

// Which tuned systems a command needs (a missing one is then an error; the
// others are loaded when there).
struct TunedNeed {
  bool memoryless = false, stateful = false;
};

// Loads the tuned systems into m: from the --tables files (an .fll holds the
// memoryless system or, with its input G, the stateful one; an .h5 of
// `calforge ems tune` / `calforge run` holds both), else the shipped
// tables/<config>_fuzzy.fll and tables/<config>_fuzzy_state.fll beside the
// calib folder when they exist.
void load_tuned(ScooterModel& m, const std::vector<std::string>& tables, TunedNeed need) {
  for (const auto& t : tables) {
    const std::filesystem::path p(t);
    if (p.extension() == ".h5") {
      m.tuned_fuzzy = read_fuzzy_tables(p);
      m.tuned_fuzzy_state = read_fuzzy_state_tables(p);
    } else {
      std::ifstream in(p);
      if (!in) throw UserError(p.generic_string(), "cannot read the file");
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string text = ss.str();  // read once, parsed as what it holds
      if (fll_is_stateful(text)) m.tuned_fuzzy_state = fuzzy_state_from_fll(text, p.generic_string());
      else m.tuned_fuzzy = fuzzy_from_fll(text, p.generic_string());
    }
  }
  const std::filesystem::path dir = calib_dir().parent_path() / "tables";
  const std::filesystem::path pm = dir / (m.name + "_fuzzy.fll"), ps = dir / (m.name + "_fuzzy_state.fll");
  if (tables.empty()) {
    if (std::filesystem::exists(pm)) m.tuned_fuzzy = read_fuzzy_tables(pm);
    if (std::filesystem::exists(ps)) m.tuned_fuzzy_state = read_fuzzy_state_tables(ps);
  }
  auto missing = [&](const std::filesystem::path& shipped, const char* what) {
    throw UserError("--tables", std::string("no tuned ") + what + " given" +
                                    (tables.empty() ? " and the shipped " + shipped.generic_string() + " does not exist"
                                                    : " among the --tables files") +
                                    " (run `calforge ems tune` or `calforge run`)");
  };
  if (need.memoryless && !m.tuned_fuzzy) missing(pm, "fuzzy system");
  if (need.stateful && !m.tuned_fuzzy_state) missing(ps, "stateful fuzzy system");
}

EmsRunSpec spec_of(const ScooterModel& m, const RunOptions& o, const EmsRunSpec& defaults) {
  EmsRunSpec s = defaults;
  if (!o.cycle.empty()) s.cycle = o.cycle;
  if (o.repeat) s.repeat = *o.repeat;
  if (o.grade_pct) s.grade_pct = *o.grade_pct;
  if (o.soc0_pct) s.soc0 = *o.soc0_pct / 100.0;
  if (o.dt_s) s.dt_s = *o.dt_s;
  s.cap_envelope = s.cap_envelope || o.cap_envelope;
  check_soc0(m, s.soc0);
  if (!(s.dt_s > 0) || !std::isfinite(s.dt_s)) throw UserError("--dt", std::to_string(s.dt_s) + ": must be > 0 s");
  if (s.repeat < 1) throw UserError("--repeat", std::to_string(s.repeat) + ": must be >= 1");
  return s;
}

// Refuses (exit 1) a run whose memory estimate is over the bound, before it starts.
void check_run_memory(const ScooterModel& m, const RunOptions& o, const EmsRunSpec& s, bool trace, bool dp) {
  check_memory(ems_run_memory(m, {s.cycle, s.repeat, s.dt_s, trace, dp}), o.max_memory_GB,
               o.repeat ? "--repeat" : "--cycle",
               std::to_string(s.repeat) + " x " + s.cycle + " at dt " + num(s.dt_s) + " s" + (dp ? " with the DP" : ""));
}

void run_simulate(const RunOptions& o) {
  const StrategyKind kind = parse_strategy(o.strategy);
  ScooterModel m = load_scooter_config(o.config);
  m.dp_progress = progress_mode(o.progress);
  if (kind == StrategyKind::tuned || kind == StrategyKind::tuned_state)
    load_tuned(m, o.tables, {kind == StrategyKind::tuned, kind == StrategyKind::tuned_state});
  const EmsRunSpec s = spec_of(m, o, EmsRunSpec{o.cycle, 1, 0.0, m.config.ems.soc0, m.config.ems.dt_s});
  check_run_memory(m, o, s, !o.trace.empty(), kind == StrategyKind::dp);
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
  ScooterModel m = load_scooter_config(o.config);
  m.dp_progress = progress_mode(o.progress);
  load_tuned(m, o.tables, {});
  const ExperimentParams& x = m.config.experiments;
  const EmsRunSpec s = spec_of(m, o, EmsRunSpec{x.hybrid_cycle, x.hybrid_repeat, x.hybrid_grade_pct, x.hybrid_soc0,
                                          m.config.ems.dt_s});
  check_run_memory(m, o, s, false, true);  // compare runs every strategy, the DP too
  const EmsDemandProfile prof = make_ems_profile(m, s);
  const EmsComparison c = compare_strategies(
      m, prof, s.soc0,
      std::to_string(s.repeat) + " x " + prof.cycle + ", grade " + num(s.grade_pct) + " %, SOC0 " + num(100 * s.soc0) + " %");
  if (o.json) {
    std::cout << comparison_json(c)["strategies"].dump(2) << '\n';
    return;
  }
  std::cout << m.name << ": dt " << s.dt_s << " s; " << comparison_text(c);
}

struct TuneCmdOptions {
  std::string config, out = ".";
  std::optional<unsigned> seed;
  unsigned jobs = 0;
  bool progress = false;  // lines on stderr when it is not a terminal
};

void run_tune(const TuneCmdOptions& o) {
  check_output_dir(o.out);  // before the tune's minute of work: a bad --out fails at once
  ScooterModel m = load_scooter_config(o.config);
  TuneOptions t;
  t.seed = o.seed ? *o.seed : static_cast<unsigned>(m.config.tune.seed);
  t.jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  t.progress = progress_mode(o.progress);
  // Both tuned systems of SPEC C.2: the memoryless `tuned` and the stateful `tuned_state`.
  const TuneResult r = tune_fuzzy(m, t);
  const TuneStateResult rs = tune_fuzzy_state(m, t);
  m.tuned_fuzzy = r.tuned;
  m.tuned_fuzzy_state = rs.tuned;
  const std::string name = m.name + "_fuzzy", zname = m.name + "_fuzzy_state";
  TableSet set = fuzzy_table_set(r.tuned, name, "Tuned fuzzy energy managers of " + m.name +
                                                    ", memoryless and stateful (calforge ems tune, SPEC C.2)",
                                 m.provenance);
  add_fuzzy_state_tables(set, rs.tuned);  // calforge-rt's --manager fuzzy_state
  // Validation runs: reported, never used by the tuner.
  std::string val;
  for (const auto& v : m.config.tune.validation) {
    const EmsDemandProfile p = make_tune_run_profile(m, v);
    auto fuel = [&](StrategyKind k) { return num(simulate_ems(m, p, k, v.soc0).fuel_soc_corrected_g, 6); };
    val += "  validation " + tune_run_label(v) + ": SOC-corrected fuel default " + fuel(StrategyKind::fuzzy) +
           " g, tuned " + fuel(StrategyKind::tuned) + " g; stateful default " + fuel(StrategyKind::fuzzy_state) +
           " g, tuned_state " + fuel(StrategyKind::tuned_state) + " g\n";
  }
  // With the plant, so that calforge-rt runs the tuned file as it is.
  const OutputFiles f = write_table_outputs(o.out, set, "", scooter_plant_table_set(m));
  const std::filesystem::path fll = std::filesystem::path(o.out) / (name + ".fll");
  const std::filesystem::path zfll = std::filesystem::path(o.out) / (zname + ".fll");
  write_file_atomic(fll, fuzzy_to_fll(r.tuned, name));
  write_file_atomic(zfll, fuzzy_state_to_fll(rs.tuned, zname));
  std::cout << r.report() << rs.report() << val << "wrote " << f.h5.generic_string() << ", "
            << f.header.generic_string() << ", " << f.plant_header.generic_string() << ", " << fll.generic_string()
            << ", " << zfll.generic_string() << "\n";
}

struct ExportCmdOptions {
  std::string config, format, system = "tuned", out;
  std::vector<std::string> tables;
};

void run_export_fuzzy(const ExportCmdOptions& o) {
  ScooterModel m = load_scooter_config(o.config);
  const bool fll = o.format == "fll";
  std::string text;
  if (o.system == "default") {
    text = fll ? fuzzy_to_fll(m.fuzzy, m.name + "_fuzzy_default") : fuzzy_to_fis(m.fuzzy, m.name + "_fuzzy_default");
  } else if (o.system == "tuned") {
    load_tuned(m, o.tables, {true, false});
    text = fll ? fuzzy_to_fll(*m.tuned_fuzzy, m.name + "_fuzzy") : fuzzy_to_fis(*m.tuned_fuzzy, m.name + "_fuzzy");
  } else if (o.system == "fuzzy_state") {
    const std::string n = m.name + "_fuzzy_state_default";
    text = fll ? fuzzy_state_to_fll(m.fuzzy_state, n) : fuzzy_state_to_fis(m.fuzzy_state, n);
  } else {  // tuned_state
    load_tuned(m, o.tables, {false, true});
    const std::string n = m.name + "_fuzzy_state";
    text = fll ? fuzzy_state_to_fll(*m.tuned_fuzzy_state, n) : fuzzy_state_to_fis(*m.tuned_fuzzy_state, n);
  }
  if (o.out.empty()) {
    std::cout << text;
    return;
  }
  write_file_atomic(o.out, text);
  std::cout << "wrote " << o.out << "\n";
}

void run_experiments_cmd(const RunOptions& o) {
  const ScooterModel m = load_scooter_config(o.config);
  const ScooterExperiments e = run_scooter_experiments(m, false);
  if (o.json) {
    std::cout << scooter_experiments_json(e).dump(2) << '\n';
    return;
  }
  std::cout << scooter_plant_text(m) << scooter_experiments_text(e);
}

void add_run_options(CLI::App* c, RunOptions& o, bool cycle_required) {
  auto* cy = c->add_option("--cycle", o.cycle, "Cycle name (ece15, wmtc, ...) or CSV file");
  if (cycle_required) cy->required();
  c->add_option("--repeat", o.repeat, "Consecutive copies of the cycle (>= 1)");
  c->add_option("--grade-pct", o.grade_pct, "Constant road grade, % (rise / run x 100)");
  c->add_option("--soc0-pct", o.soc0_pct, "Initial SOC, % (default: the config's ems.soc0_pct)");
  c->add_option("--dt", o.dt_s, "Simulation step, s (default: the config's ems.dt_s)");
  c->add_option("--max-memory-GB", o.max_memory_GB,
                 "Refuse a run whose memory estimate is above this, GB (default: half the available memory)");
  c->add_flag("--json", o.json, "Print JSON on stdout instead of the table");
  c->add_flag("--cap-motor-envelope", o.cap_envelope,
              "Run steps beyond the motor's envelope at the envelope torque and count them (a [[tune.*]] run's "
              "cap_motor_envelope) instead of refusing the run");
  c->add_flag("--progress", o.progress,
              "DP progress lines on stderr when it is not a terminal (on a terminal a bar is always shown)");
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
  sim->add_option("--tables", so->tables,
                  "Tuned systems for --strategy tuned / tuned_state (.fll, memoryless or stateful, or the .h5 of "
                  "`ems tune` holding both; default tables/<config>_fuzzy.fll and _fuzzy_state.fll)");
  sim->callback([so] { run_simulate(*so); });

  auto co = std::make_shared<RunOptions>();
  CLI::App* cmp = ems->add_subcommand("compare", "Every strategy on the same run (default: experiment 2's run)");
  cmp->add_option("--config", co->config, "Scooter config (TOML)")->required();
  add_run_options(cmp, *co, false);
  cmp->add_option("--tables", co->tables,
                  "Tuned systems (.fll or .h5, as for simulate; default: the shipped ones if present)");
  cmp->callback([co] { run_compare(*co); });

  auto to = std::make_shared<TuneCmdOptions>();
  CLI::App* tu = ems->add_subcommand(
      "tune", "Tune the fuzzy systems, memoryless and stateful: peaks, singletons, rules, thresholds (SPEC C.2)");
  tu->add_option("--config", to->config, "Scooter config (TOML)")->required();
  tu->add_option("--out", to->out,
                 "Output folder for <config>_fuzzy.h5 / .h / .fll and <config>_fuzzy_state.fll (default .)");
  tu->add_option("--seed", to->seed, "Seed of the starts (default: the config's tune.seed)");
  tu->add_option("--jobs", to->jobs, "Threads (default: all cores; the result does not depend on it)");
  tu->add_flag("--progress", to->progress,
               "Progress lines on stderr when it is not a terminal (on a terminal a bar is always shown)");
  tu->callback([to] { run_tune(*to); });

  auto xo = std::make_shared<ExportCmdOptions>();
  CLI::App* xp = ems->add_subcommand("export", "The fuzzy system as FLL (fuzzylite) or FIS (MATLAB)");
  xp->add_option("--config", xo->config, "Scooter config (TOML)")->required();
  xp->add_option("--format", xo->format, "fll or fis")->required()->check(CLI::IsMember({"fll", "fis"}));
  xp->add_option("--system", xo->system,
                 "default (the config's [fuzzy]), tuned (default), fuzzy_state (the config's [fuzzy_state]) or "
                 "tuned_state")
      ->check(CLI::IsMember({"default", "tuned", "fuzzy_state", "tuned_state"}));
  xp->add_option("--tables", xo->tables, "Tuned systems (.fll or .h5, as for simulate; default the shipped ones)");
  xp->add_option("--out", xo->out, "Output file (default: stdout)");
  xp->callback([xo] { run_export_fuzzy(*xo); });

  auto eo = std::make_shared<RunOptions>();
  CLI::App* ex = ems->add_subcommand("experiments", "The paper's experiments (SPEC B.4)");
  ex->add_option("--config", eo->config, "Scooter config (TOML)")->required();
  ex->add_flag("--json", eo->json, "Print one JSON object on stdout");
  ex->callback([eo] { run_experiments_cmd(*eo); });
}

}  // namespace cf::cli
