// Continuous refinement of the regen table (issue 4, SPEC Part C.1).
//
// `refined`: per (SOC, speed) cell the torque is a real variable in
// [0, tau_gen,max(w)], the admissibility conditions are explicit
// constraints (charge current <= I_max, terminal voltage <= V_max; no regen
// above SOC_max,regen) instead of the -1e9 penalty, and NLopt's SLSQP
// maximises P_reg (thesis eq 2.17) from the grid optimum. Gradients: the
// battery side and dP_e/dtau analytic (the loss map is piecewise
// linear in torque at a fixed speed). The result is verified with the exact
// admissibility test; a tiny constraint overshoot is pulled back by bisection
// towards the (feasible) grid point, and a cell whose result would be worse
// than the grid keeps the grid value and is reported, never silently.
#pragma once

#include <string>
#include <vector>

#include "regen/grid_sweep.hpp"

namespace cf {

struct RefineOptions {
  double xtol_abs_Nm = 1e-10;  // NLopt stopping tolerance on the torque
  int max_evaluations = 200;   // per cell
};

struct RefinedCell {
  double torque_Nm = 0;
  RegenPoint point;     // evaluate_regen_point at torque_Nm (admissible)
  bool fell_back = false;  // the solver's answer was not better: grid value kept
  std::string note;        // why, when fell_back
  int evaluations = 0;
};

struct RefinedTable {
  std::vector<RefinedCell> cells;  // row-major, speed fastest (as RegenSweep)
  double improvement_max_W = 0;    // largest J_refined - J_grid over the cells
  double improvement_mean_W = 0;
  double objective_sum_W = 0;      // sum of J over the cells
  std::size_t fallbacks = 0;
};

// `progress`: a bar (or lines) over the cells when there are at least
// kRegenProgressCells of them (regen_memory.hpp); stderr only.
RefinedTable refine_regen_table(const RegenProblem& problem, const RegenSweep& grid,
                                const RefineOptions& options = {}, unsigned threads = 1,
                                ProgressMode progress = ProgressMode::kOff);

// P_e and its first two derivatives in tau at (tau, w), analytic: at fixed w
// the bilinear loss map is linear in tau within a torque cell,
// loss = a + b tau, so P_e = tau w - (a + b tau), P_e' = w - b, P_e'' = 0
// (one-sided, from the cell above, at a breakpoint; b = 0 where the lookup
// clamps).
struct PowerSlope {
  double p_W = 0;
  double dp_dtau = 0;     // W / (N*m)
  double d2p_dtau2 = 0;   // W / (N*m)^2
};
PowerSlope gen_power_and_slope(const Motor& motor, double tau_Nm, double w_rad_s);

}  // namespace cf
