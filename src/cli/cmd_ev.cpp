// calforge ev simulate --config F --cycle C --braking active|passive
//                      [--tables FILE.h5] [--dt S] [--json] [--trace FILE.h5]
//                      [--ambient-C T] [--battery-temperature-C T] [--thermal on|off]
// calforge ev experiments --config F [--tables FILE.h5] [--json]
//
// The regen limit of both strategies is the optimal regen table of the
// config: read from --tables (checked against the config: provenance inputs
// hash and axes) or, without it, computed on the fly exactly as
// `calforge regen build` does. Every check happens before anything runs or
// is written; --json prints one JSON object on stdout and nothing else.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.hpp"
#include "core/cycle.hpp"
#include "core/hdf5_io.hpp"
#include "ev/ev_report.hpp"
#include "ev/experiments.hpp"
#include "ev/sim_memory.hpp"
#include "pipeline/regen_build.hpp"

namespace cf::cli {

namespace {

struct EvOptions {
  std::string config;
  std::string cycle;
  std::string braking = "active";
  std::string tables;
  std::optional<double> dt_s;
  std::string trace;
  bool json = false;
  std::optional<double> max_memory_GB;  // bound of the run's memory estimate (ev/sim_memory.hpp)
  std::optional<double> ambient_C;              // issue 21: the pack's surroundings
  std::optional<double> battery_temperature_C;  // the pack's start (thermal) or fixed temperature
  std::string thermal;                          // "on" | "off" | "" (the config's)
};

struct LoadedEv {
  EvModel model;
  RegenLimit limit;
};

LoadedEv load_ev(const EvOptions& o) {
  if (o.tables.empty()) {
    RegenBuild b = build_regen(o.config);
    RegenLimit limit = regen_limit_from_tables(b.tables, b.model.name, b.model.config.battery.temperature_C);
    return {std::move(b.model), std::move(limit)};
  }
  EvModel model = load_ev_config(o.config);
  const std::string where = "--tables " + o.tables;
  const TableSet set = read_h5_single(o.tables);
  check_tables_match_config(set, model, where);
  return {std::move(model), regen_limit_from_tables(set, where, model.config.battery.temperature_C)};
}

void run_simulate(const EvOptions& o) {
  const Cycle cycle = load_cycle(o.cycle);
  if (o.dt_s && !(*o.dt_s > 0.0)) throw UserError("--dt", "dt = " + std::to_string(*o.dt_s) + ": must be > 0 s");
  LoadedEv ev = load_ev(o);
  check_step_count(cycle, o.dt_s.value_or(ev.model.config.simulation.dt_s), o.dt_s.has_value(), "--cycle " + o.cycle,
                   "simulation.dt_s of " + ev.model.provenance.config_name);
  check_memory(ev_sim_memory(cycle, o.dt_s.value_or(ev.model.config.simulation.dt_s), !o.trace.empty()),
               o.max_memory_GB, o.dt_s ? "--dt" : "--cycle " + o.cycle, "ev simulate");
  check_cycle_reachable(ev.model, cycle, "--cycle " + o.cycle);
  SimOptions so;
  so.braking = o.braking == "passive" ? Braking::kPassive : Braking::kActive;
  so.dt_s = o.dt_s;
  so.trace = !o.trace.empty();
  so.ambient_C = o.ambient_C;
  so.battery_temperature_C = o.battery_temperature_C;
  if (!o.thermal.empty()) so.thermal = o.thermal == "on";
  const SimResult r = simulate_ev(ev.model, ev.limit, cycle, so);
  const double table_C = ev.model.config.battery.temperature_C;
  if (!ev.limit.has_temperature_axis() && (r.thermal.enabled || r.thermal.temperature_start_C != table_C))
    std::cerr << "note: the regen table has no battery-temperature axis: its plane for " << table_C
              << " C limits the pack at every temperature of this run\n";
  if (so.trace) write_h5(o.trace, trace_table_set(r, ev.model.provenance));
  if (o.json) {
    std::cout << sim_result_json(r).dump(2) << '\n';
    if (r.speed_error_rms_mps * 3.6 > kTrackingRmsLimit_kmh)
      std::cerr << "warning: speed-tracking RMS error above 1 km/h: the result is not to be trusted\n";
    return;
  }
  std::cout << sim_result_text(r, ev.model.provenance.config_name);
  if (so.trace) std::cout << "wrote " << o.trace << "\n";
}

void run_experiments_cmd(const EvOptions& o) {
  LoadedEv ev = load_ev(o);
  const EvExperiments e = run_ev_experiments(ev.model, ev.limit);
  if (o.json) std::cout << ev_experiments_json(e).dump(2) << '\n';
  else std::cout << ev_experiments_text(e);
}

}  // namespace

void add_ev_command(CLI::App& app) {
  CLI::App* ev = app.add_subcommand("ev", "EV forward simulation with passive/active regenerative braking (SPEC Part A)");
  ev->require_subcommand(1);

  auto so = std::make_shared<EvOptions>();
  CLI::App* sim = ev->add_subcommand("simulate", "Drive one cycle with a driver model and report the energy ledger");
  sim->add_option("--config", so->config, "EV config (TOML), e.g. calib/ev_thesis.toml")->required();
  sim->add_option("--cycle", so->cycle, "A cycle name (ftp75, udds, ece15, hwfet, us06, ...) or a CSV file")
      ->required();
  sim->add_option("--braking", so->braking, "Brake blending: passive (friction first) or active (regen first)")
      ->required()
      ->check(CLI::IsMember({"active", "passive"}));
  sim->add_option("--tables", so->tables, "Regen table file (HDF5 of `calforge regen build` for this config); "
                                          "default: computed on the fly");
  sim->add_option("--dt", so->dt_s, "Fixed step, s (default: [simulation] dt_s of the config)");
  sim->add_flag("--json", so->json, "Print one JSON object on stdout instead of the report");
  sim->add_option("--trace", so->trace, "Write the time series to this HDF5 file (atomically)");
  sim->add_option("--max-memory-GB", so->max_memory_GB,
                  "Refuse a run whose memory estimate (cycle, --trace) is above this (default: half the available "
                  "memory)");
  sim->add_option("--ambient-C", so->ambient_C,
                  "Ambient air, C (default: [battery.thermal] ambient_C); without --battery-temperature-C the pack "
                  "starts soaked at it")
      ->check(CLI::Range(-40.0, 60.0));
  sim->add_option("--battery-temperature-C", so->battery_temperature_C,
                  "Pack temperature at the start (with the thermal model) or throughout (without), C (default: "
                  "battery.temperature_C, or --ambient-C)");
  sim->add_option("--thermal", so->thermal, "Lumped thermal model of the pack: on or off (default: "
                                             "[battery.thermal] enabled)")
      ->check(CLI::IsMember({"on", "off"}));
  sim->callback([so] { run_simulate(*so); });

  auto eo = std::make_shared<EvOptions>();
  CLI::App* ex = ev->add_subcommand("experiments", "The thesis's experiment matrix (SPEC A.11), both strategies");
  ex->add_option("--config", eo->config, "EV config (TOML)")->required();
  ex->add_option("--tables", eo->tables, "Regen table file for this config (default: computed on the fly)");
  ex->add_flag("--json", eo->json, "Print one JSON object on stdout instead of the table");
  ex->callback([eo] { run_experiments_cmd(*eo); });
}

}  // namespace cf::cli
