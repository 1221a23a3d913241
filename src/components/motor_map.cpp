#include "components/motor_map.hpp"

#include "components/component_file.hpp"
#include "core/config.hpp"
#include "core/format.hpp"
#include "core/lut.hpp"

namespace cf {

namespace {
// Checks an axis through Axis's own rules, recording the problems.
void check_axis(const std::vector<double>& v, const std::string& where_key, Problems& problems) {
  try {
    Axis a(v, where_key);
  } catch (const UserError& e) {
    for (const auto& p : e.problems()) problems.add(p);
  }
}
}  // namespace

MotorMapData load_motor_map(const std::filesystem::path& file) {
  ComponentFile f(file);
  Problems& pr = f.problems();
  MotorMapData m;
  m.file = file;
  m.description = f.text("meta.description", false).value_or("");

  if (auto q = f.text("map.efficiency_quadrants")) {
    if (*q == "both_given") m.quadrants = EfficiencyQuadrants::kBothGiven;
    else if (*q == "symmetric_given") m.quadrants = EfficiencyQuadrants::kSymmetricGiven;
    else if (*q == "motoring_only_mirrored") m.quadrants = EfficiencyQuadrants::kMotoringOnlyMirrored;
    else
      pr.add(f.where("map.efficiency_quadrants"),
             "map.efficiency_quadrants = \"" + *q +
                 "\": must be one of both_given, symmetric_given, motoring_only_mirrored");
  }

  auto speed_rpm = f.reals("grid.speed_rpm");
  auto torque = f.reals("grid.torque_Nm");
  if (speed_rpm) {
    check_axis(*speed_rpm, f.where("grid.speed_rpm") + ": grid.speed_rpm", pr);
    if (speed_rpm->front() < 0)
      pr.add(f.where("grid.speed_rpm"), "grid.speed_rpm[0] = " + num(speed_rpm->front()) + ": must be >= 0");
    for (double r : *speed_rpm) m.speed_rad_s.push_back(r * config::kRpmToRadPerS);
  }
  if (torque) {
    check_axis(*torque, f.where("grid.torque_Nm") + ": grid.torque_Nm", pr);
    m.torque_Nm = *torque;
  }
  if (speed_rpm && torque) {
    const std::size_t ns = speed_rpm->size(), nt = torque->size();
    if (auto eff = f.matrix("map.efficiency", ns, nt)) {
      for (std::size_t k = 0; k < eff->size(); ++k) {
        double e = (*eff)[k];
        if (!(e > 0.0 && e <= 1.0)) {
          pr.add(f.where("map.efficiency"), "map.efficiency[" + std::to_string(k / nt) + "][" +
                                                std::to_string(k % nt) + "] = " + num(e) +
                                                ": efficiency must be in (0, 1]");
        }
      }
      m.efficiency = *eff;
    }
    auto check_len = [&](const char* key, std::optional<std::vector<double>>& v) {
      if (v && v->size() != ns) {
        pr.add(f.where(key), std::string(key) + ": has " + std::to_string(v->size()) +
                                 " values, must have one per speed breakpoint (" + std::to_string(ns) + ")");
        v.reset();
      }
    };
    auto tmax = f.reals("limits.max_torque_Nm");
    auto tgen = f.reals("limits.max_gen_torque_Nm");
    check_len("limits.max_torque_Nm", tmax);
    check_len("limits.max_gen_torque_Nm", tgen);
    if (tmax) {
      for (double t : *tmax)
        if (t < 0) {
          pr.add(f.where("limits.max_torque_Nm"), "limits.max_torque_Nm contains " + num(t) + ": must be >= 0");
          break;
        }
      m.max_torque_Nm = *tmax;
    }
    if (tgen) {
      for (double t : *tgen)
        if (t > 0) {
          pr.add(f.where("limits.max_gen_torque_Nm"),
                 "limits.max_gen_torque_Nm contains " + num(t) + ": must be <= 0 (generating is negative)");
          break;
        }
      m.max_gen_torque_Nm = *tgen;
    }
  }
  if (auto ot = f.real("limits.overtorque_factor", false)) {
    if (*ot < 1.0) pr.add(f.where("limits.overtorque_factor"), "limits.overtorque_factor = " + num(*ot) + ": must be >= 1");
    m.overtorque_factor = *ot;
  }
  pr.throw_if_any();
  return m;
}

}  // namespace cf
