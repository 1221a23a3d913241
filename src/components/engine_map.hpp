// Published engine fuel maps (calib/components/engine_*.toml, ADVISOR
// layout): fuel rate and BSFC indexed [speed][torque], full-load torque per
// speed. Raw data in the file's scale; the scooter's genset model (optimal
// operating line) is built from it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cf {

struct EngineMapData {
  std::filesystem::path file;
  std::string description;
  std::vector<double> speed_rad_s;     // strictly increasing, > 0 (from speed_rpm * 2*pi/60)
  std::vector<double> torque_Nm;       // strictly increasing, > 0
  std::vector<double> fuel_g_per_s;    // [speed][torque], >= 0
  std::vector<double> bsfc_g_per_kWh;  // [speed][torque], > 0
  std::vector<double> max_torque_Nm;   // full-load curve per speed, > 0
  double fuel_lhv_J_per_g = 0;         // lower heating value, > 0
  double fuel_density_g_per_L = 0;     // > 0
};

// Reads and checks an engine map; throws UserError listing every problem.
EngineMapData load_engine_map(const std::filesystem::path& file);

}  // namespace cf
