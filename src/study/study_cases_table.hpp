// The cases table of a study: one row per case, the varied parameters then
// the metrics, as a TableSet (the first set of the study file) and as the
// CSV written beside it.
#pragma once

#include <string>
#include <vector>

#include "core/table_set.hpp"
#include "study/study_pipeline.hpp"
#include "study/study_spec.hpp"

namespace cf::study {

// Columns over the axis case_id (the case index, in expansion order):
// parameter columns named after their key ('.' -> '_'), the unit from the
// key's suffix, string levels as the index into the levels listed in the
// column's attributes; then one column per metric of results[0] (every
// result must carry the same metrics).
TableSet cases_table(const StudySpec& spec, const std::vector<StudyCase>& cases, const std::vector<CaseResult>& results);

// The table as CSV: two comment lines (description, units), the header,
// one row per case, values with 17 significant digits.
std::string cases_csv(const TableSet& t);

}  // namespace cf::study
