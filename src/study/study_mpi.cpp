#include "study/study_mpi.hpp"

#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"

#if defined(CALFORGE_HAVE_MPI)
// The C API only (OpenMPI's mpi.h would pull in the removed C++ bindings).
#define OMPI_SKIP_MPICXX 1
#include <mpi.h>
// Every call goes through the standard's profiling names (PMPI_*), not
// MPI_*: Debian's Ipopt brings the sequential MUMPS, whose libraries define
// stub MPI_Init, MPI_Comm_rank (always 0), MPI_Finalize and MPI_Wtime for
// Ipopt's own use; in the process those stubs win over OpenMPI's symbols
// (every rank would be rank 0). PMPI_* exist in OpenMPI only.
#endif

namespace cf {

bool launched_by_mpirun() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  return size != nullptr && *size != '\0';
}

#if defined(CALFORGE_HAVE_MPI)

bool built_with_mpi() { return true; }

namespace {

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

int checked_length(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI: message of " + std::to_string(n) + " bytes is too long");
  return static_cast<int>(n);
}

}  // namespace

MpiSession::MpiSession() {
  int provided = 0;
  check(PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  // Errors come back as codes (turned into exceptions here), not as MPI's
  // default abort inside a call.
  PMPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_FUNNELED) {
    PMPI_Abort(MPI_COMM_WORLD, 2);  // cannot happen with OpenMPI; nothing to agree on yet
  }
}

MpiSession::~MpiSession() {
  if (agreed_) {
    PMPI_Finalize();
  } else {
    PMPI_Abort(MPI_COMM_WORLD, 2);
  }
}

void MpiSession::send(int dest, int tag, std::string_view bytes) {
  check(PMPI_Send(bytes.data(), checked_length(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD), "MPI_Send");
}

std::optional<MpiSession::Envelope> MpiSession::probe() {
  int flag = 0;
  MPI_Status st;
  check(PMPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
  if (!flag) return std::nullopt;
  return Envelope{st.MPI_SOURCE, st.MPI_TAG};
}

std::string MpiSession::recv(int source, int tag) {
  MPI_Status st;
  check(PMPI_Probe(source, tag, MPI_COMM_WORLD, &st), "MPI_Probe");
  int n = 0;
  check(PMPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  std::string s(static_cast<std::size_t>(n), '\0');
  check(PMPI_Recv(s.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  return s;
}

std::vector<std::string> MpiSession::gather_to_root(const std::string& mine) {
  const int n = checked_length(mine.size());
  std::vector<int> lengths(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
  check(PMPI_Gather(&n, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::vector<int> offsets(lengths.size());
  std::size_t total = 0;
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    offsets[r] = checked_length(total);
    total += static_cast<std::size_t>(lengths[r]);
  }
  std::string all(total, '\0');
  check(PMPI_Gatherv(mine.data(), n, MPI_BYTE, all.data(), lengths.data(), offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD),
        "MPI_Gatherv");
  std::vector<std::string> out;
  for (std::size_t r = 0; r < lengths.size(); ++r)
    out.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(lengths[r])));
  return out;
}

int MpiSession::broadcast_int(int value) {
  check(PMPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return value;
}

void MpiSession::abort(int code) {
  PMPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; in case it did
}

#else  // built without MPI: one rank only

bool built_with_mpi() { return false; }

MpiSession::MpiSession() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (size != nullptr && std::string(size) != "1")
    throw UserError("mpirun", std::string("OMPI_COMM_WORLD_SIZE = ") + size +
                                  ": this calforge was built without MPI (CMake option CALFORGE_MPI=OFF); "
                                  "run `calforge study` without mpirun (--jobs N uses the cores of one machine)");
}
MpiSession::~MpiSession() = default;
void MpiSession::send(int, int, std::string_view) { throw std::logic_error("MPI: send on a single rank"); }
std::optional<MpiSession::Envelope> MpiSession::probe() { return std::nullopt; }
std::string MpiSession::recv(int, int) { throw std::logic_error("MPI: recv on a single rank"); }
std::vector<std::string> MpiSession::gather_to_root(const std::string& mine) { return {mine}; }
int MpiSession::broadcast_int(int value) { return value; }
void MpiSession::abort(int code) { std::_Exit(code); }

#endif

}  // namespace cf
