// Every strategy on the same run, with the DP optimum as the yardstick
// (issue 6): `calforge ems compare` and the main job's training / validation
// comparison. gap_to_dp_pct = 100 (fuel_corr - fuel_corr_dp) / fuel_corr_dp,
// on SOC-corrected fuel.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ems/simulator.hpp"

namespace cf {

struct EmsComparison {
  std::string label;  // "300 x ece15, grade 5 %, SOC0 65 %"
  std::vector<EmsResult> runs;  // electric .. dp (tuned / tuned_state only when the model has them); dp last
  // The run's steps beyond the motor's envelope (a capped profile; the same for every strategy).
  int envelope_capped_steps = 0;
  double envelope_shortfall_J = 0, envelope_torque_excess_max = 0, envelope_worst_time_s = 0;
  const EmsResult& dp() const { return runs.back(); }
  double gap_to_dp_pct(const EmsResult& r) const;
};

// electric, thermostat, follower, fuzzy, [tuned], fuzzy_state, [tuned_state], ecms, dp.
EmsComparison compare_strategies(const ScooterModel& m, const EmsDemandProfile& prof, double soc0,
                                 const std::string& label);

// The label, the envelope line (capped runs only), then the table with gap_dp_%.
std::string comparison_text(const EmsComparison& c);
nlohmann::ordered_json comparison_json(const EmsComparison& c);    // {"run": label, ["motor_envelope": {...},] "strategies": [... + gap_to_dp_pct]}

}  // namespace cf
