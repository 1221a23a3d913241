// calforge study --spec F [--out FILE.h5] [--jobs N] [--progress]: a batch
// parameter study (study/study_spec.hpp). Ctrl-C stops after the running
// cases; finished cases are kept and a second run continues.
//
// Under `mpirun -np K calforge study ...` the cases are spread over the K
// ranks (study/study_mpi.hpp), --jobs threads per rank (default 1 there: one
// rank per core is how MPI jobs are laid out); rank 0 prints and writes.
// SIGTERM (what mpirun sends its ranks when it is interrupted) stops a rank
// like Ctrl-C.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "study/study_mpi.hpp"
#include "study/study_runner.hpp"

namespace cf::cli {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_sigint(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the program at once
}

extern "C" void on_sigterm(int) { g_stop.store(true); }

struct StudyOptions {
  std::string spec, out;
  unsigned jobs = 0;  // 0: the core count (1 per rank under mpirun)
  bool progress = false;
};

void run_study_cmd(const StudyOptions& o, MpiSession* mpi) {
  const bool ranks = mpi != nullptr && mpi->size() > 1;
  StudySpec spec;
  try {
    spec = load_study_spec(o.spec);
  } catch (const UserError&) {
    // Every rank reads the same spec and fails the same way: rank 0 reports.
    if (mpi != nullptr) mpi->agree_to_end();
    if (ranks && mpi->rank() != 0) throw UserError(std::vector<Problem>{});
    throw;
  }
  StudyRunOptions ro;
  ro.out = o.out.empty() ? std::filesystem::path(spec.file.stem().string() + ".h5") : std::filesystem::path(o.out);
  ro.jobs = o.jobs != 0 ? o.jobs : (ranks ? 1u : std::max(1u, std::thread::hardware_concurrency()));
  ro.progress_lines = o.progress;
  ro.stop = &g_stop;
  ro.mpi = mpi;
  g_stop = false;
  std::signal(SIGINT, on_sigint);
  if (ranks) std::signal(SIGTERM, on_sigterm);
  const StudyOutcome r = run_study(spec, ro);
  std::signal(SIGINT, SIG_DFL);
  if (ranks) std::signal(SIGTERM, SIG_DFL);
  if (ranks && mpi->rank() != 0) return;  // rank 0 reports for the job
  if (r.interrupted)
    throw Interrupted(std::to_string(r.resumed + r.ran) + " of " + std::to_string(r.total) +
                      " cases finished and kept in " + r.journal.generic_string() +
                      "; run the same command again to continue");
  std::cout << "study " << spec.file.filename().generic_string() << ": " << r.total << " cases (" << r.ran << " run, "
            << r.resumed << " resumed" << (ranks ? ", " + std::to_string(mpi->size()) + " MPI ranks" : std::string())
            << ")\nwrote " << r.h5.generic_string() << ", " << r.csv.generic_string() << "\n";
}

}  // namespace

void add_study_command(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* cmd = app.add_subcommand("study", "Batch parameter study: a base config, a pipeline, varied keys");
  cmd->add_option("--spec", o->spec, "Study spec (TOML)")->required();
  cmd->add_option("--out", o->out, "Study file (.h5; the CSV goes beside it; default <spec stem>.h5)");
  cmd->add_option("--jobs", o->jobs, "Threads (default: the core count); results do not depend on it")
      ->check(CLI::Range(1u, 1024u));
  // (under mpirun: threads per rank, default 1)
  cmd->add_flag("--progress", o->progress, "Periodic progress lines when stderr is not a terminal");
  cmd->callback([o] {
    if (!launched_by_mpirun()) return run_study_cmd(*o, nullptr);
    MpiSession mpi;  // MPI_Init only under mpirun
    try {
      run_study_cmd(*o, &mpi);
      mpi.agree_to_end();
    } catch (...) {
      // A failure on one rank only (the others cannot know): report it here
      // and end the whole job, instead of leaving the other ranks waiting.
      if (mpi.size() > 1 && !mpi.agreed()) {
        int code = 2;
        try {
          throw;
        } catch (const UserError& e) {
          for (const auto& p : e.problems()) std::cerr << "error: rank " << mpi.rank() << ": " << p.str() << '\n';
          code = 1;
        } catch (const std::exception& e) {
          std::cerr << "internal error: rank " << mpi.rank() << ": " << e.what() << '\n';
        } catch (...) {
        }
        std::cerr << std::flush;
        mpi.abort(code);
      }
      mpi.agree_to_end();  // one rank: nothing to wait for
      throw;
    }
  });
}

}  // namespace cf::cli
