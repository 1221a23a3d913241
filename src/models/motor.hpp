// Traction motor + inverter (SPEC A.4, B.5): torque limits vs speed and the
// LOSS maps, built from a published efficiency map (components/motor_map.hpp)
// scaled ADVISOR's way: the torque axis and the torque limits are multiplied
// by torque_scale, the speed axis by speed_scale, efficiencies unchanged at
// the (scaled) nodes.
//
// Motor maps are loss maps (SPEC B.5): every node of the efficiency map
// becomes the electrical loss there, P_loss = |tau w| (1/eta - 1) (motoring,
// and the generating half of a loss-mirrored map); |tau w| (1 - eta) for a
// measured generating efficiency (both_given: PM49). The zero-torque column,
// a placeholder in ADVISOR maps (PM8: eta = 0.1), is replaced by the loss
// extrapolated linearly from the two lowest non-zero torques (clamped at >= 0);
// at zero speed the loss is 0 (|tau w| = 0). The loss is what is interpolated
// (bilinear, clamped at the edges), and the efficiencies are derived from it:
// tau w / (tau w + loss) motoring, in (0, 1]; 1 - loss / (tau w) generating.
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
  // Electrical loss while generating (W, >= 0) over (speed rad/s, torque
  // magnitude N*m): P_reg = tau w - loss. For maps whose generating half
  // mirrors the motoring LOSSES (symmetric_given, motoring_only_mirrored) the
  // node loss is the motoring one, so the effective efficiency there is
  // 2 - 1/eta (calib/components/README.md); for both_given (PM49) it is eta.
  Lut2 gen_loss_W;
  // Electrical loss while motoring (W, >= 0) over (speed, torque >= 0):
  // P_dis = tau w + loss.
  Lut2 drive_loss_W;
  double drive_loss_max_W = 0;  // largest node of drive_loss_W: P_dis <= tau w + this everywhere
  double speed_max_rad_s = 0;   // top of the map's speed axis (scaled)
  double torque_scale = 1;
  double speed_scale = 1;
};

// Builds the scaled model; throws UserError on invalid scales or a quadrant
// with fewer than two non-zero torques (no zero-torque extrapolation).
Motor make_motor(const MotorMapData& map, double torque_scale, double speed_scale);

// Largest generating torque magnitude at speed w (rad/s, >= 0); 0 beyond the
// map's top speed (the motor may not run there: not extrapolated, not clamped).
double gen_torque_max(const Motor& m, double w_rad_s);

// Electrical power out of the inverter (W, > 0 into the DC bus) when the
// motor brakes with torque magnitude tau (N*m) at speed w (rad/s):
// P_e = tau * w - P_loss,gen(w, tau)   (thesis eq 3.10 in loss form; < 0
// where the loss exceeds the shaft power). Does not check limits.
// `hint`: the map cell of a previous call, where the search starts
// (Lut2::clamped_near); the result does not depend on it.
inline double gen_electrical_power(const Motor& m, double tau_Nm, double w_rad_s, Lut2::Hint& hint) {
  return plant_motor_gen_power(tau_Nm, w_rad_s, m.gen_loss_W.clamped_near(w_rad_s, tau_Nm, hint));
}
inline double gen_electrical_power(const Motor& m, double tau_Nm, double w_rad_s) {
  Lut2::Hint hint;
  return gen_electrical_power(m, tau_Nm, w_rad_s, hint);
}

// The efficiencies derived from the loss maps at (w, tau), w and tau > 0
// (plant_motor.h): motoring tau w / (tau w + loss), in (0, 1]; generating
// 1 - loss / (tau w), <= 1 (<= 0 where generating would cost power).
inline double drive_efficiency(const Motor& m, double w_rad_s, double tau_Nm) {
  return plant_motor_drive_efficiency(tau_Nm, w_rad_s, m.drive_loss_W.clamped(w_rad_s, tau_Nm));
}
inline double gen_efficiency(const Motor& m, double w_rad_s, double tau_Nm) {
  return plant_motor_gen_efficiency(tau_Nm, w_rad_s, m.gen_loss_W.clamped(w_rad_s, tau_Nm));
}

}  // namespace cf
