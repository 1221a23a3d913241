// `calforge regen build` as a library call: config -> models -> grid sweep ->
// TableSet, and the files it writes.
#pragma once

#include <filesystem>
#include <string>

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
};

struct RegenBuild {
  EvModel model;
  RegenProblem problem;
  RegenSweep sweep;
  RegenTable final;
  CurrentLimitTables limits;
  TableSet tables;
  TableSet plant;       // ev/plant_tables.hpp: the car for calforge-rt, written into <name>.h5
  std::string summary;  // regen_summary(); deterministic (no timings)
};

// Loads the EV config, sweeps the grid (production path), assembles tables.
// Loads the EV config, sweeps the grid, runs the method, assembles the
// tables. The tables do not depend on options.threads.
RegenBuild build_regen(const std::filesystem::path& config, const RegenBuildOptions& options = {});
// The same for an already loaded model (a study case: config + overrides).
RegenBuild build_regen(EvModel model, const RegenBuildOptions& options = {});

// Files written for a table set into `dir`: <name>.h5 (every table, then the
// tables of `plant` if it has any), <name>.h (the ECU tables, C99), when
// `summary` is not empty <name>_summary.txt, and when `plant` has tables
// <plant.name>.h (the plant as C99, for the embedded calforge-rt).
// Everything is generated in memory first; each file is written atomically.
struct OutputFiles {
  std::filesystem::path h5, header, summary, plant_header;
};
OutputFiles write_table_outputs(const std::filesystem::path& dir, const TableSet& set,
                                const std::string& summary = "", const TableSet& plant = {});

}  // namespace cf
