// A study's cases through the case pipeline (pipeline/case_pipeline.hpp):
// the spec's pipeline options, loaded once, and each case's overrides and
// label passed on.
#pragma once

#include <string>

#include "pipeline/case_pipeline.hpp"
#include "study/study_spec.hpp"

namespace cf {

struct StudyInputs {
  StudySpec spec;
  CaseInputs pipeline;  // the spec's pipeline, its cycles loaded
};
StudyInputs load_study_inputs(StudySpec spec);

// pipeline/case_pipeline.hpp check_case and run_case for a case of the study.
std::string check_case(const StudyInputs& in, const StudyCase& c);
CaseResult run_case(const StudyInputs& in, const StudyCase& c);

}  // namespace cf
