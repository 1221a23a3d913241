// The memory estimate and the progress thresholds of a regen build
// (core/memory_budget, core/progress), from the grid's sizes, before the
// sweep allocates anything large.
#pragma once

#include <vector>

#include "core/memory_budget.hpp"
#include "regen/grid_sweep.hpp"
#include "regen/regen_method.hpp"

namespace cf {

// Items (bytes), for a grid of n_soc x n_speed cells and n_torque torques:
//  - the motor table of the production sweep: P_e per (speed, torque), 8 B;
//  - the sweep's per-cell records (torque index, tau*, RegenPoint, binding);
//  - the final table (tau*, RegenPoint, binding per cell);
//  - refined/smooth: the refined cells (RefinedCell, ~2 x its size with the
//    fall-back notes' strings);
//  - smooth: Ipopt's NLP (n = cells variables, m = nnz rows of its Jacobian
//    and Hessian), estimated as 40 doubles per variable and constraint for its
//    iterates and work vectors, plus the sparse KKT factor at 10x fill of the
//    Jacobian + Hessian non-zeros, plus, when the SOC-neighbour weight couples
//    cells n_speed apart, a banded factor of cells x n_speed doubles;
//  - the outputs: the 11 SOC x speed datasets of regen_tables.cpp, each held
//    in the TableSet, the HDF5 file image and the C header's text (~36 B a
//    value).
// An estimate, not a measurement: it is meant to be within 2x, which the
// default bound (half the available memory) leaves room for.
std::vector<MemoryItem> regen_build_memory(const RegenProblem& problem, RegenMethod method, bool soc_coupling);

// The sweep shows a progress bar (on a terminal; lines with --progress) once
// it evaluates at least this many (SOC, speed, torque) points (~1 s of work
// on one core at ~1e8 points/s), and the refinement once it has this many
// cells (~2e4 cells/s per core): below these a run ends before a bar helps.
constexpr double kRegenProgressPoints = 1e8;
constexpr double kRegenProgressCells = 2e4;

}  // namespace cf
