#include "models/scooter_motor.hpp"

#include "core/format.hpp"

namespace cf {

const config::Schema<ScooterMotorParams>& scooter_motor_schema() {
  static const config::Schema<ScooterMotorParams> s = [] {
    config::Schema<ScooterMotorParams> d;
    d.text("model", &ScooterMotorParams::model,
           {.default_value = "map", .choices = {"ideal", "map"},
            .doc = "traction drive: ideal (lossless motor, P_m = P_wheel / eta_transmission) or map (efficiency map)"})
        .path("map", &ScooterMotorParams::map, {.doc = "motor efficiency map component file"})
        .real("torque_scale", &ScooterMotorParams::torque_scale,
              {.min = 0.0, .max = 100.0, .min_exclusive = true, .doc = "multiplies the map's torque axis"})
        .real("speed_scale", &ScooterMotorParams::speed_scale,
              {.min = 0.0, .max = 100.0, .min_exclusive = true, .doc = "multiplies the map's speed axis"})
        .real("torque_max_Nm", &ScooterMotorParams::torque_max_Nm,
              {.min = 0.0, .max = 1000.0, .min_exclusive = true, .doc = "envelope low-speed torque, N*m"})
        .real("power_max_kW", &ScooterMotorParams::power_max_W,
              {.scale = config::kKwToW, .min = 0.0, .max = 1000.0, .min_exclusive = true,
               .doc = "envelope constant power, kW"})
        .real("speed_max_rpm", &ScooterMotorParams::speed_max_rad_s,
              {.scale = config::kRpmToRadPerS, .min = 0.0, .max = 50000.0, .min_exclusive = true,
               .doc = "motor top speed, rpm"})
        .boolean("regen", &ScooterMotorParams::regen,
                 {.default_value = true, .doc = "regenerate while braking (limited by torque and charge current)"});
    return d;
  }();
  return s;
}

ScooterMotor make_scooter_motor(const MotorMapData& map, const ScooterMotorParams& p, const std::string& where) {
  ScooterMotor m;
  m.map = make_motor(map, p.torque_scale, p.speed_scale);
  if (m.map.speed_max_rad_s < p.speed_max_rad_s * (1.0 - 1e-9))
    throw UserError(where, "motor.speed_max_rpm = " + num(p.speed_max_rad_s / config::kRpmToRadPerS) +
                               ": beyond the scaled map's top speed " +
                               num(m.map.speed_max_rad_s / config::kRpmToRadPerS) + " rpm (" +
                               map.file.filename().string() + " x speed_scale)");
  m.torque_max_Nm = p.torque_max_Nm;
  m.power_max_W = p.power_max_W;
  m.speed_max_rad_s = p.speed_max_rad_s;
  m.corner_speed_rad_s = p.power_max_W / p.torque_max_Nm;
  m.regen = p.regen;
  m.ideal = p.model == "ideal";
  return m;
}

}  // namespace cf
