// What the scooter commands print and write: a run as JSON (snake_case keys,
// unit last) or as a text table, a trace as a TableSet (HDF5 with units),
// the paper's experiments (SPEC B.4), the scooter's TableSet (optimal line,
// fuzzy system) and the summary of the main job.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/table_set.hpp"
#include "ems/simulator.hpp"

namespace cf {

// The keys of issue 5 (and a few more), in a fixed order.
nlohmann::ordered_json run_json(const RunResult& r);

// One row per run: strategy, fuel, SOC, current range, genset figures, unmet.
std::string runs_table_text(const std::vector<RunResult>& runs);

// A trace as a TableSet named `name`: every signal a curve over time_s, with units.
TableSet trace_table_set(const std::string& name, const Trace& t, const Provenance& provenance);

// One run of a cycle (by name or path) repeated, on a grade, with a strategy.
struct RunSpec {
  std::string cycle = "ece15";
  int repeat = 1;
  double grade_pct = 0;
  double soc0 = 0.65;
  double dt_s = 1;
};
DemandProfile make_profile(const ScooterModel& m, const RunSpec& spec);

// SPEC B.4: (1) electric, (2) thermostat, follower, fuzzy, as the config's [experiments] says.
struct Experiments {
  RunSpec electric_spec, hybrid_spec;
  RunResult electric;
  std::vector<RunResult> hybrid;
  std::vector<Trace> hybrid_traces;  // filled when traces are asked for
  Trace electric_trace;
};
Experiments run_experiments(const ScooterModel& m, bool with_traces);
nlohmann::ordered_json experiments_json(const Experiments& e);
std::string experiments_text(const Experiments& e);

// The scooter's TableSet: the optimal operating line (over genset_power_kW),
// the fuzzy system (peaks, singletons, rule table, the 7 x 6 map), the motor
// envelope; ECU tables carry attribute ecu = "yes".
TableSet scooter_table_set(const ScooterModel& m);
// Model checks (top speed), the optimal line and its best point, the experiments.
std::string scooter_summary(const ScooterModel& m, const Experiments& e);

}  // namespace cf
