#include "models/battery.hpp"

#include <cmath>

#include "core/format.hpp"

namespace cf {

const config::Schema<BatteryParams>& battery_schema() {
  static const config::Schema<BatteryParams> s = [] {
    config::Schema<BatteryParams> d;
    d.path("cells", &BatteryParams::cells, {.doc = "Rint cell data component file"})
        .integer("cells_series", &BatteryParams::cells_series, {.min = 1, .max = 10000, .doc = "cells in series"})
        .integer("cells_parallel", &BatteryParams::cells_parallel, {.min = 1, .max = 10000, .doc = "cells in parallel"})
        .real("temperature_C", &BatteryParams::temperature_C,
              {.default_value = 25.0, .min = -40.0, .max = 80.0, .doc = "cell temperature, C"})
        .real("charge_current_max_A", &BatteryParams::charge_current_max_A,
              {.min = 0.0, .min_exclusive = true, .doc = "pack charge-current limit, A"})
        .real("discharge_current_max_A", &BatteryParams::discharge_current_max_A,
              {.min = 0.0, .min_exclusive = true, .doc = "pack discharge-current limit, A"})
        .real("cell_voltage_max_V", &BatteryParams::cell_voltage_max_V,
              {.min = 0.0, .max = 10.0, .min_exclusive = true, .doc = "cell terminal-voltage limit on charge, V"})
        .real("cell_voltage_min_V", &BatteryParams::cell_voltage_min_V,
              {.min = 0.0, .max = 10.0, .min_exclusive = true, .doc = "cell terminal-voltage limit on discharge, V"})
        .real("connection_resistance_ohm", &BatteryParams::connection_resistance_ohm,
              {.default_value = 0.0, .min = 0.0, .max = 10.0, .doc = "inverter-battery connection resistance, ohm"})
        .table("thermal", &BatteryParams::thermal, battery_thermal_schema(), /*required=*/false);
    return d;
  }();
  return s;
}

BatteryPack make_battery_pack(const CellTableData& c, const BatteryParams& p, const std::string& where) {
  const double t = p.temperature_C;
  const auto& tc = c.temperature_C;
  if (!(t >= tc.front() && t <= tc.back()))
    throw UserError(where, "battery.temperature_C = " + num(t) + ": outside the cell data's temperature range " +
                               num(tc.front()) + " .. " + num(tc.back()) + " C (" + c.file.filename().string() +
                               "); not extrapolated");
  if (!(p.cell_voltage_max_V > p.cell_voltage_min_V))
    throw UserError(where, "battery.cell_voltage_max_V = " + num(p.cell_voltage_max_V) +
                               ": must be greater than battery.cell_voltage_min_V = " + num(p.cell_voltage_min_V));
  Axis temp_axis(tc, c.file.generic_string() + ": grid.temp_C");
  const Axis::Cell cell = temp_axis.locate_clamped(t);
  const std::size_t i0 = cell.i, i1 = tc.size() > 1 ? cell.i + 1 : cell.i;
  const double f = cell.t;
  const std::size_t ns = c.soc.size();
  auto at_temp = [&](const std::vector<double>& m, std::size_t j) {
    return m[i0 * ns + j] + f * (m[i1 * ns + j] - m[i0 * ns + j]);
  };
  const double nser = p.cells_series, npar = p.cells_parallel;
  std::vector<double> voc, rd, rc;
  for (std::size_t j = 0; j < ns; ++j) {
    voc.push_back(nser * at_temp(c.voc_V, j));
    rd.push_back(at_temp(c.r_dis_ohm, j) * nser / npar);
    rc.push_back(at_temp(c.r_chg_ohm, j) * nser / npar);
  }
  const std::string w = c.file.generic_string();
  Axis soc_axis(c.soc, w + ": grid.soc");
  BatteryPack b;
  b.voc_V = Lut1(soc_axis, voc, w + ": pack voc");
  b.r_dis_ohm = Lut1(soc_axis, rd, w + ": pack r_dis");
  b.r_chg_ohm = Lut1(soc_axis, rc, w + ": pack r_chg");
  auto lerp_t = [&](const std::vector<double>& v) { return v[i0] + f * (v[i1] - v[i0]); };
  b.capacity_Ah = npar * lerp_t(c.capacity_Ah);
  b.coulombic_eff = lerp_t(c.coulombic_eff);
  b.voltage_max_V = nser * p.cell_voltage_max_V;
  b.voltage_min_V = nser * p.cell_voltage_min_V;
  b.charge_current_max_A = p.charge_current_max_A;
  b.discharge_current_max_A = p.discharge_current_max_A;
  b.connection_resistance_ohm = p.connection_resistance_ohm;
  b.cells_series = p.cells_series;
  b.cells_parallel = p.cells_parallel;
  b.temperature_C = t;
  return b;
}

}  // namespace cf
