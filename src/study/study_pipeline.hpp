// What one study case computes. A pipeline takes the case's model (the base
// config with the case's overrides) and returns named metrics with units,
// and optionally its tables. Pipelines are pure: the same case gives the same
// result on any thread or rank.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/cycle.hpp"
#include "core/table_set.hpp"
#include "study/study_spec.hpp"

namespace cf {

struct CaseMetric {
  std::string name;  // C identifier, unit last: "ftp75_active_err_pct"
  std::string unit;
  std::string description;
  double value = 0;
};

struct CaseResult {
  std::vector<CaseMetric> metrics;  // the same names, in the same order, for every case of a study
  std::optional<TableSet> tables;   // when the spec keeps tables
};

// Everything a pipeline needs that is the same for every case (cycles loaded once).
struct StudyInputs {
  StudySpec spec;
  std::vector<Cycle> cycles;  // spec.ev.cycles, loaded
};
StudyInputs load_study_inputs(StudySpec spec);

// Checks that the case's config is valid and the case can run (the same
// strict reader as `calforge validate`); throws UserError naming the problems.
// Returns the inputs hash of the case (config + components + overrides).
std::string check_case(const StudyInputs& in, const StudyCase& c);

// Runs one case.
CaseResult run_case(const StudyInputs& in, const StudyCase& c);

}  // namespace cf
