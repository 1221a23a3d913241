// The memory estimate of an `ev simulate` run (core/memory_budget), from the
// cycle and the step, before the simulation allocates anything large.
#pragma once

#include <vector>

#include "core/cycle.hpp"
#include "core/memory_budget.hpp"

namespace cf {

// Items (bytes), linear in the number of steps N = floor(span / dt) + 1:
//  - the resampled cycle: 3 doubles per step;
//  - the trace (--trace): every series of SimTrace (ev_sim.hpp; counted from
//    the struct, so a new series is counted too), 8 B per step, held three
//    times (the record, its table set, the HDF5 write buffer).
std::vector<MemoryItem> ev_sim_memory(const Cycle& cycle, double dt_s, bool trace);

}  // namespace cf
