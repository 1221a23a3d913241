// The dynamic-programming benchmark of the scooter's energy manager (issue 6):
// the least fuel any controller could burn on a run, given the whole cycle in
// advance.
//
// Formulation (deterministic DP, backward recursion over the steps of the
// demand profile):
//   - state: SOC on a grid inside the window [ems.soc_low, ems.soc_high] with
//     step dp.soc_step_pct (default 0.1 %): states outside the window are
//     infeasible;
//   - control: generator electrical power, off or power_min .. power_max in
//     steps of dp.power_step_kW (default 0.1 kW), levels above the effective
//     maximum dropped; the generator is IDEAL in its dynamics (output =
//     command: no lag, no rate limit), so the DP fuel is a lower bound for the
//     real generator up to the grids; its start fuel is kept, which needs the
//     generator's on/off state over the previous step as a second state
//     (two cost-to-go tables: starting costs genset.start_fuel_g, stopping is
//     free) — without it the optimum would switch on and off at every brake;
//   - step: P_ba = P_m - P_re; a control needing more than the battery's
//     discharge limit is infeasible for that state; charge beyond the charge
//     limit is cut exactly as the simulator does (brakes take the regeneration,
//     the rest is curtailed); SOC' = SOC - I dt / (3600 Q) with the Rint current;
//   - stage cost: fuel rate on the optimal line x dt (g);
//   - stage cost: plus the start fuel when the generator goes from off to on;
//   - terminal: J_N(SOC) = 0 if SOC >= SOC_0, infeasible otherwise;
//   - cost-to-go between grid points: linear interpolation of the two
//     neighbours inside each stage's exact feasible interval; next to its edge,
//     extrapolated from the two inner grid points. The interval itself (a
//     conservative rule — infeasible if either neighbour is — cannot move the
//     boundary by the sub-grid SOC change of a 1 s step, and the window would
//     shrink by a grid step at every brake until nothing is feasible). So the
//     final SOC may lie up to one grid step below SOC_0 (SOC-corrected fuel
//     accounts for it);
// Infeasibility is an explicit +infinity that is only ever compared, never
// added into a reported number; a run with no feasible schedule is a
// UserError. With a constant V_oc and limits that do not vary across the
// window, the SOC change of a control does not depend on the state, so each
// (step, control) pair is one shifted interpolation over the whole grid (the
// fast path); otherwise every (state, control) pair is solved (exact, slower).
//
// The forward pass starts from the exact SOC_0 (not a grid point), picks at
// each step the control of least stage cost + interpolated cost-to-go (the
// cost-to-go tables are kept in float: 2 x 4 bytes x states x steps), and the
// resulting schedule is replayed through the simulator with the ideal
// generator, so the DP row reports the same figures as every other strategy.
#pragma once

#include <cstddef>
#include <vector>

#include "core/progress.hpp"
#include "ems/simulator.hpp"

namespace cf {

struct DpSettings {
  double soc_step = 0.001;      // fraction (0.1 %)
  double power_step_W = 100.0;  // control resolution
  ProgressMode progress = ProgressMode::kOff;  // backward stages on stderr (core/progress.hpp)
};

struct DpResult {
  double optimal_fuel_g = 0;           // J_0(SOC_0, off): the recursion's value, interpolated
  std::vector<double> genset_power_W;  // the schedule, one per step (0 = off)
  EmsResult run;                       // the schedule replayed with the ideal generator (strategy "dp")
  std::size_t soc_points = 0, power_levels = 0, stages = 0;
  bool fast_path = false;  // the state-independent SOC change was used
};

// The generator without dynamics (no lag, no rate limit; start fuel kept): the DP's.
Genset ideal_genset(const Genset& g);

// Throws UserError if soc0 lies outside the window, the settings are not
// positive, or no schedule keeps SOC in the window and ends at SOC >= SOC_0.
DpResult solve_dp(const ScooterModel& m, const EmsDemandProfile& prof, double soc0, const DpSettings& s);

}  // namespace cf
