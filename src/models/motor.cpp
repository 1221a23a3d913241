#include "models/motor.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

namespace {

// How a node's efficiency becomes its loss (SPEC B.5), with P = |tau w| (W):
// kMotoring: eta = mechanical out / electrical in, loss = P (1/eta - 1);
// kGenerating: eta = electrical out / mechanical in, loss = P (1 - eta).
enum class LossRule { kMotoring, kGenerating };

double node_loss_W(double p_mech_W, double eta, LossRule rule) {
  return rule == LossRule::kMotoring ? p_mech_W * (1.0 / eta - 1.0) : p_mech_W * (1.0 - eta);
}

// One quadrant's loss map [speed][k] over the (scaled) speeds and torque
// magnitudes tau[k] (ascending, tau[0] = 0), from the file's columns cols[k].
// The zero-torque column is the loss extrapolated linearly from the two
// lowest non-zero torques, clamped at >= 0 (the file's value there is a
// placeholder and not used).
std::vector<double> quadrant_loss_W(const MotorMapData& map, const std::vector<double>& speed,
                                    const std::vector<double>& tau, const std::vector<std::size_t>& cols,
                                    LossRule rule) {
  const std::size_t nt = map.torque_Nm.size(), nk = cols.size();
  std::vector<double> loss(speed.size() * nk);
  for (std::size_t i = 0; i < speed.size(); ++i) {
    double* row = &loss[i * nk];
    for (std::size_t k = 1; k < nk; ++k) row[k] = node_loss_W(tau[k] * speed[i], map.efficiency[i * nt + cols[k]], rule);
    const double t1 = tau[1], t2 = tau[2];
    row[0] = std::max(0.0, row[1] - t1 * (row[2] - row[1]) / (t2 - t1));
  }
  return loss;
}

}  // namespace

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
  std::vector<std::size_t> gen_cols, drive_cols;  // |tau| ascending, the zero column first
  for (std::size_t j = nt; j-- > 0;)
    if (map.torque_Nm[j] <= 0) gen_cols.push_back(j);
  for (std::size_t j = 0; j < nt; ++j)
    if (map.torque_Nm[j] >= 0) drive_cols.push_back(j);
  if (gen_cols.empty() || drive_cols.empty() || map.torque_Nm[gen_cols.front()] != 0.0)
    throw UserError(w, "grid.torque_Nm: must contain 0 and both negative and positive torques");
  if (gen_cols.size() < 3 || drive_cols.size() < 3)
    throw UserError(w, "grid.torque_Nm: needs at least two non-zero torques on each side of 0 (the zero-torque "
                       "loss is extrapolated from the two lowest)");

  // A measured generating efficiency (both_given) is electrical out /
  // mechanical in; a mirrored one carries the motoring loss (README).
  const LossRule gen_rule =
      map.quadrants == EfficiencyQuadrants::kBothGiven ? LossRule::kGenerating : LossRule::kMotoring;
  std::vector<double> gen_tau, drive_tau;
  for (std::size_t j : gen_cols) gen_tau.push_back(-map.torque_Nm[j] * torque_scale);
  for (std::size_t j : drive_cols) drive_tau.push_back(map.torque_Nm[j] * torque_scale);
  const std::vector<double> gen_loss = quadrant_loss_W(map, speed, gen_tau, gen_cols, gen_rule);
  const std::vector<double> drive_loss = quadrant_loss_W(map, speed, drive_tau, drive_cols, LossRule::kMotoring);
  m.drive_loss_max_W = *std::max_element(drive_loss.begin(), drive_loss.end());
  m.gen_loss_W = Lut2(speed_axis, Axis(gen_tau, w + ": generating torque axis"), gen_loss, w + ": generating loss");
  m.drive_loss_W =
      Lut2(speed_axis, Axis(drive_tau, w + ": motoring torque axis"), drive_loss, w + ": motoring loss");
  return m;
}

double gen_torque_max(const Motor& m, double w_rad_s) {
  if (w_rad_s > m.speed_max_rad_s * (1.0 + 1e-12)) return 0.0;
  return m.gen_torque_max_Nm.clamped(w_rad_s);
}

}  // namespace cf
