// Longitudinal dynamics of the car (SPEC A.2) with the config's types: thin
// wrappers over the plant kernels (src/plant/plant_road.h, where the
// equations, the integration rule and the stop-inside-a-step rule are
// written once, for this simulator and calforge-rt alike).
//
// The regen drivetrain convention (the drivetrain keeps a share of the wheel
// power, P_shaft = eta P_wheel) is stated once, in the C runtime
// (runtime/cf_regen_blend.h: cf_regen_force_per_torque), and used here.
#pragma once

#include "models/vehicle.hpp"
#include "cf_regen_blend.h"
#include "plant_road.h"

namespace cf {

// Wheel force per N*m of motor torque while driving: n eta / R_w (N per N*m).
inline double drive_force_per_torque(const VehicleParams& v, const DrivetrainParams& d) {
  return plant_drive_force_per_torque(d.gear_ratio, d.efficiency, v.wheel_radius_m);
}
// Wheel force per N*m of regen torque: n / (R_w eta) (N per N*m), SPEC A.2.
inline double regen_force_per_torque(const VehicleParams& v, const DrivetrainParams& d) {
  return cf_regen_force_per_torque(d.gear_ratio, v.wheel_radius_m, d.efficiency);
}
// Motor speed (rad/s) at vehicle speed V (m/s): no slip, V = R_w w_wheel.
inline double motor_speed_rad_s(const VehicleParams& v, const DrivetrainParams& d, double speed_mps) {
  return plant_motor_speed_rad_s(speed_mps, d.gear_ratio, v.wheel_radius_m);
}

// Resistive forces of the road, N: roll_N (>= 0, 0 at standstill), aero_N
// (>= 0), grade_N (signed, > 0 uphill).
using RoadLoad = plant_road_load;
// The car's road-load coefficients, formed once per run: roll_N = c_rr m_v g,
// aero_N_per_mps2 = 1/2 rho C_d A_f, weight_N = m_v g.
using RoadLoadCoeffs = plant_road_coeffs;
inline RoadLoadCoeffs road_load_coeffs(const VehicleParams& v) {
  return plant_road_coeffs_of(v.mass_kg, v.gravity_mps2, v.rolling_resistance, v.air_density_kg_m3,
                              v.drag_coefficient, v.frontal_area_m2);
}
// cos_g and sin_g of a road angle (rad); exactly 1 and 0 on the flat without libm.
using Slope = plant_slope;
inline Slope slope_of(double grade_rad) { return plant_slope_of(grade_rad); }
inline RoadLoad road_load(const RoadLoadCoeffs& k, double speed_mps, const Slope& slope) {
  return plant_road_load_at(&k, speed_mps, slope);
}
inline RoadLoad road_load(const VehicleParams& v, double speed_mps, double grade_rad) {
  return road_load(road_load_coeffs(v), speed_mps, slope_of(grade_rad));
}

struct LongitudinalInput {
  double drive_N = 0;     // F_drv >= 0
  double friction_N = 0;  // F_brk,mech >= 0
  double regen_N = 0;     // F_brk,reg >= 0
  double dt_s = 0;        // > 0
};

// What happened over one step (plant_longitudinal): speed_end_mps,
// speed_mean_mps, distance_m, moving_fraction, the forces averaged over the
// step and the road load.
using LongitudinalStep = plant_longitudinal;

// One step from speed V (m/s) with the road load `road` at V (road_load()).
// m_eq: equivalent_mass_kg(v), and inv_m_eq = 1 / m_eq.
inline LongitudinalStep longitudinal_step(double m_eq, double inv_m_eq, double speed_mps, const RoadLoad& road,
                                          const LongitudinalInput& in) {
  return plant_longitudinal_step(m_eq, inv_m_eq, speed_mps, road, in.drive_N, in.friction_N, in.regen_N, in.dt_s);
}
// The same, with the road load formed from the car's parameters on a road at
// angle grade_rad (rad, > 0 uphill).
inline LongitudinalStep longitudinal_step(const VehicleParams& v, double m_eq, double inv_m_eq, double speed_mps,
                                          double grade_rad, const LongitudinalInput& in) {
  return longitudinal_step(m_eq, inv_m_eq, speed_mps, road_load(v, speed_mps, grade_rad), in);
}

}  // namespace cf
