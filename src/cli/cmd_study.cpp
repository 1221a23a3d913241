// calforge study --spec F [--out FILE.h5] [--jobs N] [--progress]: a batch
// parameter study (study/study_spec.hpp). Ctrl-C stops after the running
// cases; finished cases are kept and a second run continues.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "study/study_runner.hpp"

namespace cf::cli {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_sigint(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the program at once
}

struct StudyOptions {
  std::string spec, out;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool progress = false;
};

void run_study_cmd(const StudyOptions& o) {
  const StudySpec spec = load_study_spec(o.spec);
  StudyRunOptions ro;
  ro.out = o.out.empty() ? std::filesystem::path(spec.file.stem().string() + ".h5") : std::filesystem::path(o.out);
  ro.jobs = o.jobs;
  ro.progress_lines = o.progress;
  ro.stop = &g_stop;
  g_stop = false;
  std::signal(SIGINT, on_sigint);
  const StudyOutcome r = run_study(spec, ro);
  std::signal(SIGINT, SIG_DFL);
  if (r.interrupted)
    throw Interrupted(std::to_string(r.resumed + r.ran) + " of " + std::to_string(r.total) +
                      " cases finished and kept in " + r.journal.generic_string() +
                      "; run the same command again to continue");
  std::cout << "study " << spec.file.filename().generic_string() << ": " << r.total << " cases (" << r.ran << " run, "
            << r.resumed << " resumed)\nwrote " << r.h5.generic_string() << ", " << r.csv.generic_string() << "\n";
}

}  // namespace

void add_study_command(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* cmd = app.add_subcommand("study", "Batch parameter study: a base config, a pipeline, varied keys");
  cmd->add_option("--spec", o->spec, "Study spec (TOML)")->required();
  cmd->add_option("--out", o->out, "Study file (.h5; the CSV goes beside it; default <spec stem>.h5)");
  cmd->add_option("--jobs", o->jobs, "Threads (default: the core count); results do not depend on it")
      ->check(CLI::Range(1u, 1024u));
  cmd->add_flag("--progress", o->progress, "Periodic progress lines when stderr is not a terminal");
  cmd->callback([o] { run_study_cmd(*o); });
}

}  // namespace cf::cli
