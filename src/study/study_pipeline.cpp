#include "study/study_pipeline.hpp"

#include <utility>

namespace cf {

StudyInputs load_study_inputs(StudySpec spec) {
  CasePipeline p;
  p.kind = spec.pipeline;
  p.base = spec.base;
  p.spec_file = spec.file;
  p.keep_tables = spec.keep_tables;
  p.ev = spec.ev;
  p.ems = spec.ems;
  CaseInputs loaded = load_case_inputs(std::move(p));
  return {std::move(spec), std::move(loaded)};
}

std::string check_case(const StudyInputs& in, const StudyCase& c) { return check_case(in.pipeline, c.all_overrides()); }

CaseResult run_case(const StudyInputs& in, const StudyCase& c) { return run_case(in.pipeline, c.all_overrides(), c.label()); }

}  // namespace cf
