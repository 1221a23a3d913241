// The thesis's regen grid sweep (SPEC A.10, eq 2.19): evaluate J on the
// SOC x speed x torque grid and take, for each (SOC, speed), the torque of
// largest J. Ties go to the smallest torque (strict ">" while torque rises),
// so at standstill, where every torque gives 0 W, the table says 0.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/lut.hpp"
#include "core/progress.hpp"
#include "models/battery.hpp"
#include "models/motor.hpp"
#include "regen/regen_params.hpp"
#include "regen/regen_point.hpp"

namespace cf {

// What stops the optimum from taking the next torque step (per cell).
enum class RegenBinding : std::uint8_t {
  kInterior = 0,      // the next step is admissible but gives less J (efficiency falls)
  kTorqueLimit = 1,   // motor generating-torque limit
  kCurrentLimit = 2,  // battery charge-current limit
  kVoltageLimit = 3,  // battery terminal-voltage limit
  kSocLimit = 4,      // SOC above SOC_max,regen: no regen
  kGridEnd = 5,       // the optimum is the last torque of the grid
  kZeroSpeed = 6,     // standstill: no power at any torque
};
const char* binding_name(RegenBinding b);

struct RegenProblem {
  Motor motor;
  BatteryPack pack;
  Axis soc_pct;          // SOC breakpoints, %
  Axis speed_rpm;        // motor-speed breakpoints, rpm
  Axis torque_Nm;        // swept torques, N*m, from 0
  double soc_max_regen;  // fraction
  double soc_nominal;    // fraction: the 1-D current-limit curve
};
// Builds the grid from [regen]; throws UserError (naming `where`, the config
// file) on an inverted grid, a torque step larger than the range, a grid over
// the memory bound, a voltage limit with no room to charge.
RegenProblem make_regen_problem(const Motor& motor, const BatteryPack& pack, const RegenGridParams& p,
                                const std::string& where = "regen");

// Per (SOC, speed) cell, row-major with speed fastest: index k * n_speed + j.
struct RegenSweep {
  std::size_t n_soc = 0, n_speed = 0, n_torque = 0;
  std::vector<std::uint32_t> torque_index;  // i* into torque_Nm
  std::vector<double> torque_Nm;            // tau* (magnitude)
  std::vector<RegenPoint> optimum;          // the point at tau*
  std::vector<RegenBinding> binding;
};

// Production path: motor quantities precomputed per (speed, torque) once and
// reused for every SOC; identical table to the reference (a test checks).
// `threads` > 1 spreads the motor rows, then the cells, over that many
// threads (one thread start for both, see parallel_phases_blocks); the table is
// the same whatever the count. `progress`: a bar (or lines) over the cell
// blocks when the grid has at least kRegenProgressPoints points
// (regen_memory.hpp); output on stderr only, the table does not depend on it.
RegenSweep sweep_regen_grid(const RegenProblem& problem, unsigned threads = 1,
                            ProgressMode progress = ProgressMode::kOff);

// Literal reference implementation of the thesis loop: SOC outermost, torque
// in the middle, speed innermost, every lookup done at every point.
RegenSweep sweep_regen_grid_reference(const RegenProblem& problem);

}  // namespace cf
