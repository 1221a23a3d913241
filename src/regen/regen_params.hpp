// [regen] in an EV config: the grid of the thesis's regen sweep (SPEC A.10,
// eqs 2.14-2.16) and the regen-only admissibility limit on SOC.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"

namespace cf {

// Kept in the units of the table axes (%, rpm) so that the breakpoints are
// exactly first + i * step.
struct RegenGridParams {
  double soc_min_pct = 0, soc_max_pct = 100, soc_step_pct = 5;
  double speed_min_rpm = 0, speed_max_rpm = 8500, speed_step_rpm = 50;
  double torque_step_Nm = 0.5;
  std::optional<double> torque_max_Nm;  // absent: the motor's peak generating torque
  double soc_max_regen_pct = 95;        // above this SOC the battery takes no regen charge
  double soc_nominal_pct = 70;          // SOC of the 1-D current-limit curve
  std::string method = "smooth";        // grid | refined | smooth (--method overrides)
  double smooth_lambda_W_per_Nm2 = 10;      // weight of speed-neighbour differences
  double smooth_lambda_soc_W_per_Nm2 = 0;   // weight of SOC-neighbour differences
  double smooth_max_step_Nm = 20;           // bound on a step between speed neighbours
  // Battery temperatures of the tables, C, strictly increasing (issue 21).
  // Empty (key absent): the cell data's temperature breakpoints. One value
  // (it must be battery.temperature_C): today's 2-D tables over (SOC,
  // speed); several: every battery-dependent table gains a first axis
  // battery_temperature_C (regen/regen_temperature.hpp).
  std::vector<double> temperature_C;
};
const config::Schema<RegenGridParams>& regen_grid_schema();

}  // namespace cf
