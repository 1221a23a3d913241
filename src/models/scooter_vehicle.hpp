// The range-extender scooter's body and transmission (SPEC B.1, paper eqs
// 5-9) and its backward (quasi-static) longitudinal model: the speed trace is
// followed exactly, and the wheel force is
//   F = m0 dV/dt + A(m0) cos(alpha) + B(m0) V_kmh^2 + m0 g sin(alpha)
// with the paper's road load in km/h: A = a * m0 (N), B = b1 * m0 + b0
// (N/(km/h)^2). Pure functions of the parameters and the step.
#pragma once

#include "core/config.hpp"
#include "plant_scooter.h"

namespace cf {

// [vehicle] of a scooter config (SI inside).
struct ScooterVehicleParams {
  double mass_kg = 0;             // m0 = scooter + rider (paper: 120 + 80 kg)
  double road_load_a_N_per_kg = 0;         // A = a * m0, N (paper eq 7: 0.088)
  double road_load_b_N_per_kmh2_per_kg = 0;  // B = b1 * m0 + b0 (paper eq 8: 0.000015)
  double road_load_b0_N_per_kmh2 = 0;        // (paper eq 8: 0.02)
  double gravity_mps2 = 9.81;
};
const config::Schema<ScooterVehicleParams>& scooter_vehicle_schema();

// [transmission]: gearbox then belt between motor and wheel, and the tyre.
struct ScooterTransmissionParams {
  int gearbox_teeth_in = 0, gearbox_teeth_out = 0;  // 14 / 55
  double gearbox_efficiency = 1;                    // 0.95
  int belt_teeth_in = 0, belt_teeth_out = 0;        // 21 / 49
  double belt_efficiency = 1;                       // 0.90
  double tyre_diameter_m = 0;                       // 90/90-10: 0.3952 m
};
const config::Schema<ScooterTransmissionParams>& scooter_transmission_schema();

// Derived drivetrain constants.
struct ScooterDrivetrain {
  double ratio = 0;       // motor speed / wheel speed = (55/14)(49/21) = 9.1667
  double efficiency = 1;  // 0.95 * 0.90 = 0.855, both directions
  double wheel_radius_m = 0;
};
ScooterDrivetrain make_drivetrain(const ScooterTransmissionParams& t);

inline double road_load_A_N(const ScooterVehicleParams& v) { return v.road_load_a_N_per_kg * v.mass_kg; }
inline double road_load_B_N_per_kmh2(const ScooterVehicleParams& v) {
  return v.road_load_b_N_per_kmh2_per_kg * v.mass_kg + v.road_load_b0_N_per_kmh2;
}

// The body and the drivetrain as the plant kernels take them (plant/plant_scooter.h).
inline plant_scooter_body body_kernel(const ScooterVehicleParams& v) {
  return plant_scooter_body{v.mass_kg, road_load_A_N(v), road_load_B_N_per_kmh2(v), v.gravity_mps2};
}
inline plant_scooter_drivetrain drivetrain_kernel(const ScooterDrivetrain& d) {
  return plant_scooter_drivetrain{d.ratio, d.efficiency, d.wheel_radius_m};
}

// Wheel tractive force (N, > 0 propels) at speed v (m/s), acceleration a
// (m/s^2) on a road of angle alpha (rad, > 0 uphill). Rolling resistance and
// drag act only while moving (v > 0): at rest the brakes hold the scooter.
double wheel_force_N(const ScooterVehicleParams& p, double v_mps, double a_mps2, double alpha_rad);

// Road speed (m/s) at motor speed w (rad/s), and back.
inline double road_speed_mps(const ScooterDrivetrain& d, double w_rad_s) {
  const plant_scooter_drivetrain k = drivetrain_kernel(d);
  return plant_scooter_road_speed_mps(&k, w_rad_s);
}
inline double motor_speed_rad_s(const ScooterDrivetrain& d, double v_mps) {
  const plant_scooter_drivetrain k = drivetrain_kernel(d);
  return plant_scooter_motor_speed_rad_s(&k, v_mps);
}

}  // namespace cf
