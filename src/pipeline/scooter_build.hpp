// The scooter part of the main job (`calforge run`): the config's TableSet,
// the paper's experiments with their traces, the summary, and the files.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "ems/comparison.hpp"
#include "ems/report.hpp"
#include "ems/tuner.hpp"

namespace cf {

// How the main job gets the tuned fuzzy systems (the memoryless `tuned` and
// the stateful `tuned_state`, SPEC C.2): tune them (the config's [tune] with
// `seed`), or reuse committed ones (.fll or .h5) — the
// ASan golden test does the latter, since a full tune under the sanitizers
// takes far too long; scripts/test.sh runs the real tune once in Release.
struct ScooterBuildOptions {
  std::filesystem::path tuned_fuzzy;        // empty: tune
  std::filesystem::path tuned_fuzzy_state;  // the stateful one (.fll or .h5); empty: tune
  unsigned seed = 1;
  unsigned jobs = 1;
  ProgressMode progress = ProgressMode::kOff;  // the tune's (core/progress.hpp)
};

struct ScooterBuild {
  ScooterModel model;
  ScooterExperiments experiments;  // with traces
  TableSet tables;
  std::vector<TableSet> traces;  // one per experiment run
  std::string summary;
  std::string scooter_experiments_json;  // committed: numbers rounded to 6 significant digits
  // Issue 6: the tuned system, how it was obtained, and every strategy on the
  // training and validation runs.
  std::optional<TuneResult> tune;  // absent when reused
  std::string tune_source;         // "tuned: ..." or "reused from FILE"
  std::optional<TuneStateResult> tune_state;  // likewise, the stateful system (issue 20)
  std::string tune_state_source;
  TableSet tuned_tables;  // the tuned memoryless system, the tuned stateful one's tables beside it
  TableSet plant;  // calforge-rt's scooter plant, written into <name>_fuzzy.h5 (ems/scooter_plant_tables.hpp)
  std::vector<EmsComparison> training, validation;
  std::string comparison_text;           // committed
  std::string comparison_json;           // committed: 6 significant digits
};

ScooterBuild build_scooter(const std::filesystem::path& config, const ScooterBuildOptions& options = {});

// Writes <name>.h5, <name>.h (ECU tables), <name>_summary.txt,
// <name>_experiments.json and <name>_traces.h5, and the tuned system
// <name>_fuzzy.h5 (with the plant and the tuned stateful manager) / .h / .fll
// / .fis, the plant's header <name>_fuzzy_plant.h, the default one's
// <name>_fuzzy_default.fll / .fis, the tuned stateful manager's
// <name>_fuzzy_state.fll / .fis and the config's <name>_fuzzy_state_default.fll
// / .fis (SPEC C.2), and
// <name>_comparison.txt / .json into `dir` (each atomically).
std::vector<std::filesystem::path> write_scooter_outputs(const std::filesystem::path& dir, const ScooterBuild& b);

// Rounds every floating-point number of `j` to `digits` significant digits
// (smaller, stable committed files; integers untouched).
void round_json_numbers(nlohmann::ordered_json& j, int digits);

}  // namespace cf
