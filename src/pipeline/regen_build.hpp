// `calforge regen build` as a library call: config -> models -> grid sweep ->
// method -> TableSet (the files: pipeline/table_outputs.hpp).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "core/table_set.hpp"
#include "ev/ev_config.hpp"
#include "regen/current_limit.hpp"
#include "regen/grid_sweep.hpp"
#include "regen/regen_method.hpp"

namespace cf {

struct RegenBuildOptions {
  std::string method;  // empty: the config's regen.method
  unsigned threads = 1;
  bool verbose = false;  // keep Ipopt's iteration log (RegenBuild::final.solver_log)
  // Progress of a large sweep / refinement on stderr (core/progress.hpp;
  // shown only above the sizes of regen/regen_memory.hpp).
  ProgressMode progress = ProgressMode::kOff;
  // The bound of the build's memory estimate (regen/regen_memory.hpp),
  // GB; unset: half the available memory (core/memory_budget.hpp).
  std::optional<double> max_memory_GB;
};

// The 2-D build at one battery temperature.
struct RegenPlane {
  double temperature_C = 25;
  RegenProblem problem;
  RegenSweep sweep;
  RegenTable final;
  CurrentLimitTables limits;
};

struct RegenBuild {
  EvModel model;
  std::vector<RegenPlane> planes;  // one per [regen] temperature_C, in order
  TableSet tables;  // 2-D with one temperature, else 3-D (regen/regen_temperature.hpp)
  TableSet plant;       // ev/plant_tables.hpp: the car for calforge-rt, written into <name>.h5
  std::string summary;  // regen_summary(); deterministic (no timings)
};

// Loads the EV config, checks the memory estimate (UserError naming the
// config when it is over the bound), then per battery temperature of
// [regen] temperature_C (issue 21; default the cell data's) sweeps the grid,
// runs the method and the charge-current limit, and stacks the planes into
// the tables (regen/regen_temperature.hpp). The sweeps and the refinement use
// options.threads inside each temperature; the charge-current limits run the
// temperatures on the threads; Ipopt solves one temperature after the other.
// The tables do not depend on options.threads or options.progress.
RegenBuild build_regen(const std::filesystem::path& config, const RegenBuildOptions& options = {});
// The same for an already loaded model (a study case: config + overrides).
RegenBuild build_regen(EvModel model, const RegenBuildOptions& options = {});

}  // namespace cf
