#include "ev/regen_limit.hpp"

#include "regen/regen_temperature.hpp"

#include "core/format.hpp"
#include "plant_interp.h"
#include "regen/grid_sweep.hpp"

namespace cf {

double RegenLimit::at_temperature(double soc, double w_rad_s, double battery_C, Lut2::Hint& hint) const {
  const plant_cell c = plant_locate(temperature_C.data(), temperature_C.size(), battery_C);
  const double x = soc * 100.0, y = w_rad_s * (1.0 / config::kRpmToRadPerS);
  // Every plane has the same (SOC, speed) axes: one hint serves both.
  const double lo = planes[c.i].clamped_near(x, y, hint);
  if (c.t == 0.0) return lo;
  return plant_lerp(lo, planes[c.i + 1].clamped_near(x, y, hint), c.t);
}

RegenLimit RegenLimit::plane_at(double battery_C) const {
  RegenLimit r;
  r.plane_temperature_C = battery_C;
  if (planes.empty()) {
    r.torque_Nm = torque_Nm;
    return r;
  }
  const plant_cell c = plant_locate(temperature_C.data(), temperature_C.size(), battery_C);
  const Lut2& lo = planes[c.i];
  if (c.t == 0.0) {
    r.torque_Nm = lo;
    return r;
  }
  const Lut2& hi = planes[c.i + 1];
  std::vector<double> z(lo.values().size());
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = plant_lerp(lo.values()[k], hi.values()[k], c.t);
  r.torque_Nm = Lut2(lo.x(), lo.y(), std::move(z), "regen table plane at " + num(battery_C) + " C");
  return r;
}

RegenLimit regen_limit_from_tables(const TableSet& set, const std::string& where, double battery_temperature_C) {
  const Table* t = set.find(kRegenTorqueTable);
  if (t == nullptr) throw UserError(where, "table set " + set.name + " has no table " + kRegenTorqueTable);
  if (t->axes.size() == 3 && t->axes[0].name == kBatteryTemperatureAxis) {
    RegenLimit r = regen_limit_from_tables(regen_tables_at_temperature(set, battery_temperature_C, where), where,
                                           battery_temperature_C);
    r.plane_temperature_C = battery_temperature_C;
    r.temperature_C = t->axes[0].breakpoints;
    for (double tb : r.temperature_C)
      r.planes.push_back(
          regen_limit_from_tables(regen_tables_at_temperature(set, tb, where), where, tb).torque_Nm);
    return r;
  }
  if (t->axes.size() != 2 || t->axes[0].name != "soc_pct" || t->axes[1].name != "motor_speed_rpm")
    throw UserError(where, std::string(kRegenTorqueTable) + ": must have axes (soc_pct, motor_speed_rpm)");
  for (double v : t->values)
    if (!(v >= 0.0)) throw UserError(where, std::string(kRegenTorqueTable) + ": holds " + num(v) + ": must be >= 0");
  RegenLimit r;
  r.torque_Nm = Lut2(Axis(t->axes[0].breakpoints, where + ": soc_pct"),
                     Axis(t->axes[1].breakpoints, where + ": motor_speed_rpm"), t->values,
                     where + ": " + kRegenTorqueTable);
  return r;
}

RegenLimit regen_limit_generating_curve(const Motor& motor) {
  const Lut1& curve = motor.gen_torque_max_Nm;
  std::vector<double> rpm;
  for (double w : curve.axis().values()) rpm.push_back(w / config::kRpmToRadPerS);
  std::vector<double> z;  // two SOC rows, 0 % and 100 %, both the curve
  for (int row = 0; row < 2; ++row) z.insert(z.end(), curve.values().begin(), curve.values().end());
  RegenLimit r;
  r.torque_Nm = Lut2(Axis({0.0, 100.0}, "soc_pct"), Axis(rpm, "generating curve: motor_speed_rpm"), std::move(z),
                     "generating-torque curve");
  return r;
}

void check_tables_match_config(const TableSet& set, const EvModel& model, const std::string& where) {
  const std::string cfg = model.provenance.config_name;
  if (set.provenance.inputs_sha256 != model.provenance.inputs_sha256)
    throw UserError(where, "table set " + set.name + " was built from inputs sha256 " +
                               set.provenance.inputs_sha256.substr(0, 16) + "... (config " +
                               set.provenance.config_name + "), not from " + cfg + " (" +
                               model.provenance.inputs_sha256.substr(0, 16) +
                               "...): another vehicle or a changed config; rebuild it with calforge regen build --config " +
                               cfg);
  const Table* t = set.find(kRegenTorqueTable);
  if (t == nullptr) throw UserError(where, "table set " + set.name + " has no table " + kRegenTorqueTable);
  const RegenProblem pb = make_regen_problem(model.motor, model.pack, model.config.regen);
  // A 3-D set (issue 21): the first axis is the battery temperature; the
  // inputs hash above already ties it to the config's regen.temperature_C.
  const std::size_t k = t->axes.size() == 3 && t->axes[0].name == kBatteryTemperatureAxis ? 1 : 0;
  if (t->axes.size() != 2 + k || t->axes[k].breakpoints != pb.soc_pct.values() ||
      t->axes[k + 1].breakpoints != pb.speed_rpm.values())
    throw UserError(where, std::string(kRegenTorqueTable) + ": its axes are not the SOC x speed grid of " + cfg +
                               "'s [regen]; rebuild it with calforge regen build --config " + cfg);
}

}  // namespace cf
