// The memory estimate of an ems simulate / compare run (core/memory_budget),
// from the config and the run's sizes, before anything large is allocated.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/memory_budget.hpp"
#include "ems/scooter_config.hpp"

namespace cf {

struct EmsRunSize {
  std::string cycle;  // name or CSV file (loaded here: its samples and duration)
  int repeat = 1;
  double dt_s = 1;
  bool trace = false;  // --trace: the per-step record, its table set and file image
  bool dp = false;     // the DP benchmark runs (strategy dp, or compare)
};

// Items (bytes), all linear in the run's length:
//  - the cycle: the repeated copy and its graded copy, 3 doubles per sample
//    each, plus the resampled copy (3 doubles per step);
//  - the demand profile: sizeof(EmsDemandStep) per step;
//  - the trace (--trace): 15 doubles per step, held three times (record,
//    table set, HDF5 file image);
//  - the DP: the two float cost-to-go tables, 2 x 4 B x SOC points x steps
//    (SOC points = window / dp.soc_step + 1, see ems/dp.hpp), plus the
//    schedule and feasible bounds (3 doubles per step).
std::vector<MemoryItem> ems_run_memory(const ScooterModel& m, const EmsRunSize& run);

}  // namespace cf
