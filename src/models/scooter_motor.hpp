// The scooter's traction motor (SPEC B.1, B.5): the paper's envelope
// (torque_max up to the speed where it makes power_max, then constant power
// up to speed_max; the same envelope limits generating torque) and the
// efficiency map of a published motor, read as a loss map and scaled the
// ADVISOR way (models/motor.hpp):
// PM8 with its speed axis x1.6 (5000 -> 8000 rpm) and its torque axis
// x16.5/18.36 (its peak -> 16.5 N*m).
#pragma once

#include <filesystem>
#include <string>

#include "core/config.hpp"
#include "models/motor.hpp"
#include "plant_scooter.h"

namespace cf {

// [motor] of a scooter config.
struct ScooterMotorParams {
  // SPEC B.5 traction drive: "map" (the efficiency map below) or "ideal"
  // (lossless motor: P_m = P_wheel / (eta_g eta_b) within the envelope; the
  // paper's plant, calib/scooter_paper.toml). The map is read either way.
  std::string model = "map";
  std::filesystem::path map;     // efficiency map component file
  double torque_scale = 1;       // multiplies the map's torque axis
  double speed_scale = 1;        // multiplies the map's speed axis
  double torque_max_Nm = 0;      // envelope: low-speed torque (paper 16.5)
  double power_max_W = 0;        // envelope: constant-power region (paper 5 kW)
  double speed_max_rad_s = 0;    // envelope: top speed (paper 8000 rpm)
  bool regen = true;             // regenerate while braking (SPEC B.5: default on)
};
const config::Schema<ScooterMotorParams>& scooter_motor_schema();

struct ScooterMotor {
  Motor map;  // scaled loss maps (drive and gen; gen mirrors the drive losses for PM8, see motor.hpp)
  double torque_max_Nm = 0;
  double power_max_W = 0;
  double speed_max_rad_s = 0;
  double corner_speed_rad_s = 0;  // power_max / torque_max (2894 rpm with the paper's values)
  bool regen = true;
  bool ideal = false;  // model = "ideal": efficiency 1 in both quadrants, the map unused
};

// Throws UserError (where = `where`) if the map's scaled speed axis does not
// reach speed_max (the map would be clamped where the motor runs).
ScooterMotor make_scooter_motor(const MotorMapData& map, const ScooterMotorParams& p, const std::string& where);

// The envelope as the plant kernels take it (plant/plant_scooter.h).
inline plant_scooter_motor motor_kernel(const ScooterMotor& m) {
  return plant_scooter_motor{m.torque_max_Nm, m.power_max_W, m.speed_max_rad_s, m.corner_speed_rad_s};
}

// Envelope torque (N*m, >= 0) at speed w (rad/s): torque_max below the corner
// speed, power_max / w above it, 0 beyond speed_max. Same for generating.
inline double envelope_torque_Nm(const ScooterMotor& m, double w_rad_s) {
  const plant_scooter_motor k = motor_kernel(m);
  return plant_scooter_envelope_Nm(&k, w_rad_s);
}

// Electrical power drawn (W, > 0) to give shaft torque tau (> 0) at speed w:
// tau w + P_loss,drive(w, tau) (the loss map, models/motor.hpp). Limits are
// not checked here.
inline double drive_electrical_power_W(const ScooterMotor& m, double tau_Nm, double w_rad_s) {
  return plant_scooter_drive_electrical_W(tau_Nm, w_rad_s,
                                          m.ideal ? 0.0 : m.map.drive_loss_W.clamped(w_rad_s, tau_Nm));
}

}  // namespace cf
