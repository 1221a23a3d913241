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
nlohmann::ordered_json ems_run_json(const EmsResult& r);

// One row per run: strategy, fuel, SOC, current range, genset figures, unmet.
std::string ems_runs_table_text(const std::vector<EmsResult>& runs);

// A trace as a TableSet named `name`: every signal a curve over time_s, with units.
TableSet ems_trace_table_set(const std::string& name, const EmsTrace& t, const Provenance& provenance);

// One run of a cycle (by name or path) repeated, on a grade, with a strategy.
struct EmsRunSpec {
  std::string cycle = "ece15";
  int repeat = 1;
  double grade_pct = 0;
  double soc0 = 0.65;
  double dt_s = 1;
  bool cap_envelope = false;  // steps beyond the motor's envelope: capped and flagged instead of an error
};
EmsDemandProfile make_ems_profile(const ScooterModel& m, const EmsRunSpec& spec);

// SPEC B.4: (1) electric, (2) thermostat, follower, fuzzy, as the config's [experiments] says.
struct ScooterExperiments {
  EmsRunSpec electric_spec, hybrid_spec;
  double soc_low = 0.5, soc_high = 0.8;  // the energy manager's SOC window ([ems]), fractions
  EmsResult electric;
  std::vector<EmsResult> hybrid;
  std::vector<EmsTrace> hybrid_traces;  // filled when traces are asked for
  EmsTrace electric_trace;
};
ScooterExperiments run_scooter_experiments(const ScooterModel& m, bool with_traces);
// Issue 19 item 4: besides each run's figures, the pure-electric run's SOC
// end, peak battery power and peak current on a line of their own, and for
// each hybrid strategy whether its SOC leaves the window (at any step end).
nlohmann::ordered_json scooter_experiments_json(const ScooterExperiments& e);
std::string scooter_experiments_text(const ScooterExperiments& e);
// "stays inside the SOC window 50 .. 80 % (SOC 59.77 .. 65.00 %)" or
// "leaves the SOC window 50 .. 80 % (SOC 49.88 .. 80.04 %, 1.23 h outside)".
std::string soc_window_text(const EmsResult& r, double soc_low, double soc_high);

// The scooter's TableSet: the optimal operating line (over genset_power_kW),
// the fuzzy system (peaks, singletons, rule table, the 7 x 6 map), the motor
// envelope; ECU tables carry attribute ecu = "yes".
TableSet scooter_table_set(const ScooterModel& m);
// Which plant of SPEC B.5 the model is, on one line: the traction drive
// (ideal / map), regeneration, generator efficiency, start cost, lag, rate limit.
std::string scooter_plant_text(const ScooterModel& m);
// Model checks (top speed), the optimal line and its best point, the experiments.
std::string scooter_summary(const ScooterModel& m, const ScooterExperiments& e);

}  // namespace cf
