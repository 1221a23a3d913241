// Longitudinal dynamics of the car (SPEC A.2, thesis eqs 2.7-2.10, 3.12-3.15)
// as a pure step function, and the drivetrain conversions between motor
// torque and wheel force.
//
//   m_eq dV/dt = F_drv - F_brk,mech - F_brk,reg - F_roll - F_aero - F_grade
//   m_eq = m_v + 4 m_w
//   F_drv   = tau_motor n eta / R_w              (driving, tau_motor > 0)
//   F_brk,reg = tau_reg n / (R_w eta)            (regenerating; see below)
//   F_roll  = c_rr m_v g cos(theta)              (only while V > 0)
//   F_aero  = 1/2 rho C_d A_f V^2
//   F_grade = m_v g sin(theta)                   (> 0 uphill)
//
// The regen drivetrain convention (the drivetrain keeps a share of the wheel
// power, P_shaft = eta P_wheel) is stated once, in the C runtime
// (runtime/cf_regen_blend.h: cf_regen_force_per_torque), and used here.
//
// Integration: explicit Euler on the speed with the forces of the start of
// the step, V_end = V + dt F_net / m_eq. Each force's work over the step is
// F * V_mean * dt with V_mean = (V + V_end) / 2, so that the sum of the works
// equals 1/2 m_eq (V_end^2 - V^2) exactly (up to rounding): the energy ledger
// (ev/energy_ledger.hpp) closes by construction of the step, not by fitting.
//
// Never reverses: if a step would end below 0, the car stops INSIDE the step,
// at the fraction s of it where V reaches 0, and every force vanishes for the
// rest of it (at standstill the brakes hold without work and rolling
// resistance does not push backwards). The step then reports all forces
// scaled by s (their time average), and V_end = 0.
#pragma once

#include "models/vehicle.hpp"
#include "cf_regen_blend.h"

#include <cmath>

namespace cf {

// Wheel force per N*m of motor torque while driving: n eta / R_w (N per N*m).
inline double drive_force_per_torque(const VehicleParams& v, const DrivetrainParams& d) {
  return d.gear_ratio * d.efficiency / v.wheel_radius_m;
}
// Wheel force per N*m of regen torque: n / (R_w eta) (N per N*m), SPEC A.2.
inline double regen_force_per_torque(const VehicleParams& v, const DrivetrainParams& d) {
  return cf_regen_force_per_torque(d.gear_ratio, v.wheel_radius_m, d.efficiency);
}
// Motor speed (rad/s) at vehicle speed V (m/s): no slip, V = R_w w_wheel.
inline double motor_speed_rad_s(const VehicleParams& v, const DrivetrainParams& d, double speed_mps) {
  return speed_mps * d.gear_ratio / v.wheel_radius_m;
}

// Resistive forces of the road at speed V (m/s) and road angle theta (rad), N.
struct RoadLoad {
  double roll_N = 0;   // >= 0, 0 at standstill
  double aero_N = 0;   // >= 0
  double grade_N = 0;  // signed, > 0 uphill
};
// The car's road-load coefficients, formed once per run in the order the
// per-step formulas used to form them, so that the forces are the same
// doubles: F_roll = roll_N cos(theta) (V > 0), F_aero = aero_N_per_mps2 V^2,
// F_grade = weight_N sin(theta).
struct RoadLoadCoeffs {
  double roll_N = 0;           // c_rr m_v g, N
  double aero_N_per_mps2 = 0;  // 1/2 rho C_d A_f, N/(m/s)^2
  double weight_N = 0;         // m_v g, N
};
inline RoadLoadCoeffs road_load_coeffs(const VehicleParams& v) {
  return {v.rolling_resistance * v.mass_kg * v.gravity_mps2, 0.5 * v.air_density_kg_m3 * v.drag_coefficient * v.frontal_area_m2,
          v.mass_kg * v.gravity_mps2};
}
// cos and sin of a road angle (rad); exactly 1 and 0 on the flat without libm.
struct Slope {
  double cos = 1, sin = 0;
};
inline Slope slope_of(double grade_rad) {
  if (grade_rad == 0.0) return {};
  return {std::cos(grade_rad), std::sin(grade_rad)};
}
inline RoadLoad road_load(const RoadLoadCoeffs& k, double speed_mps, const Slope& slope) {
  RoadLoad r;
  r.roll_N = speed_mps > 0.0 ? k.roll_N * slope.cos : 0.0;
  r.aero_N = k.aero_N_per_mps2 * speed_mps * speed_mps;
  r.grade_N = k.weight_N * slope.sin;
  return r;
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

// What happened over one step; forces are their averages over the step
// (scaled by `moving_fraction` when the car stopped inside it).
struct LongitudinalStep {
  double speed_end_mps = 0;
  double speed_mean_mps = 0;    // (V + V_end) / 2: work of force F is F * speed_mean * dt
  double distance_m = 0;        // speed_mean * dt
  double moving_fraction = 1;   // s in [0, 1]: share of the step before standstill
  double drive_N = 0, friction_N = 0, regen_N = 0;
  RoadLoad road;
};

// One step from speed V (m/s) with the road load `road` at V (road_load()).
// m_eq: equivalent_mass_kg(v), and inv_m_eq = 1 / m_eq, passed in so that
// the loop neither recomputes them nor divides on its critical path.
inline LongitudinalStep longitudinal_step(double m_eq, double inv_m_eq, double speed_mps, const RoadLoad& road,
                                          const LongitudinalInput& in) {
  LongitudinalStep st;
  st.road = road;
  st.drive_N = in.drive_N;
  st.friction_N = in.friction_N;
  st.regen_N = in.regen_N;
  const double net = in.drive_N - in.friction_N - in.regen_N - st.road.roll_N - st.road.aero_N - st.road.grade_N;
  double v_end = speed_mps + in.dt_s * net * inv_m_eq;
  if (v_end < 0.0) {
    // Propulsive and resisting sums (a downhill grade propels).
    const double prop = in.drive_N + (st.road.grade_N < 0.0 ? -st.road.grade_N : 0.0);
    const double res = in.friction_N + in.regen_N + st.road.roll_N + st.road.aero_N +
                       (st.road.grade_N > 0.0 ? st.road.grade_N : 0.0);
    // res > prop + m V / dt >= prop here, so s is in [0, 1).
    const double s = m_eq * speed_mps / (in.dt_s * (res - prop));
    st.moving_fraction = s;
    st.drive_N *= s;
    st.friction_N *= s;
    st.regen_N *= s;
    st.road.roll_N *= s;
    st.road.aero_N *= s;
    st.road.grade_N *= s;
    v_end = 0.0;
  }
  st.speed_end_mps = v_end;
  st.speed_mean_mps = 0.5 * (speed_mps + v_end);
  st.distance_m = st.speed_mean_mps * in.dt_s;
  return st;
}
// The same, with the road load formed from the car's parameters on a road at
// angle grade_rad (rad, > 0 uphill).
inline LongitudinalStep longitudinal_step(const VehicleParams& v, double m_eq, double inv_m_eq, double speed_mps,
                                          double grade_rad, const LongitudinalInput& in) {
  return longitudinal_step(m_eq, inv_m_eq, speed_mps, road_load(v, speed_mps, grade_rad), in);
}

}  // namespace cf
