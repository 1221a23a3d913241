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
  std::vector<EmsResult> runs;  // electric .. dp (tuned only when the model has a tuned system); dp last
  const EmsResult& dp() const { return runs.back(); }
  double gap_to_dp_pct(const EmsResult& r) const;
};

// electric, thermostat, follower, fuzzy, [tuned], ecms, dp.
EmsComparison compare_strategies(const ScooterModel& m, const EmsDemandProfile& prof, double soc0,
                                 const std::string& label);

std::string comparison_text(const EmsComparison& c);               // the label, then the table with gap_dp_%
nlohmann::ordered_json comparison_json(const EmsComparison& c);    // {"run": label, "strategies": [... + gap_to_dp_pct]}

}  // namespace cf
