#include "models/motor.hpp"

#include <cmath>

#include "core/format.hpp"

namespace cf {

const config::Schema<MotorParams>& motor_schema() {
  static const config::Schema<MotorParams> s = [] {
    config::Schema<MotorParams> d;
    d.path("map", &MotorParams::map, {.doc = "motor map component file"})
        .real("torque_scale", &MotorParams::torque_scale,
              {.default_value = 1.0, .min = 0.0, .max = 100.0, .min_exclusive = true,
               .doc = "multiplies the map's torque axis and torque limits"})
        .real("speed_scale", &MotorParams::speed_scale,
              {.default_value = 1.0, .min = 0.0, .max = 100.0, .min_exclusive = true,
               .doc = "multiplies the map's speed axis"});
    return d;
  }();
  return s;
}

Motor make_motor(const MotorMapData& map, double torque_scale, double speed_scale) {
  if (!(torque_scale > 0 && std::isfinite(torque_scale)) || !(speed_scale > 0 && std::isfinite(speed_scale)))
    throw UserError(map.file.generic_string(), "motor scales must be finite and > 0 (torque_scale " +
                                                   num(torque_scale) + ", speed_scale " + num(speed_scale) + ")");
  const std::string w = map.file.generic_string();
  Motor m;
  m.torque_scale = torque_scale;
  m.speed_scale = speed_scale;
  std::vector<double> speed;
  for (double s : map.speed_rad_s) speed.push_back(s * speed_scale);
  m.speed_max_rad_s = speed.back();
  Axis speed_axis(speed, w + ": speed axis");

  std::vector<double> tmax, tgen;
  for (std::size_t i = 0; i < speed.size(); ++i) {
    tmax.push_back(map.max_torque_Nm[i] * torque_scale);
    tgen.push_back(-map.max_gen_torque_Nm[i] * torque_scale);
  }
  m.drive_torque_max_Nm = Lut1(speed_axis, tmax, w + ": max torque");
  m.gen_torque_max_Nm = Lut1(speed_axis, tgen, w + ": max generating torque");

  // Split the signed torque grid into the two quadrants, as magnitudes.
  const std::size_t nt = map.torque_Nm.size();
  std::vector<std::size_t> gen_cols, drive_cols;  // gen: |tau| ascending
  for (std::size_t j = nt; j-- > 0;)
    if (map.torque_Nm[j] <= 0) gen_cols.push_back(j);
  for (std::size_t j = 0; j < nt; ++j)
    if (map.torque_Nm[j] >= 0) drive_cols.push_back(j);
  if (gen_cols.empty() || drive_cols.empty() || map.torque_Nm[gen_cols.front()] != 0.0)
    throw UserError(w, "grid.torque_Nm: must contain 0 and both negative and positive torques");

  const bool mirrored_losses = map.quadrants != EfficiencyQuadrants::kBothGiven;
  std::vector<double> gen_tau, gen_eta, drive_tau, drive_eta;
  for (std::size_t j : gen_cols) gen_tau.push_back(-map.torque_Nm[j] * torque_scale);
  for (std::size_t j : drive_cols) drive_tau.push_back(map.torque_Nm[j] * torque_scale);
  for (std::size_t i = 0; i < speed.size(); ++i) {
    for (std::size_t j : gen_cols) {
      double eta = map.efficiency[i * nt + j];
      gen_eta.push_back(mirrored_losses ? 2.0 - 1.0 / eta : eta);
    }
    for (std::size_t j : drive_cols) drive_eta.push_back(map.efficiency[i * nt + j]);
  }
  m.gen_efficiency = Lut2(speed_axis, Axis(gen_tau, w + ": generating torque axis"), gen_eta,
                          w + ": generating efficiency");
  m.drive_efficiency = Lut2(speed_axis, Axis(drive_tau, w + ": motoring torque axis"), drive_eta,
                            w + ": motoring efficiency");
  return m;
}

double gen_torque_max(const Motor& m, double w_rad_s) {
  if (w_rad_s > m.speed_max_rad_s * (1.0 + 1e-12)) return 0.0;
  return m.gen_torque_max_Nm.clamped(w_rad_s);
}

}  // namespace cf
