// The regen TableSet (what `calforge regen build` and `calforge run` write)
// and the short human summary of it.
#pragma once

#include <string>

#include "core/table_set.hpp"
#include "regen/grid_sweep.hpp"

namespace cf {

// Tables over (soc_pct, motor_speed_rpm), row-major, speed fastest:
//   regen_torque_opt_Nm       tau*, optimal regen torque (magnitude, >= 0)   [ECU]
//   regen_objective_W         J* = P_reg + alpha at tau*
//   regen_charge_current_A    battery charge current at tau* (> 0 charging)
//   regen_terminal_voltage_V  battery terminal voltage at tau*
//   regen_power_terminal_W    V_b I at tau*
//   regen_power_stored_W      V_oc I eta_b at tau*
//   regen_binding_limit       RegenBinding code: what stops tau* rising
// and over motor_speed_rpm:
//   motor_gen_torque_max_Nm   the motor's generating-torque limit          [ECU]
// Tables marked [ECU] carry the attribute ecu = "yes": they go into the C
// header of the main job.
TableSet regen_table_set(const std::string& name, const RegenProblem& problem, const RegenSweep& sweep,
                         const Provenance& provenance);

// The tables with attribute ecu = "yes" (and the set's metadata).
TableSet ecu_subset(const TableSet& set);

// A few lines for people: sizes, range of tau*, where each limit binds.
std::string regen_summary(const RegenProblem& problem, const RegenSweep& sweep);

}  // namespace cf
