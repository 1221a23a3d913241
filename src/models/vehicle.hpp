// Vehicle body and drivetrain parameters (SPEC A.1, A.2). The longitudinal
// dynamics that use them live beside these declarations.
#pragma once

#include "core/config.hpp"
#include "plant_road.h"

namespace cf {

// [vehicle] in a config. SI values.
struct VehicleParams {
  double mass_kg = 0;             // m_v, vehicle mass (with the wheels)
  double rotating_mass_kg = 0;    // m_rot: equivalent mass of wheels, drivetrain, motor; m_eq = m_v + m_rot
  double frontal_area_m2 = 0;     // A_f
  double drag_coefficient = 0;    // C_d, -
  double wheel_radius_m = 0;      // R_w, tyre rolling radius
  double rolling_resistance = 0;  // c_rr, -: F_roll = c_rr m_v g cos(theta)
  double air_density_kg_m3 = 0;   // rho_air
  double gravity_mps2 = 9.81;
};
const config::Schema<VehicleParams>& vehicle_schema();

// [drivetrain]: single-speed reduction between motor and wheels.
struct DrivetrainParams {
  double gear_ratio = 0;  // n_trans = motor speed / wheel speed, -
  double efficiency = 1;  // eta_trans, -; in regen P_shaft = eta_trans * P_wheel (SPEC A.2)
};
const config::Schema<DrivetrainParams>& drivetrain_schema();

// m_eq = m_v + m_rot (SPEC A.2).
inline double equivalent_mass_kg(const VehicleParams& v) { return plant_equivalent_mass_kg(v.mass_kg, v.rotating_mass_kg); }

}  // namespace cf
