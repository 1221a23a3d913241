// A battery pack that warms up (issue 21): the pack at every temperature of
// its cell data, and its lumped thermal model (the equation and the step in
// src/plant/plant_battery_thermal.h, shared with calforge-rt).
//
// Thermal parameters from the cell data's [thermal] (one module of
// cells_per_module cells; the pack has Ns Np / cells_per_module modules'
// worth of mass, surface and cooling air):
//   C     = n_mod m_mod cp                                       (J/K)
//   U(h)  = 1 / (1/h + t_case / k_case)                          (W/(m^2 K), convection in series with the case wall)
//   G_off = U(h_nat) n_mod A_mod                                 (fan off: still air at ambient)
//   G_on  = 1 / (1/(U(h_fan) n_mod A_mod) + 1/(2 mdot c_p,air))  (fan on: the air warms on its way,
//           the surface sees its mean temperature T_a + Q_out / (2 mdot c_p,air))
//   h_fan = forced_convection_W_per_m2K, or from the data's air speed
//           u = mdot_mod / (rho_air A_flow) as h = 30 W/(m^2 K) (u / 5 m/s)^0.8
//           (turbulent forced convection, Nu ~ Re^0.8, anchored where NREL
//           anchored the same module data).
#pragma once

#include <optional>
#include <vector>

#include "components/battery_cells.hpp"
#include "models/battery.hpp"
#include "plant_battery.h"
#include "plant_battery_thermal.h"

namespace cf {

// Air at the cooling inlet, for the air speed and the air's heat-up.
inline constexpr double kCoolingAirDensity_kg_m3 = 1.2;
inline constexpr double kCoolingAirCp_J_per_kgK = 1006.0;

// The pack's thermal model and the numbers it was built from.
struct PackThermal {
  plant_pack_thermal kernel{};      // C, G_off, G_on, T_fan, T_a
  double mass_kg = 0;               // pack mass the heat capacity counts
  double modules = 0;               // module equivalents, Ns Np / cells_per_module
  double h_natural_W_per_m2K = 0, h_forced_W_per_m2K = 0;
  double air_speed_mps = 0;         // fan on, through the module's flow area
};

// Throws UserError naming `where` when the cell data has no [thermal].
PackThermal make_pack_thermal(const CellTableData& cells, const BatteryParams& battery,
                              const BatteryThermalParams& thermal, const std::string& where);

// The pack at each temperature breakpoint of its cell data (make_battery_pack
// at each), for a pack whose temperature moves: V_oc, R_dis, R_chg over
// (temperature, SOC), row-major, capacity and coulombic efficiency over
// temperature; plant_pack_state_at (plant_battery.h) interpolates them.
struct BatteryPackOverTemperature {
  std::vector<double> temperature_C;  // the data's, strictly increasing
  std::vector<double> soc;            // fraction, the data's
  std::vector<double> voc_V, r_dis_ohm, r_chg_ohm;  // temperature_C.size() x soc.size()
  std::vector<double> capacity_Ah, coulombic_eff;   // per temperature
  plant_pack_columns columns() const {
    return {temperature_C.data(), temperature_C.size(), soc.data(), soc.size(), voc_V.data(), r_dis_ohm.data(),
            r_chg_ohm.data(), capacity_Ah.data(), coulombic_eff.data()};
  }
};
BatteryPackOverTemperature make_battery_packs(const CellTableData& cells, const BatteryParams& battery);

// The pack's Rint parameters at temperature T (C) and SOC (fraction):
// bilinear in (T, SOC) over the data, held at the data's end columns outside
// its temperature range (outside_data says so; the caller counts that time).
using PackState = plant_pack_state;
inline PackState pack_state(const BatteryPackOverTemperature& p, double temperature_C, double soc) {
  const plant_pack_columns c = p.columns();
  return plant_pack_state_at(&c, temperature_C, soc);
}

}  // namespace cf
