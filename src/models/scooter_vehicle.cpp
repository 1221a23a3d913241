#include "models/scooter_vehicle.hpp"

#include <cmath>

namespace cf {

const config::Schema<ScooterVehicleParams>& scooter_vehicle_schema() {
  static const config::Schema<ScooterVehicleParams> s = [] {
    config::Schema<ScooterVehicleParams> d;
    d.real("mass_kg", &ScooterVehicleParams::mass_kg,
           {.min = 0.0, .max = 2000.0, .min_exclusive = true, .doc = "scooter + rider mass m0, kg"})
        .real("road_load_a_N_per_kg", &ScooterVehicleParams::road_load_a_N_per_kg,
              {.min = 0.0, .max = 1.0, .doc = "A(m0) = a * m0, N (paper eq 7)"})
        .real("road_load_b_N_per_kmh2_per_kg", &ScooterVehicleParams::road_load_b_N_per_kmh2_per_kg,
              {.min = 0.0, .max = 0.01, .doc = "B(m0) = b1 * m0 + b0, N/(km/h)^2 (paper eq 8)"})
        .real("road_load_b0_N_per_kmh2", &ScooterVehicleParams::road_load_b0_N_per_kmh2,
              {.min = 0.0, .max = 1.0, .doc = "b0 of B(m0), N/(km/h)^2"})
        .real("gravity_mps2", &ScooterVehicleParams::gravity_mps2,
              {.default_value = 9.81, .min = 9.7, .max = 9.9, .doc = "gravitational acceleration, m/s^2"});
    return d;
  }();
  return s;
}

const config::Schema<ScooterTransmissionParams>& scooter_transmission_schema() {
  static const config::Schema<ScooterTransmissionParams> s = [] {
    config::Schema<ScooterTransmissionParams> d;
    const config::Integer teeth{.min = 1, .max = 1000, .doc = "number of teeth"};
    const config::Real eff{.min = 0.0, .max = 1.0, .min_exclusive = true, .doc = "stage efficiency, -"};
    d.integer("gearbox_teeth_in", &ScooterTransmissionParams::gearbox_teeth_in, teeth)
        .integer("gearbox_teeth_out", &ScooterTransmissionParams::gearbox_teeth_out, teeth)
        .real("gearbox_efficiency", &ScooterTransmissionParams::gearbox_efficiency, eff)
        .integer("belt_teeth_in", &ScooterTransmissionParams::belt_teeth_in, teeth)
        .integer("belt_teeth_out", &ScooterTransmissionParams::belt_teeth_out, teeth)
        .real("belt_efficiency", &ScooterTransmissionParams::belt_efficiency, eff)
        .real("tyre_diameter_m", &ScooterTransmissionParams::tyre_diameter_m,
              {.min = 0.0, .max = 2.0, .min_exclusive = true, .doc = "tyre outer diameter, m"});
    return d;
  }();
  return s;
}

ScooterDrivetrain make_drivetrain(const ScooterTransmissionParams& t) {
  ScooterDrivetrain d;
  d.ratio = (static_cast<double>(t.gearbox_teeth_out) / t.gearbox_teeth_in) *
            (static_cast<double>(t.belt_teeth_out) / t.belt_teeth_in);
  d.efficiency = t.gearbox_efficiency * t.belt_efficiency;
  d.wheel_radius_m = 0.5 * t.tyre_diameter_m;
  return d;
}

double wheel_force_N(const ScooterVehicleParams& p, double v, double a, double alpha) {
  const plant_scooter_body b = body_kernel(p);
  return plant_scooter_wheel_force_N(&b, v, a, std::sin(alpha), std::cos(alpha));
}

}  // namespace cf
