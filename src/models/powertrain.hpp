// The motor's electrical powers over the models (models/motor.hpp), SPEC
// A.4: the lookups here, the equations in the plant kernels
// (src/plant/plant_motor.h). The forward simulator's battery step and
// discharge limit are the shared loop's (src/plant/plant_ev_sim.h).
//
// Motor (loss maps, SPEC B.5), driving: P_dis = tau w + P_loss,drive(w, tau);
// generating: P_reg = tau w - P_loss,gen(w, tau). Battery: the inverter's DC power P_e flows through
// R_conn into the Rint pack, R_b = R_chg when charging (P_e < 0), R_dis
// otherwise; demands beyond P_max are delivered at P_max and flagged.
#pragma once

#include "models/battery.hpp"
#include "models/motor.hpp"
#include "plant_battery.h"
#include "plant_motor.h"

namespace cf {

// Electrical power into the inverter (W, >= 0) while driving with torque tau
// (N*m, >= 0) at speed w (rad/s). `hint`: the map cells of a previous call,
// where the search starts (Lut2::clamped_near); the result does not depend on it.
inline double drive_electrical_power(const Motor& m, double tau_Nm, double w_rad_s, Lut2::Hint& hint) {
  if (!plant_motor_drives(tau_Nm, w_rad_s)) return 0.0;  // no lookup
  return plant_motor_drive_power(tau_Nm, w_rad_s, m.drive_loss_W.clamped_near(w_rad_s, tau_Nm, hint));
}
inline double drive_electrical_power(const Motor& m, double tau_Nm, double w_rad_s) {
  Lut2::Hint hint;
  return drive_electrical_power(m, tau_Nm, w_rad_s, hint);
}

// One step's battery quantities (plant_battery_step): current_A (> 0
// discharging), voc_V, r_ohm (R_b used, without R_conn), terminal_V,
// p_bus_W (delivered), p_terminal_W, p_chemical_W, loss_internal_W,
// loss_connection_W, p_stored_W, soc_end, power_limited.
using BatteryStep = plant_battery_step;

}  // namespace cf
