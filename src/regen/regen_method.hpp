// The three ways to compute the regen table, behind one result type:
//   grid     the thesis's sweep (grid_sweep.hpp)
//   refined  per-cell NLopt refinement of the grid optimum (refine.hpp)
//   smooth   the whole table as one Ipopt NLP (smooth.hpp)
#pragma once

#include <map>
#include <string>
#include <vector>

#include "regen/grid_sweep.hpp"
#include "regen/refine.hpp"
#include "regen/smooth.hpp"

namespace cf {

enum class RegenMethod { kGrid, kRefined, kSmooth };
const char* method_name(RegenMethod m);
// "grid" | "refined" | "smooth"; throws UserError naming `where` otherwise.
RegenMethod parse_method(const std::string& s, const std::string& where);

// The final table of a method, cell by cell (row-major, speed fastest).
struct RegenTable {
  RegenMethod method = RegenMethod::kGrid;
  std::vector<double> torque_Nm;
  std::vector<RegenPoint> points;       // all admissible
  std::vector<RegenBinding> binding;    // what stops the torque rising
  double objective_sum_W = 0;           // sum of J over the cells
  // Method figures for the summary and the provenance.
  double improvement_max_W = 0, improvement_mean_W = 0;  // refined/smooth vs grid
  std::size_t fallbacks = 0;            // refined cells that kept the grid value
  std::vector<std::string> fallback_notes;
  double smooth_loss_rel = 0;           // 1 - sum J(smooth) / sum J(refined)
  double max_speed_step_Nm = 0;
  std::string solver_status;
  std::string solver_log;               // Ipopt's captured output
  std::map<std::string, std::string> settings;
};

RegenTable table_from_grid(const RegenProblem& pb, const RegenSweep& grid);

// Runs `method` (refined and smooth start from the grid optimum);
// `progress` is the refinement's (refine.hpp).
RegenTable solve_regen_table(const RegenProblem& pb, const RegenSweep& grid, RegenMethod method,
                             const SmoothOptions& smooth, unsigned threads,
                             ProgressMode progress = ProgressMode::kOff);

// What binds at a continuous optimum: the constraint that is active within
// tolerance (current 1e-6 A, voltage 1e-6 V, torque 1e-9 N*m), else interior.
RegenBinding classify_continuous(const RegenProblem& pb, std::size_t cell, double torque_Nm, const RegenPoint& p);

}  // namespace cf
