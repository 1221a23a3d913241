// Runs a study: checks every case first (a bad override is reported with its
// case before anything runs), then runs the cases not finished yet on
// `jobs` threads and writes the cases table.
//
// Crash safety and resume: each finished case is a small file in the
// journal folder <out without .h5>.cases/ (case_000003.json, and
// case_000003.h5 when tables are kept), written atomically. The study file
// and its CSV are (re)built from the journal at the end, also atomically. An
// interrupted or killed study keeps every finished case; running it again
// skips the cases whose journal entry matches (same inputs hash, same
// pipeline options, same calforge build: version, commit and the bytes of
// the running executable), so results never mix builds; a damaged entry is
// set aside and its case runs again (study_journal.hpp).
//
// The runners: study_threads.hpp (one process), study_mpi_runner.hpp (under
// mpirun, options.mpi with more than one rank: the same phases with the
// cases spread over the ranks, outputs byte-identical to the threaded run's);
// the phases they share are in study_phases.hpp, the cases table in
// study_cases_table.hpp.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>

#include "study/study_spec.hpp"

namespace cf {

class MpiSession;

struct StudyRunOptions {
  std::filesystem::path out;          // the study file (.h5); the CSV goes beside it
  unsigned jobs = 1;                  // threads; results do not depend on it
  bool progress_lines = false;        // periodic lines when stderr is not a terminal
  const std::atomic<bool>* stop = nullptr;  // set (by SIGINT) to stop after the running cases
  bool remove_journal = false;        // delete the journal once the outputs are written (the main job)
  // Under mpirun (study_mpi.hpp): the cases are spread over the ranks, rank
  // 0 writes. Null, or a single rank: threads only.
  MpiSession* mpi = nullptr;
};

struct StudyOutcome {
  std::size_t total = 0, ran = 0, resumed = 0;
  bool interrupted = false;  // stopped early: outputs not written, journal kept
  std::filesystem::path h5, csv, journal;
};

StudyOutcome run_study(const StudySpec& spec, const StudyRunOptions& options);

// The journal folder of a study file (defined with the journal, study_journal.cpp).
std::filesystem::path study_journal_dir(const std::filesystem::path& out);

}  // namespace cf
