// The MPI side of `calforge study` (issue 8): a study launched by
// `mpirun -np K calforge study ...` spreads its cases over the K ranks.
//
// When MPI starts: only when the process was launched by OpenMPI's mpirun
// (its environment names the job: OMPI_COMM_WORLD_SIZE). A plain
// `calforge study` never calls MPI_Init (no singleton init: no orted spawn,
// no MPI start-up time, behaviour exactly as a build without MPI), and no
// other command ever touches MPI.
//
// Threads: MPI_THREAD_FUNNELED. Only each rank's main thread calls MPI; the
// `--jobs` worker threads of a rank compute cases and hand results to it.
//
// This header does not include <mpi.h>: the runner talks to a small message
// interface (strings of bytes with a tag), and a build with CALFORGE_MPI=OFF
// compiles the same runner against the stub in study_mpi.cpp, which refuses
// to run under mpirun with more than one rank (each rank would otherwise run
// the whole study and write the same files).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cf {

// True when this process was started by mpirun (OpenMPI environment).
bool launched_by_mpirun();
// True when this calforge was built with MPI (CMake option CALFORGE_MPI).
bool built_with_mpi();

class MpiSession {
 public:
  // MPI_Init_thread (FUNNELED). Throws UserError when built without MPI and
  // the job has more than one rank.
  MpiSession();
  // MPI_Finalize when every rank agreed to end (finish()); otherwise
  // MPI_Abort, so that one failing rank never leaves the others waiting.
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // Every rank reached the same decision (finish, or a reported error):
  // the destructor finalizes instead of aborting.
  void agree_to_end() { agreed_ = true; }
  bool agreed() const { return agreed_; }

  // Point to point, blocking send of bytes with a tag (small messages: MPI's
  // eager protocol returns at once).
  void send(int dest, int tag, std::string_view bytes);
  // A message waiting for this rank (any source, any tag), without blocking.
  struct Envelope {
    int source = 0, tag = 0;
  };
  std::optional<Envelope> probe();
  // Receives the message `probe` announced (or waits for one from source/tag).
  std::string recv(int source, int tag);

  // Collectives over all ranks.
  std::vector<std::string> gather_to_root(const std::string& mine);  // at rank 0: every rank's, in rank order
  int broadcast_int(int value);                                       // rank 0's value everywhere

  // Ends the whole job at once (all ranks) with this exit code.
  [[noreturn]] void abort(int code);

 private:
  int rank_ = 0, size_ = 1;
  bool agreed_ = false;
};

}  // namespace cf
