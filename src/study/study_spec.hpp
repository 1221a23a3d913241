// A batch parameter study (issue 8): a base config, a pipeline, and the
// config keys to vary. The spec is TOML, read as strictly as a config:
//
//   kind = "study"
//   description = "EV mass x charge limit -> ERR on FTP-75"
//   base = "../ev_thesis.toml"         # relative to the spec's folder
//   pipeline = "ev"                    # regen table + EV cycles; or ems_compare, ems_tune (scooter)
//   combine = "product"                # or "zip" (all lists the same length)
//   keep_tables = false                # also store each case's TableSet
//   [ev]
//   regen_method = "grid"              # grid | refined | smooth
//   cycles = ["ftp75"]                 # names in calib/cycles, or paths
//   braking = ["active"]               # active and/or passive
//   [[parameter]]
//   key = "vehicle.mass_kg"            # dotted key of the base config
//   values = [1200, 1600, 2000]        # or: from = 100, to = 250, step = 50
//                                      # or: from = 100, to = 250, count = 4
//
// Product order: the first parameter varies slowest, the last fastest.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/config_override.hpp"
#include "pipeline/case_pipeline.hpp"

namespace cf {

struct StudyParameter {
  std::string key;                               // dotted config key
  std::vector<config::OverrideValue> values;     // the levels, in order
  std::string where;                             // spec file:line:col of the [[parameter]]
};

struct StudySpec {
  std::filesystem::path file;  // the spec, as named
  std::string kind;            // "study"
  std::string description;
  std::filesystem::path base;  // resolved against the spec's folder
  std::string pipeline = "ev";
  std::string combine = "product";
  bool keep_tables = false;
  EvCaseOptions ev;    // [ev]: the EV pipeline (pipeline/case_pipeline.hpp)
  EmsCaseOptions ems;  // [ems]: the scooter pipelines
  // [set]: fixed overrides applied to every case before its parameters
  // (dotted keys, or nested tables: [set.tune] starts = 1), e.g. a small
  // tune budget; not columns of the cases table. In key order.
  std::vector<config::Override> fixed;
  std::vector<StudyParameter> parameters;
};

// Upper bound on the number of cases a spec may expand to (a typo guard).
inline constexpr std::size_t kMaxStudyCases = 100'000;

// Reads and checks a spec; every problem in one UserError.
StudySpec load_study_spec(const std::filesystem::path& file);

struct StudyCase {
  std::size_t index = 0;                     // 0-based, in expansion order
  std::vector<config::Override> overrides;   // one per parameter, in spec order
  std::vector<config::Override> fixed;       // the spec's [set], applied first
  std::string label() const;                 // "case 3 (vehicle.mass_kg = 1600, ...)"
  std::vector<config::Override> all_overrides() const;  // fixed, then the parameters
};

// The cases of the spec (product or zip), in a fixed order.
std::vector<StudyCase> expand_cases(const StudySpec& spec);

}  // namespace cf
