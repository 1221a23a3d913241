#include "ems/comparison.hpp"

#include <cstdio>

#include "ems/report.hpp"

namespace cf {

double EmsComparison::gap_to_dp_pct(const EmsResult& r) const {
  const double d = dp().fuel_soc_corrected_g;
  return 100.0 * (r.fuel_soc_corrected_g - d) / d;
}

EmsComparison compare_strategies(const ScooterModel& m, const EmsDemandProfile& prof, double soc0,
                                 const std::string& label) {
  EmsComparison c;
  c.label = label;
  c.envelope_capped_steps = prof.envelope_capped_steps;
  c.envelope_shortfall_J = prof.envelope_shortfall_J;
  c.envelope_torque_excess_max = prof.envelope_torque_excess_max;
  c.envelope_worst_time_s = prof.envelope_worst_time_s;
  for (const auto& name : strategy_names()) {
    const StrategyKind k = parse_strategy(name);
    if (k == StrategyKind::tuned && !m.tuned_fuzzy) continue;
    if (k == StrategyKind::tuned_state && !m.tuned_fuzzy_state) continue;
    c.runs.push_back(simulate_ems(m, prof, k, soc0));
  }
  return c;
}

std::string comparison_text(const EmsComparison& c) {
  std::string t = ems_runs_table_text(c.runs);
  // Append the gap column to each line of the table (header first).
  char km[32];
  std::snprintf(km, sizeof km, "%.2f", c.runs.front().distance_m / 1000);
  std::string out = c.label + " (" + km + " km)\n";
  if (c.envelope_capped_steps > 0) {
    char e[256];
    std::snprintf(e, sizeof e,
                  "motor envelope: %d steps capped at the envelope torque, %.1f kJ of wheel work not delivered "
                  "(worst: %.2f %% more torque needed, step from t = %.0f s)\n",
                  c.envelope_capped_steps, c.envelope_shortfall_J / 1000, 100 * c.envelope_torque_excess_max,
                  c.envelope_worst_time_s);
    out += e;
  }
  std::size_t pos = 0, row = 0;
  while (pos < t.size()) {
    const std::size_t nl = t.find('\n', pos);
    const std::string line = t.substr(pos, nl - pos);
    char buf[32];
    if (row == 0) std::snprintf(buf, sizeof buf, "  %9s", "gap_dp_%");
    else std::snprintf(buf, sizeof buf, "  %9.2f", c.gap_to_dp_pct(c.runs[row - 1]));
    out += line + buf + "\n";
    pos = nl + 1;
    ++row;
  }
  return out;
}

nlohmann::ordered_json comparison_json(const EmsComparison& c) {
  nlohmann::ordered_json j;
  j["run"] = c.label;
  if (c.envelope_capped_steps > 0)
    j["motor_envelope"] = {{"capped_steps", c.envelope_capped_steps},
                           {"shortfall_J", c.envelope_shortfall_J},
                           {"torque_excess_max", c.envelope_torque_excess_max},
                           {"worst_step_time_s", c.envelope_worst_time_s}};
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& r : c.runs) {
    nlohmann::ordered_json x = ems_run_json(r);
    x["gap_to_dp_pct"] = c.gap_to_dp_pct(r);
    a.push_back(x);
  }
  j["strategies"] = a;
  return j;
}

}  // namespace cf
