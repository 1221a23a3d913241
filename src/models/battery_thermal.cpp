#include "models/battery_thermal.hpp"

#include <cmath>

#include "core/format.hpp"

namespace cf {

const config::Schema<BatteryThermalParams>& battery_thermal_schema() {
  static const config::Schema<BatteryThermalParams> s = [] {
    using P = BatteryThermalParams;
    config::Schema<P> d;
    d.boolean("enabled", &P::enabled,
              {.default_value = false, .doc = "lumped thermal model of the pack (off: the pack stays at battery.temperature_C)"})
        .real("ambient_C", &P::ambient_C, {.default_value = 25.0, .min = -40.0, .max = 60.0, .doc = "ambient air, C"})
        .real("natural_convection_W_per_m2K", &P::natural_convection_W_per_m2K,
              {.default_value = 4.0, .min = 0.0, .max = 1000.0, .min_exclusive = true,
               .doc = "heat transfer coefficient with the fan off, W/(m^2 K)"})
        .optional_real("forced_convection_W_per_m2K", &P::forced_convection_W_per_m2K,
                       {.min = 0.0, .max = 10000.0, .min_exclusive = true,
                        .doc = "heat transfer coefficient with the fan on, W/(m^2 K) (absent: from the data's air flow)"});
    return d;
  }();
  return s;
}

PackThermal make_pack_thermal(const CellTableData& cells, const BatteryParams& b, const BatteryThermalParams& th,
                              const std::string& where) {
  if (!cells.thermal)
    throw UserError(where, "battery.thermal.enabled: the cell data " + cells.file.filename().string() +
                               " has no [thermal] table (module mass, cp, cooling): no thermal model without it");
  const CellThermalData& d = *cells.thermal;
  PackThermal p;
  p.modules = static_cast<double>(b.cells_series) * static_cast<double>(b.cells_parallel) / d.cells_per_module;
  p.mass_kg = p.modules * d.module_mass_kg;
  p.h_natural_W_per_m2K = th.natural_convection_W_per_m2K;
  p.air_speed_mps = d.cooling_air_flow_kg_s / (kCoolingAirDensity_kg_m3 * d.cooling_flow_area_m2);
  // Turbulent forced convection scales as Re^0.8; anchored at 30 W/(m^2 K)
  // for 5 m/s, the correlation NREL used with this module data.
  p.h_forced_W_per_m2K = th.forced_convection_W_per_m2K.value_or(30.0 * std::pow(p.air_speed_mps / 5.0, 0.8));
  const double wall = d.case_thickness_m / d.case_thermal_conductivity_W_per_mK;  // m^2 K / W
  const double area = p.modules * d.module_surface_area_m2;
  const double ua_off = area / (1.0 / p.h_natural_W_per_m2K + wall);
  const double ua_on = area / (1.0 / p.h_forced_W_per_m2K + wall);
  const double air = 2.0 * p.modules * d.cooling_air_flow_kg_s * kCoolingAirCp_J_per_kgK;  // W/K
  p.kernel.heat_capacity_J_per_K = p.mass_kg * d.module_cp_J_per_kgK;
  p.kernel.conductance_fan_off_W_per_K = ua_off;
  p.kernel.conductance_fan_on_W_per_K = 1.0 / (1.0 / ua_on + 1.0 / air);
  p.kernel.fan_on_C = d.fan_on_temp_C;
  p.kernel.ambient_C = th.ambient_C;
  return p;
}

BatteryPackOverTemperature make_battery_packs(const CellTableData& cells, const BatteryParams& battery) {
  BatteryPackOverTemperature p;
  p.temperature_C = cells.temperature_C;
  p.soc = cells.soc;
  for (double t : cells.temperature_C) {
    BatteryParams at = battery;
    at.temperature_C = t;
    const BatteryPack col = make_battery_pack(cells, at);
    auto append = [](std::vector<double>& to, const Lut1& from) {
      to.insert(to.end(), from.values().begin(), from.values().end());
    };
    append(p.voc_V, col.voc_V);
    append(p.r_dis_ohm, col.r_dis_ohm);
    append(p.r_chg_ohm, col.r_chg_ohm);
    p.capacity_Ah.push_back(col.capacity_Ah);
    p.coulombic_eff.push_back(col.coulombic_eff);
  }
  return p;
}

}  // namespace cf
