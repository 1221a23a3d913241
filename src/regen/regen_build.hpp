// `calforge regen build` as a library call: config -> models -> grid sweep ->
// TableSet, and the files it writes.
#pragma once

#include <filesystem>
#include <string>

#include "core/table_set.hpp"
#include "ev/ev_config.hpp"
#include "regen/current_limit.hpp"
#include "regen/grid_sweep.hpp"

namespace cf {

struct RegenBuild {
  EvModel model;
  RegenProblem problem;
  RegenSweep sweep;
  CurrentLimitTables limits;
  TableSet tables;
  std::string summary;  // regen_summary(); deterministic (no timings)
};

// Loads the EV config, sweeps the grid (production path), assembles tables.
// `threads`: for the grid sweep (the tables do not depend on it).
RegenBuild build_regen(const std::filesystem::path& config, unsigned threads = 1);

// Files written for a table set into `dir`: <name>.h5 (every table), <name>.h
// (the ECU tables, C99) and, when `summary` is not empty, <name>_summary.txt.
// Everything is generated in memory first; each file is written atomically.
struct OutputFiles {
  std::filesystem::path h5, header, summary;
};
OutputFiles write_table_outputs(const std::filesystem::path& dir, const TableSet& set,
                                const std::string& summary = "");

}  // namespace cf
