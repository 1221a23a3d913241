// Published traction-motor maps (calib/components/motor_*.toml, ADVISOR
// layout): efficiency indexed [speed][torque], torque signed (> 0 motoring,
// < 0 generating), limits per speed breakpoint. Raw data, in the file's
// scale; models/motor.hpp builds the scaled lookup model from it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cf {

// How the file's generating half was obtained (see calib/components/README.md):
enum class EfficiencyQuadrants {
  kBothGiven,             // PM49: measured generating efficiencies; eta applies directly
  kSymmetricGiven,        // AC75, PM8: negative half mirrors the positive one
  kMotoringOnlyMirrored,  // PM58, PM100: only motoring data, mirrored by ADVISOR
};

struct MotorMapData {
  std::filesystem::path file;
  std::string description;
  EfficiencyQuadrants quadrants = EfficiencyQuadrants::kBothGiven;
  std::vector<double> speed_rad_s;        // strictly increasing, >= 0 (from speed_rpm * 2*pi/60)
  std::vector<double> torque_Nm;          // strictly increasing, signed
  std::vector<double> efficiency;         // [speed][torque], each in (0, 1]
  std::vector<double> max_torque_Nm;      // per speed, >= 0 (continuous, motoring)
  std::vector<double> max_gen_torque_Nm;  // per speed, <= 0 as in the file (generating)
  double overtorque_factor = 1.0;         // short-time torque = max_torque * factor
};

// Reads and checks a motor map; throws UserError listing every problem
// (file:line:col, key, value, rule): missing keys, non-increasing axes,
// wrong dimensions, efficiencies outside (0, 1], limits of the wrong sign.
MotorMapData load_motor_map(const std::filesystem::path& file);

}  // namespace cf
