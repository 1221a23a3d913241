// Published Rint cell data (calib/components/battery_*.toml, ADVISOR layout):
// open-circuit voltage and charge/discharge resistance per cell, indexed
// [temperature][soc]; capacity and coulombic efficiency per temperature.
// Raw per-cell data; models/battery.hpp scales it to a pack.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cf {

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
};

// Reads and checks the [cell] tables of a Rint battery file; throws UserError
// listing every problem (file:line:col, key, value, rule).
CellTableData load_cell_table(const std::filesystem::path& file);

}  // namespace cf
