#include "components/engine_map.hpp"

#include "components/component_file.hpp"
#include "core/config.hpp"
#include "core/format.hpp"
#include "core/lut.hpp"

namespace cf {

EngineMapData load_engine_map(const std::filesystem::path& file) {
  ComponentFile f(file);
  Problems& pr = f.problems();
  EngineMapData e;
  e.file = file;
  e.description = f.text("meta.description", false).value_or("");

  auto axis = [&](const char* key) {
    auto v = f.reals(key);
    if (v) {
      try {
        Axis a(*v, f.where(key) + ": " + key);
        if (!(v->front() > 0)) {
          pr.add(f.where(key), std::string(key) + "[0] = " + num(v->front()) + ": must be > 0");
          v.reset();
        }
      } catch (const UserError& err) {
        for (const auto& p : err.problems()) pr.add(p);
        v.reset();
      }
    }
    return v;
  };
  auto speed_rpm = axis("grid.speed_rpm");
  auto torque = axis("grid.torque_Nm");
  if (speed_rpm && torque) {
    for (double r : *speed_rpm) e.speed_rad_s.push_back(r * config::kRpmToRadPerS);
    e.torque_Nm = *torque;
    const std::size_t ns = speed_rpm->size(), nt = torque->size();
    auto map = [&](const char* key, bool allow_zero) {
      auto v = f.matrix(key, ns, nt);
      if (!v) return std::vector<double>{};
      for (std::size_t k = 0; k < v->size(); ++k) {
        double x = (*v)[k];
        if (allow_zero ? !(x >= 0) : !(x > 0)) {
          pr.add(f.where(key), std::string(key) + "[" + std::to_string(k / nt) + "][" + std::to_string(k % nt) +
                                   "] = " + num(x) + (allow_zero ? ": must be >= 0" : ": must be > 0"));
          break;
        }
      }
      return *v;
    };
    e.fuel_g_per_s = map("map.fuel_g_per_s", true);
    e.bsfc_g_per_kWh = map("map.bsfc_g_per_kWh", false);
    if (auto v = f.reals("limits.max_torque_Nm")) {
      if (v->size() != ns)
        pr.add(f.where("limits.max_torque_Nm"), "limits.max_torque_Nm: has " + std::to_string(v->size()) +
                                                    " values, must have one per speed breakpoint (" +
                                                    std::to_string(ns) + ")");
      else
        e.max_torque_Nm = *v;
    }
  }
  auto positive = [&](const char* key) {
    auto v = f.real(key);
    if (v && !(*v > 0)) pr.add(f.where(key), std::string(key) + " = " + num(*v) + ": must be > 0");
    return v.value_or(0);
  };
  e.fuel_lhv_J_per_g = positive("fuel.lhv_J_per_g");
  e.fuel_density_g_per_L = positive("fuel.density_g_per_L");
  pr.throw_if_any();
  return e;
}

}  // namespace cf
