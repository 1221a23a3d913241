// `smooth`: the whole regen table as one NLP in Ipopt (issue 4).
//
//   maximise   sum_c P_stored(tau_c) - lambda * sum_{speed neighbours} (tau_a - tau_b)^2
//                                   - lambda_soc * sum_{SOC neighbours} (tau_a - tau_b)^2
//   subject to 0 <= tau_c <= tau_gen,max(w_c)       (0 above SOC_max,regen)
//              P_e(tau_c, w_c) <= P_lim(SOC_c)      (charge current and terminal
//                                                     voltage: both rise with P_e)
//              |tau_a - tau_b| <= max_step          (speed neighbours)
//
// Smoothing acts along motor speed by default: during a stop the speed sweeps
// the table in seconds while the SOC barely moves, so steps along speed are
// what a driver feels and what the blending's rate limit has to absorb.
// Jacobian: one entry per power constraint, two per step constraint;
// Hessian: exact and sparse (diagonal + neighbour pairs), since the
// loss map is piecewise linear in torque at a fixed speed. Ipopt's output is captured
// (returned in `log`), printed only when asked. Afterwards every cell is
// checked with the exact admissibility test; a cell Ipopt left a hair outside
// is pulled back (bisection towards 0, which is always admissible) and counted.
#pragma once

#include <string>
#include <vector>

#include "regen/grid_sweep.hpp"

namespace cf {

struct SmoothOptions {
  double lambda = 10.0;          // W / (N*m)^2, weight of speed-neighbour differences
  double lambda_soc = 0.0;       // W / (N*m)^2, weight of SOC-neighbour differences
  double max_step_Nm = 20.0;     // bound on |tau_a - tau_b| between speed neighbours
  double tolerance = 1e-9;       // Ipopt tol (scaled problem)
  int max_iterations = 3000;
  bool verbose = false;          // keep Ipopt's iteration log at summary level
};

struct SmoothTable {
  std::vector<double> torque_Nm;    // row-major, speed fastest
  std::vector<RegenPoint> points;   // evaluate_regen_point at torque_Nm (admissible)
  double objective_sum_W = 0;       // sum of J = P_reg over the cells
  double stored_sum_W = 0;          // sum of P_stored
  double max_speed_step_Nm = 0;     // largest |step| between speed neighbours
  std::size_t pulled_back = 0;      // cells corrected to admissibility after Ipopt
  int iterations = 0;
  std::string status;               // Ipopt's return status
  std::string log;                  // Ipopt's captured output
};

// Starts from `start` (e.g. the refined table). Throws UserError if Ipopt
// fails outright (the caller falls back to the refined table and says so).
SmoothTable smooth_regen_table(const RegenProblem& problem, const std::vector<double>& start,
                               const SmoothOptions& options = {});

}  // namespace cf
