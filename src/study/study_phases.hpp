// The phases of a study that the threaded runner (study_threads) and the MPI
// runner (study_mpi_runner) share: check every case, then (after the
// journal's resume and the run) write the outputs from the journal's results.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "study/study_pipeline.hpp"
#include "study/study_runner.hpp"

namespace cf::study {

// Checks cases[i] for every i in `which` on `jobs` threads; fills keys[i]
// (the case's journal key) or problems[i] (per case: the report comes out
// in case order).
void check_cases(const StudyInputs& in, const std::vector<StudyCase>& cases, const std::vector<std::size_t>& which,
                 unsigned jobs, std::vector<std::string>& keys, std::vector<std::vector<Problem>>& problems);

// Every case's problems, in case order.
std::vector<Problem> all_problems(const std::vector<std::vector<Problem>>& problems);

// The outcome's paths (study file, CSV beside it, journal folder) for `total` cases.
StudyOutcome outcome_paths(const StudyRunOptions& o, std::size_t total);

// The stop flag (Ctrl-C, SIGTERM) is set.
bool stopped(const StudyRunOptions& o);

// Writes the study file (the cases table, then each case's tables when
// kept) and its CSV from every case's result (all present; moved from),
// atomically; removes the journal if o.remove_journal.
void write_outputs(const StudySpec& spec, const std::vector<StudyCase>& cases,
                   std::vector<std::optional<CaseResult>>& results, const StudyOutcome& out, const StudyRunOptions& o);

}  // namespace cf::study
