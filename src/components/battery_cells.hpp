// Published Rint cell data (calib/components/battery_*.toml, ADVISOR layout):
// open-circuit voltage and charge/discharge resistance per cell, indexed
// [temperature][soc]; capacity and coulombic efficiency per temperature.
// Raw per-cell data; models/battery.hpp scales it to a pack.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cf {

// The module's lumped thermal parameters ([thermal] of the file, with the
// module's mass and cell count from [module]): per module of
// cells_per_module cells in series, as the data gives them.
struct CellThermalData {
  double module_mass_kg = 0;                  // kg, > 0
  int cells_per_module = 0;                   // cells of one module (module.cells_in_series), >= 1
  double module_cp_J_per_kgK = 0;             // J/(kg K), > 0
  double fan_on_temp_C = 0;                   // the cooling fan runs at or above this, C
  double module_surface_area_m2 = 0;          // cooled surface of one module, m^2, > 0
  double cooling_air_flow_kg_s = 0;           // forced air per module with the fan on, kg/s, > 0
  double cooling_flow_area_m2 = 0;            // cross-section the air flows through, m^2, > 0
  double case_thickness_m = 0;                // module case wall, m, >= 0
  double case_thermal_conductivity_W_per_mK = 0;  // case wall, W/(m K), > 0
};

struct CellTableData {
  std::filesystem::path file;
  std::string description;
  std::vector<double> soc;            // fraction 0..1, strictly increasing
  std::vector<double> temperature_C;  // strictly increasing
  std::vector<double> voc_V;          // [temp][soc], per cell, > 0
  std::vector<double> r_dis_ohm;      // [temp][soc], per cell, > 0
  std::vector<double> r_chg_ohm;      // [temp][soc], per cell, > 0
  std::vector<double> capacity_Ah;    // per temperature, > 0
  std::vector<double> coulombic_eff;  // per temperature, in (0, 1]
  double min_voltage_V = 0;           // per cell, as published
  double max_voltage_V = 0;
  std::optional<CellThermalData> thermal;  // absent when the file has no [thermal]
};

// Reads and checks the [cell] tables of a Rint battery file; throws UserError
// listing every problem (file:line:col, key, value, rule).
CellTableData load_cell_table(const std::filesystem::path& file);

}  // namespace cf
