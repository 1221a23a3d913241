// The scooter part of the main job (`calforge run`): the config's TableSet,
// the paper's experiments with their traces, the summary, and the files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ems/report.hpp"

namespace cf {

struct ScooterBuild {
  ScooterModel model;
  ScooterExperiments experiments;  // with traces
  TableSet tables;
  std::vector<TableSet> traces;  // one per experiment run
  std::string summary;
  std::string scooter_experiments_json;  // committed: numbers rounded to 6 significant digits
};

ScooterBuild build_scooter(const std::filesystem::path& config);

// Writes <name>.h5, <name>.h (ECU tables), <name>_summary.txt,
// <name>_experiments.json and <name>_traces.h5 into `dir` (each atomically).
std::vector<std::filesystem::path> write_scooter_outputs(const std::filesystem::path& dir, const ScooterBuild& b);

// Rounds every floating-point number of `j` to `digits` significant digits
// (smaller, stable committed files; integers untouched).
void round_json_numbers(nlohmann::ordered_json& j, int digits);

}  // namespace cf
