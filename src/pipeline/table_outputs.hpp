// The files of one table set: the HDF5 file with every table (and the
// calforge-rt plant), the ECU's C99 header, the summary and the plant's
// header. Shared by `calforge run`, `regen build`, `ems tune` and the studies.
#pragma once

#include <filesystem>
#include <string>

#include "core/table_set.hpp"

namespace cf {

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
