#include "regen/regen_temperature.hpp"

#include <algorithm>
#include <cstddef>

#include "core/error.hpp"
#include "core/format.hpp"
#include "plant_interp.h"

namespace cf {

namespace {

std::string list(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + num(x, 17);
  return s;
}

bool has_axis(const Table& t, const char* name) {
  return std::any_of(t.axes.begin(), t.axes.end(), [&](const TableAxis& a) { return a.name == name; });
}

}  // namespace

std::vector<double> regen_temperatures(const RegenGridParams& p, const std::vector<double>& data_T,
                                       double battery_T, const std::string& where) {
  const std::vector<double> t = p.temperature_C.empty() ? data_T : p.temperature_C;
  Problems pr;
  if (t.size() == 1 && t[0] != battery_T)
    pr.add(where, "regen.temperature_C = [" + list(t) + "]: one temperature must be battery.temperature_C = " +
                      num(battery_T, 17) + " (a 2-D table has no temperature axis)");
  if (t.size() > 1 && (battery_T < t.front() || battery_T > t.back()))
    pr.add(where, "battery.temperature_C = " + num(battery_T, 17) + ": outside regen.temperature_C = [" + list(t) +
                      "] (the tables would be clamped)");
  if (!data_T.empty())
    for (double x : t)
      if (x < data_T.front() || x > data_T.back())
        pr.add(where, "regen.temperature_C: " + num(x, 17) + " C is outside the cell data's temperatures " +
                          num(data_T.front()) + " .. " + num(data_T.back()) + " C");
  pr.throw_if_any();
  return t;
}

TableSet stack_temperature_planes(const std::vector<TableSet>& planes, const std::vector<double>& temps) {
  if (planes.size() == 1) return planes.front();
  TableSet set = planes.at(0);
  const TableAxis axis{kBatteryTemperatureAxis, "degC", "battery (cell) temperature", temps};
  set.provenance.settings["regen.temperature_C"] = list(temps);
  for (std::size_t k = 0; k < set.tables.size(); ++k) {
    Table& t = set.tables[k];
    bool same = true;
    for (const TableSet& p : planes) same = same && p.tables.at(k).values == t.values;
    if (same && !has_axis(t, "soc_pct")) continue;
    std::vector<double> v;
    v.reserve(t.values.size() * planes.size());
    for (const TableSet& p : planes) {
      const Table& pt = p.tables.at(k);
      v.insert(v.end(), pt.values.begin(), pt.values.end());
    }
    t.values = std::move(v);
    t.axes.insert(t.axes.begin(), axis);
  }
  return set;
}

std::vector<double> table_set_temperatures(const TableSet& set) {
  for (const Table& t : set.tables)
    if (!t.axes.empty() && t.axes[0].name == kBatteryTemperatureAxis) return t.axes[0].breakpoints;
  return {};
}

TableSet regen_tables_at_temperature(const TableSet& set, double t_C, const std::string& where) {
  const std::vector<double> temps = table_set_temperatures(set);
  if (temps.empty()) return set;
  if (!(t_C >= temps.front() && t_C <= temps.back()))
    throw UserError(where, "battery temperature " + num(t_C, 17) + " C: outside the tables' " +
                               kBatteryTemperatureAxis + " axis " + num(temps.front()) + " .. " +
                               num(temps.back()) + " C");
  // The interval and the fraction of the one clamped search (plant_interp.h,
  // what every lookup uses): a breakpoint gives its own plane (t = 0, or t = 1
  // at the last), and the two-weight lerp returns it exactly.
  const plant_cell c = plant_locate(temps.data(), temps.size(), t_C);
  const std::size_t next = temps.size() > 1 ? 1 : 0;
  TableSet out = set;
  for (Table& t : out.tables) {
    if (t.axes.empty() || t.axes[0].name != kBatteryTemperatureAxis) continue;
    const std::size_t n = t.values.size() / temps.size();
    std::vector<double> v(n);
    const double* lo = t.values.data() + c.i * n;
    const double* hi = lo + next * n;
    for (std::size_t k = 0; k < n; ++k) v[k] = plant_lerp(lo[k], hi[k], c.t);
    t.values = std::move(v);
    t.axes.erase(t.axes.begin());
    t.attributes["battery_temperature_C"] = num(t_C, 17);
  }
  return out;
}

}  // namespace cf
