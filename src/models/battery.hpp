// Rint battery pack (SPEC A.5, ADVISOR style) built from published cell data
// (components/battery_cells.hpp): cells_series x cells_parallel cells at one
// temperature. Pack V_oc = Ns * V_oc,cell; R = R_cell * Ns / Np;
// capacity = Np * capacity_cell; coulombic efficiency as the cell's.
//
// Sign convention: battery current I > 0 discharges, I < 0 charges; terminal
// power P_b > 0 discharges. SOC is a fraction in [0, 1].
#pragma once

#include <cmath>

#include <filesystem>
#include <optional>

#include "components/battery_cells.hpp"
#include "core/config.hpp"
#include "core/lut.hpp"
#include "plant_rint.h"

namespace cf {

// [battery.thermal] in a config: the lumped thermal model of the pack
// (models/battery_thermal.hpp). The pack starts at battery.temperature_C;
// with the model off it stays there.
struct BatteryThermalParams {
  bool enabled = false;
  double ambient_C = 25;                     // C, -40 .. 60: air around and into the pack
  double natural_convection_W_per_m2K = 4;   // W/(m^2 K), fan off (still air on a module case)
  std::optional<double> forced_convection_W_per_m2K;  // fan on; absent: from the data's air flow
};
const config::Schema<BatteryThermalParams>& battery_thermal_schema();

// [battery] in a config.
struct BatteryParams {
  std::filesystem::path cells;        // component file with the [cell] Rint tables
  int cells_series = 0;               // -, >= 1
  int cells_parallel = 0;             // -, >= 1
  double temperature_C = 25;          // cell temperature; must lie inside the data's range
  double charge_current_max_A = 0;    // A, pack charge-current limit (> 0)
  double discharge_current_max_A = 0; // A, pack discharge-current limit (> 0)
  double cell_voltage_max_V = 0;      // V per cell, terminal-voltage limit on charge
  double cell_voltage_min_V = 0;      // V per cell, terminal-voltage limit on discharge
  double connection_resistance_ohm = 0;  // ohm, inverter <-> battery (R_reg of SPEC A.10)
  BatteryThermalParams thermal;          // [battery.thermal]
};
const config::Schema<BatteryParams>& battery_schema();

struct BatteryPack {
  Lut1 voc_V;       // over SOC fraction, pack open-circuit voltage
  Lut1 r_dis_ohm;   // over SOC, pack resistance while discharging
  Lut1 r_chg_ohm;   // over SOC, pack resistance while charging
  double capacity_Ah = 0;
  double coulombic_eff = 1;  // applied to charge (SPEC A.5)
  double voltage_max_V = 0;  // pack terminal-voltage limits
  double voltage_min_V = 0;
  double charge_current_max_A = 0;
  double discharge_current_max_A = 0;
  double connection_resistance_ohm = 0;
  int cells_series = 0;
  int cells_parallel = 0;
  double temperature_C = 25;
};

// Scales the cell data to the pack at params.temperature_C (linear in
// temperature between the data's columns). Throws UserError naming `where`
// (the config key) if the temperature is outside the data.
BatteryPack make_battery_pack(const CellTableData& cells, const BatteryParams& params,
                              const std::string& where = "battery.temperature_C");

// Rint terminal solution for a terminal power P (W, > 0 discharges) at open
// circuit voltage voc (V) and resistance r (ohm) (SPEC A.5): the one solve of
// src/plant/plant_rint.h, I = 2P / (voc + sqrt(voc^2 - 4 r P)), with V = voc
// - I r. Beyond P_max = voc^2 / (4 r) it delivers P_max (I = voc / 2r) and
// sets power_limited: never NaN.
struct RintSolution {
  double current_A = 0;   // > 0 discharge, < 0 charge
  double terminal_V = 0;
  double power_W = 0;     // the power actually delivered (= P unless limited)
  bool power_limited = false;
};
inline RintSolution rint_solve(double voc, double r, double power) {
  const plant_rint_solution k = plant_rint_solve(voc, r, power);
  RintSolution s;
  s.current_A = k.current_A;
  s.power_W = k.power_W;
  s.power_limited = k.power_limited != 0;
  s.terminal_V = voc - s.current_A * r;
  return s;
}

}  // namespace cf
