// One case of a batch study as a pipeline: the base config with the case's
// dotted-key overrides in, named metrics with units (and optionally its
// tables) out. Pipelines are pure: the same case gives the same result on any
// thread or rank. The study layer (study/) expands the cases, journals and
// schedules them; what a case computes is here.
//   ev:          the regen table (a chosen method), then EV cycles with
//                active and/or passive braking;
//   ems_compare: every scooter strategy on the config's hybrid run,
//                SOC-corrected fuel and gap to DP;
//   ems_tune:    the fuzzy tuner, then the tuned system, the default one and
//                DP on the run.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config_override.hpp"
#include "core/cycle.hpp"
#include "core/table_set.hpp"

namespace cf {

// [ev] of a study spec: the EV pipeline.
struct EvCaseOptions {
  std::string regen_method = "grid";
  std::vector<std::string> cycles{"ftp75"};
  std::vector<std::string> braking{"active"};
};

// [ems] of a study spec: the scooter pipelines. Every case runs the base
// config's hybrid experiment run (experiments.hybrid_cycle / _repeat /
// _grade_pct / _soc0_pct: vary or set those keys to change it).
struct EmsCaseOptions {
  std::string tune_on = "run";  // "run": each case tunes on its own run; "training": on [[tune.training]]
};

// What is the same for every case of a study.
struct CasePipeline {
  std::string kind = "ev";          // "ev", "ems_compare" or "ems_tune"
  std::filesystem::path base;       // the base config
  std::filesystem::path spec_file;  // where the options came from (messages)
  bool keep_tables = false;         // return each case's tables
  EvCaseOptions ev;
  EmsCaseOptions ems;
};

struct CaseMetric {
  std::string name;  // C identifier, unit last: "ftp75_active_err_pct"
  std::string unit;
  std::string description;
  double value = 0;
};

struct CaseResult {
  std::vector<CaseMetric> metrics;  // the same names, in the same order, for every case of a study
  std::optional<TableSet> tables;   // when the pipeline keeps tables
};

// The pipeline with what it loads once for every case (the EV cycles).
struct CaseInputs {
  CasePipeline pipeline;
  std::vector<Cycle> cycles;  // pipeline.ev.cycles, loaded
};
CaseInputs load_case_inputs(CasePipeline pipeline);

// Checks that the case's config is valid and the case can run (the same
// strict reader as `calforge validate`); throws UserError naming the problems.
// Returns the inputs hash of the case (config + components + overrides).
std::string check_case(const CaseInputs& in, const std::vector<config::Override>& overrides);

// Runs one case; `label` names it in the tables' descriptions.
CaseResult run_case(const CaseInputs& in, const std::vector<config::Override>& overrides, const std::string& label);

}  // namespace cf
