#include "models/vehicle.hpp"

namespace cf {

const config::Schema<VehicleParams>& vehicle_schema() {
  static const config::Schema<VehicleParams> s = [] {
    config::Schema<VehicleParams> d;
    d.real("mass_kg", &VehicleParams::mass_kg,
           {.min = 0.0, .max = 100000.0, .min_exclusive = true, .doc = "vehicle mass m_v, kg"})
        .real("rotating_mass_kg", &VehicleParams::rotating_mass_kg,
              {.default_value = 0.0, .min = 0.0, .max = 10000.0,
               .doc = "equivalent mass of the rotating parts (wheels, drivetrain, motor) m_rot, kg: m_eq = m_v + m_rot"})
        .real("frontal_area_m2", &VehicleParams::frontal_area_m2,
              {.min = 0.0, .max = 50.0, .min_exclusive = true, .doc = "frontal area A_f, m^2"})
        .real("drag_coefficient", &VehicleParams::drag_coefficient,
              {.min = 0.0, .max = 3.0, .doc = "aerodynamic drag coefficient C_d"})
        .real("wheel_radius_m", &VehicleParams::wheel_radius_m,
              {.min = 0.0, .max = 3.0, .min_exclusive = true, .doc = "tyre rolling radius R_w, m"})
        .real("rolling_resistance", &VehicleParams::rolling_resistance,
              {.min = 0.0, .max = 0.5, .doc = "rolling resistance coefficient c_rr"})
        .real("air_density_kg_m3", &VehicleParams::air_density_kg_m3,
              {.default_value = 1.2, .min = 0.0, .max = 2.0, .min_exclusive = true, .doc = "air density, kg/m^3"})
        .real("gravity_mps2", &VehicleParams::gravity_mps2,
              {.default_value = 9.81, .min = 9.7, .max = 9.9, .doc = "gravitational acceleration, m/s^2"});
    return d;
  }();
  return s;
}

const config::Schema<DrivetrainParams>& drivetrain_schema() {
  static const config::Schema<DrivetrainParams> s = [] {
    config::Schema<DrivetrainParams> d;
    d.real("gear_ratio", &DrivetrainParams::gear_ratio,
           {.min = 0.0, .max = 100.0, .min_exclusive = true, .doc = "motor speed / wheel speed"})
        .real("efficiency", &DrivetrainParams::efficiency,
              {.min = 0.0, .max = 1.0, .min_exclusive = true, .doc = "drivetrain efficiency eta_trans"});
    return d;
  }();
  return s;
}

}  // namespace cf
