// A study on the threads of one process (no MPI, or a single rank): check
// every case, resume from the journal, run the rest on options.jobs threads
// (each finished case journaled at once), write the outputs. Stopped
// (options.stop): the running cases finish and are journaled, nothing else
// is written, the outcome says interrupted.
#pragma once

#include "study/study_runner.hpp"

namespace cf::study {

StudyOutcome run_study_threads(const StudySpec& spec, const StudyRunOptions& options);

}  // namespace cf::study
