// Friction brake and brake blending (SPEC A.6): the parameters of [brake] and
// [blending], and the bridge to the C runtime that does the blending
// (runtime/cf_regen_blend.h), so the simulator runs the ECU's own code.
//
// Friction brake: the pedal -> force curve of SPEC table A.6.1 (thesis table
// 4-2, mean row, force on the whole car), with 0 % -> 0 N, linear between
// points; friction_scale multiplies the curve. The curve is the passive
// strategy's friction force in the "curve" model only; the default passive
// model is the thesis's fixed brake power ratio (SPEC A.6,
// blending.passive_regen_share). The friction brake's capacity is a value of
// its own (capacity_N, 10 kN), and so is the brake pedal's gain G_brk
// (driver.brake_gain_N, SPEC A.3).
#pragma once

#include <string>
#include <vector>

#include "cf_regen_blend.h"
#include "core/config.hpp"
#include "models/vehicle.hpp"

namespace cf {

// [brake] in a config.
struct FrictionBrakeParams {
  std::vector<double> pedal_pct;  // strictly increasing, first 0, last 100
  std::vector<double> force_N;    // >= 0, first 0; same length
  double friction_scale = 1;      // multiplies the curve
  double capacity_N = 10000;      // most friction force, N (SPEC A.3)
};
const config::Schema<FrictionBrakeParams>& friction_brake_schema();

// [blending] in a config: the passive model (SPEC A.6) and the regen torque
// command update (thesis 3.2.7).
struct BlendParams {
  std::string passive_model = "share";  // "share" (fixed BPR_p) or "curve" (pedal -> friction map)
  double passive_regen_share = 0.0575;  // BPR_p in [0, 1]: F_reg,cmd = BPR_p F_brk,cmd (passive share)
  double sample_time_s = 0.2;           // zero-order hold period
  double torque_rate_limit_Nm = 100;    // most change of the regen command per sample
};
const config::Schema<BlendParams>& blend_schema();

enum class Braking { kPassive, kActive };
const char* braking_name(Braking b);  // "passive", "active"

// The C runtime's parameter struct for this car. Throws UserError naming
// `where` (the config file) if the curve is unusable (lengths differ, does
// not start at 0 % and 0 N or end at 100 %, more than CF_BLEND_CURVE_MAX
// points).
cf_blend_params make_blend_params(const FrictionBrakeParams& brake, const BlendParams& blend,
                                  const VehicleParams& vehicle, const DrivetrainParams& drivetrain,
                                  Braking braking, const std::string& where);

}  // namespace cf
