// A study under mpirun: the cases spread over the ranks (study_mpi.hpp is
// the message layer below). The same phases as the threaded runner
// (study_threads.hpp) with the same outputs, byte for byte.
//
// Scheduling is dynamic, by request and reply: rank 0 holds the list of
// pending cases and hands out one case per request, in case order. Every
// rank computes, rank 0 included: its `--jobs` threads take cases from the
// same list directly, while its main thread serves the other ranks. A worker
// rank keeps jobs + 1 requests out (one case queued ahead per rank, so it
// never waits for a reply between cases) and sends each result back with its
// next request. Only rank 0 writes: the journal entries (its own cases and
// the ones received) and the outputs, exactly as the threaded run does, so
// the files are byte-identical and resume works the same way. A worker rank
// writes nothing but a private temporary file when the spec keeps tables
// (the HDF5 bytes of one case, sent to rank 0 and deleted).
//
// Checking: case i on rank i mod K; rank 0 collects the keys and reports
// the problems (in case order), every rank exits 1. A failed case ends the
// whole job (MPI_Abort) after the rank that ran it printed it; Ctrl-C or
// SIGTERM (options.stop): the running cases finish and are journaled, every
// rank ends with the outcome interrupted.
#pragma once

#include "study/study_runner.hpp"

namespace cf::study {

// options.mpi: a session with more than one rank.
StudyOutcome run_study_mpi(const StudySpec& spec, const StudyRunOptions& options);

}  // namespace cf::study
