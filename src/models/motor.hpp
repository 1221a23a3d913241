// Traction motor + inverter (SPEC A.4): torque limits vs speed and the
// efficiency map, built from a published map (components/motor_map.hpp)
// scaled ADVISOR's way: the torque axis and the torque limits are multiplied
// by torque_scale, the speed axis by speed_scale, efficiencies unchanged.
//
// Sign convention here: torques are MAGNITUDES (>= 0); "gen" functions are
// the generating (braking) quadrant, "drive" the motoring one.
#pragma once

#include <filesystem>

#include "components/motor_map.hpp"
#include "core/config.hpp"
#include "core/lut.hpp"
#include "plant_motor.h"

namespace cf {

// [motor] in a config.
struct MotorParams {
  std::filesystem::path map;  // component file (relative to the config's folder)
  double torque_scale = 1;    // -, multiplies torque axis and limits
  double speed_scale = 1;     // -, multiplies the speed axis
};
const config::Schema<MotorParams>& motor_schema();

struct Motor {
  Lut1 drive_torque_max_Nm;  // over speed (rad/s), continuous motoring limit, >= 0
  Lut1 gen_torque_max_Nm;    // over speed (rad/s), generating limit magnitude, >= 0
  // Generating efficiency (electrical out / mechanical in) over (speed rad/s,
  // torque magnitude N*m). For maps whose generating half mirrors the motoring
  // LOSSES (symmetric_given, motoring_only_mirrored) this is 2 - 1/eta, not
  // eta (calib/components/README.md); for both_given (PM49) it is eta itself.
  Lut2 gen_efficiency;
  // Motoring efficiency (mechanical out / electrical in) over (speed, torque >= 0).
  Lut2 drive_efficiency;
  double speed_max_rad_s = 0;  // top of the map's speed axis (scaled)
  double torque_scale = 1;
  double speed_scale = 1;
};

// Builds the scaled model; throws UserError on invalid scales.
Motor make_motor(const MotorMapData& map, double torque_scale, double speed_scale);

// Largest generating torque magnitude at speed w (rad/s, >= 0); 0 beyond the
// map's top speed (the motor may not run there: not extrapolated, not clamped).
double gen_torque_max(const Motor& m, double w_rad_s);

// Electrical power out of the inverter (W, > 0 into the DC bus) when the
// motor brakes with torque magnitude tau (N*m) at speed w (rad/s):
// P_e = tau * w * eta_gen(w, tau)   (thesis eq 3.10). Does not check limits.
// `hint`: the map cell of a previous call, where the search starts
// (Lut2::clamped_near); the result does not depend on it.
inline double gen_electrical_power(const Motor& m, double tau_Nm, double w_rad_s, Lut2::Hint& hint) {
  return plant_motor_gen_power(tau_Nm, w_rad_s, m.gen_efficiency.clamped_near(w_rad_s, tau_Nm, hint));
}
inline double gen_electrical_power(const Motor& m, double tau_Nm, double w_rad_s) {
  Lut2::Hint hint;
  return gen_electrical_power(m, tau_Nm, w_rad_s, hint);
}

}  // namespace cf
