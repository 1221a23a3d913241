#include "components/battery_cells.hpp"

#include <cmath>

#include "components/component_file.hpp"
#include "core/format.hpp"
#include "core/lut.hpp"

namespace cf {

namespace {

// [thermal] and the module's mass and cell count: every key required once
// the file has a [thermal] table; nullopt (problems recorded) if one is bad.
std::optional<CellThermalData> load_thermal(ComponentFile& f) {
  Problems& pr = f.problems();
  const std::size_t before = pr.size();
  auto read = [&](const char* key, double& out, bool zero_ok) {
    const auto v = f.real(key);
    if (!v) return;
    if (!(zero_ok ? *v >= 0.0 : *v > 0.0)) pr.add(f.where(key), std::string(key) + " = " + num(*v) +
                                                                 (zero_ok ? ": must be >= 0" : ": must be > 0"));
    out = *v;
  };
  CellThermalData t;
  read("module.mass_kg", t.module_mass_kg, false);
  double cells = 0;
  read("module.cells_in_series", cells, false);
  if (cells > 0 && (cells != std::floor(cells) || cells > 1000))
    pr.add(f.where("module.cells_in_series"), "module.cells_in_series = " + num(cells) + ": must be an integer 1 .. 1000");
  t.cells_per_module = static_cast<int>(cells);
  read("thermal.module_cp_J_per_kgK", t.module_cp_J_per_kgK, false);
  if (const auto v = f.real("thermal.fan_on_temp_C")) {
    if (!(*v >= -40.0 && *v <= 120.0))
      pr.add(f.where("thermal.fan_on_temp_C"), "thermal.fan_on_temp_C = " + num(*v) + ": must be in -40 .. 120 C");
    t.fan_on_temp_C = *v;
  }
  read("thermal.module_surface_area_m2", t.module_surface_area_m2, false);
  read("thermal.cooling_air_flow_kg_s", t.cooling_air_flow_kg_s, false);
  read("thermal.cooling_flow_area_m2", t.cooling_flow_area_m2, false);
  read("thermal.case_thickness_m", t.case_thickness_m, true);
  read("thermal.case_thermal_conductivity_W_per_mK", t.case_thermal_conductivity_W_per_mK, false);
  if (pr.size() != before) return std::nullopt;
  return t;
}

}  // namespace

CellTableData load_cell_table(const std::filesystem::path& file) {
  ComponentFile f(file);
  Problems& pr = f.problems();
  CellTableData c;
  c.file = file;
  c.description = f.text("meta.description", false).value_or("");

  auto axis = [&](const char* key) {
    auto v = f.reals(key);
    if (v) {
      try {
        Axis a(*v, f.where(key) + ": " + key);
      } catch (const UserError& e) {
        for (const auto& p : e.problems()) pr.add(p);
        v.reset();
      }
    }
    return v;
  };
  auto soc = axis("grid.soc");
  auto temp = axis("grid.temp_C");
  if (soc && (soc->front() < 0.0 || soc->back() > 1.0))
    pr.add(f.where("grid.soc"), "grid.soc: must lie in [0, 1] (fraction, not %)");

  auto positive = [&](const char* key, const std::vector<double>& v, double max = 0) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!(v[i] > 0) || (max > 0 && v[i] > max)) {
        pr.add(f.where(key), std::string(key) + "[" + std::to_string(i) + "] = " + num(v[i]) +
                                 (max > 0 ? ": must be in (0, " + num(max) + "]" : ": must be > 0"));
        return;
      }
    }
  };
  if (soc && temp) {
    const std::size_t nt = temp->size(), ns = soc->size();
    c.soc = *soc;
    c.temperature_C = *temp;
    if (auto v = f.matrix("cell.voc_V", nt, ns)) { positive("cell.voc_V", *v); c.voc_V = *v; }
    if (auto v = f.matrix("cell.r_dis_ohm", nt, ns)) { positive("cell.r_dis_ohm", *v); c.r_dis_ohm = *v; }
    if (auto v = f.matrix("cell.r_chg_ohm", nt, ns)) { positive("cell.r_chg_ohm", *v); c.r_chg_ohm = *v; }
    auto per_temp = [&](const char* key, double max) {
      auto v = f.reals(key);
      if (v && v->size() != nt) {
        pr.add(f.where(key), std::string(key) + ": has " + std::to_string(v->size()) +
                                 " values, must have one per temperature breakpoint (" + std::to_string(nt) + ")");
        v.reset();
      }
      if (v) positive(key, *v, max);
      return v.value_or(std::vector<double>{});
    };
    c.capacity_Ah = per_temp("capacity.capacity_Ah", 0);
    c.coulombic_eff = per_temp("capacity.coulombic_eff", 1.0);
  }
  auto vmin = f.real("cell.min_voltage_V");
  auto vmax = f.real("cell.max_voltage_V");
  if (vmin && vmax && !(*vmin > 0 && *vmax > *vmin))
    pr.add(f.where("cell.max_voltage_V"), "cell voltage limits " + num(*vmin) + " .. " + num(*vmax) +
                                              " V: need 0 < min_voltage_V < max_voltage_V");
  c.min_voltage_V = vmin.value_or(0);
  c.max_voltage_V = vmax.value_or(0);
  if (f.has("thermal")) c.thermal = load_thermal(f);
  pr.throw_if_any();
  return c;
}

}  // namespace cf
