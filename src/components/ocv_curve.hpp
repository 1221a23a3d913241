// A published cell open-circuit-voltage curve (calib/components/battery_*_ocv_*.toml):
// [resampled] soc (fraction, strictly increasing, in [0, 1]) and ocv_cell_V
// (> 0) per cell. Used by the scooter's optional V_oc(SOC) = N_s x curve.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cf {

struct OcvCurveData {
  std::filesystem::path file;
  std::string cell;                // [meta] cell, free text
  std::vector<double> soc;         // fraction
  std::vector<double> ocv_cell_V;  // per cell
};

// Reads and checks the [resampled] curve; throws UserError listing every problem.
OcvCurveData load_ocv_curve(const std::filesystem::path& file);

}  // namespace cf
