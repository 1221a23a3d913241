#include "study/study_runner.hpp"

#include "study/study_mpi.hpp"
#include "study/study_mpi_runner.hpp"
#include "study/study_threads.hpp"

namespace cf {

StudyOutcome run_study(const StudySpec& spec, const StudyRunOptions& o) {
  if (o.mpi != nullptr && o.mpi->size() > 1) return study::run_study_mpi(spec, o);
  return study::run_study_threads(spec, o);
}

}  // namespace cf
