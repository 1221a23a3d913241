// calforge run [--out DIR]: the main job. Every table the toolchain makes, for
// every shipped config, into DIR (default tables/).
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <thread>
#include <memory>

#include "calforge/version.hpp"
#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/child_process.hpp"
#include "core/paths.hpp"
#include "core/progress.hpp"
#include "pipeline/scooter_build.hpp"
#include "export/ecu_exports.hpp"
#include "ev/experiments.hpp"
#include "pipeline/regen_build.hpp"
#include "pipeline/table_outputs.hpp"
#include "regen/regen_tables.hpp"
#include "study/study_runner.hpp"

namespace cf::cli {

namespace {
struct RunOptions {
  std::string out = "tables";
  // Reuse these tuned scooter fuzzy systems (.fll/.h5) instead of tuning:
  // per scooter config <config stem>_fuzzy.<ext> and _fuzzy_state.<ext> (or
  // the .h5 alone, which holds both).
  std::vector<std::string> tuned_fuzzy;
  unsigned seed = 1;        // the scooter tuner's seed (fixed: the committed tables)
  bool progress = false;    // periodic progress lines on stderr when it is not a terminal
};

// The shipped configs the main job runs, relative to the calib folder.
const char* const kShippedEvConfigs[] = {"ev_thesis.toml", "ev_realistic.toml"};
// SPEC B.5: the paper's plant and the realistic one, side by side.
const char* const kShippedScooterConfigs[] = {"scooter_paper.toml", "scooter_rex.toml"};

// The --tuned-fuzzy files of scooter config `name` (both empty: none given,
// tune): the memoryless system by its stem <name>_fuzzy (.fll or .h5), the
// stateful one by <name>_fuzzy_state (.fll or .h5) or, when that is not
// given, from <name>_fuzzy.h5 (the tuned system's file carries both). Throws
// UserError when files were given but not both of this config's (reusing
// some and tuning others would mix a minute-long tune into a run that asked
// to skip it).
std::pair<std::filesystem::path, std::filesystem::path> tuned_files_of(const std::vector<std::string>& files,
                                                                       const std::string& name) {
  if (files.empty()) return {};
  std::filesystem::path memoryless, stateful;
  for (const auto& f : files) {
    const std::string stem = std::filesystem::path(f).stem().string();
    if (stem == name + "_fuzzy") memoryless = f;
    if (stem == name + "_fuzzy_state") stateful = f;
  }
  if (stateful.empty() && memoryless.extension() == ".h5") stateful = memoryless;
  if (!memoryless.empty() && !stateful.empty()) return {memoryless, stateful};
  std::string given;
  for (const auto& f : files) given += (given.empty() ? "" : ", ") + f;
  throw UserError("--tuned-fuzzy", given + ": " + name + "'s " + (memoryless.empty() ? "tuned system" : "tuned stateful system") +
                                       " is not among them (give " + name + "_fuzzy.fll and " + name +
                                       "_fuzzy_state.fll, or " + name + "_fuzzy.h5, e.g. from tables/, for every "
                                       "scooter config)");
}

// The last step: scripts/report.py writes <out>/report.html (figures and summary
// tables, one offline page). Optional: without a python3 that has matplotlib,
// h5py and numpy, or with CALFORGE_NO_REPORT=1 (the determinism test under the
// sanitizers sets it), one line says it was skipped and the job still succeeds.
// The script is found in the source tree beside calib/ (CALFORGE_SCRIPTS_DIR
// overrides); the interpreter is $CALFORGE_PYTHON, else python3 on PATH, else
// /usr/bin/python3 (the first whose --check passes). It runs as a child
// (core/child_process): Ctrl-C or SIGTERM stops it and ends the job with exit
// 130, every table kept; kill -9 of calforge stops it too.
void write_report(const std::string& out) {
  if (const char* no = std::getenv("CALFORGE_NO_REPORT"); no != nullptr && std::string(no) == "1") {
    std::cout << "report skipped: CALFORGE_NO_REPORT=1" << std::endl;
    return;
  }
  const char* sdir = std::getenv("CALFORGE_SCRIPTS_DIR");
  const std::filesystem::path script =
      (sdir != nullptr && *sdir != '\0' ? std::filesystem::path(sdir)
                                         : std::filesystem::path(kDefaultCalibDir).parent_path() / "scripts") /
      "report.py";
  if (!std::filesystem::is_regular_file(script)) {
    std::cout << "report skipped: " << script.generic_string() << " not found" << std::endl;
    return;
  }
  std::vector<std::string> candidates;
  if (const char* py = std::getenv("CALFORGE_PYTHON"); py != nullptr && *py != '\0') {
    candidates.emplace_back(py);
  } else {
    candidates = {"python3", "/usr/bin/python3"};
  }
  std::string python;
  for (const auto& c : candidates) {
    const ChildResult check = run_child({c, script.string(), "--check"}, true);
    if (check.interrupted) throw Interrupted("report not started; every table is written");
    if (check.exit_code == 0) {
      python = c;
      break;
    }
  }
  if (python.empty()) {
    std::string tried;
    for (const auto& c : candidates) tried += (tried.empty() ? "" : ", ") + c;
    std::cout << "report skipped: no python3 with matplotlib, h5py and numpy (tried " << tried
              << "; Debian: apt-get install python3-matplotlib python3-h5py python3-numpy)" << std::endl;
    return;
  }
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::vector<std::string> cmd = {python, script.string(), "--tables", out, "--calib", calib_dir().string()};
  if (!ec) {  // to simulate the EV trace it draws
    cmd.emplace_back("--calforge");
    cmd.push_back(self.string());
  }
  std::cout.flush();
  const ChildResult r = run_child(cmd, false);
  if (r.interrupted) {
    throw Interrupted(std::string("report stopped (") + (r.interrupted == SIGINT ? "SIGINT" : "SIGTERM") +
                      "); every table is written, " + out + "/report.html is not");
  }
  if (r.exit_code != 0) {
    std::cerr << "report: " << script.generic_string() << " failed ("
              << (r.term_signal ? "signal " + std::to_string(r.term_signal) : "exit " + std::to_string(r.exit_code))
              << "); every table is written, " << out << "/report.html is not" << std::endl;
  }
}

void run_main_job(const RunOptions& o) {
  check_output_dir(o.out);  // before minutes of work: a bad --out fails at once
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> tuned;  // likewise a --tuned-fuzzy list that misses a config
  for (const char* name : kShippedScooterConfigs)
    tuned.push_back(tuned_files_of(o.tuned_fuzzy, std::filesystem::path(name).stem().string()));
  // Compute everything first, then write: a failing config writes nothing.
  // Progress (stderr) covers the compute steps: each EV regen build, each
  // scooter build (with its tune), each EV experiment matrix, the exports;
  // it ends before the results are printed on stdout.
  constexpr std::size_t kEv = std::size(kShippedEvConfigs), kScooter = std::size(kShippedScooterConfigs);
  std::vector<RegenBuild> builds;
  std::vector<ScooterBuild> scooters;
  std::vector<EvExperiments> experiments;
  std::vector<EcuExports> ecu;
  {
    Progress progress("run", 2 * kEv + kScooter + 1, progress_mode(o.progress));
    const unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
    for (const char* name : kShippedEvConfigs) {
      progress.status(std::string("regen tables of ") + name);
      builds.push_back(build_regen(calib_dir() / name, {"smooth", jobs, false}));
      progress.tick();
    }
    for (std::size_t i = 0; i < kScooter; ++i) {
      const char* name = kShippedScooterConfigs[i];
      progress.status(std::string(tuned[i].first.empty() ? "tuning and comparing " : "comparing ") + name);
      scooters.push_back(
          build_scooter(calib_dir() / name, {tuned[i].first, tuned[i].second, o.seed, jobs, ProgressMode::kOff}));
      progress.tick();
    }
    // The thesis's experiment matrix (SPEC A.11) of each EV config, limited by its own regen table.
    for (const auto& b : builds) {
      progress.status("experiments of " + b.model.provenance.config_name);
      experiments.push_back(run_ev_experiments(b.model, regen_limit_from_tables(b.tables, b.model.name, b.model.config.battery.temperature_C)));
      progress.tick();
    }
    // DCM, A2L, CDFX, calibratable header and CSV of every set, generated before anything is written.
    progress.status("ECU exports");
    for (const auto& b : builds) ecu.push_back(ecu_exports(b.tables));
    for (const auto& b : scooters) ecu.push_back(ecu_exports(b.tables));
    progress.tick("computed");
  }
  for (const auto& b : builds) {
    OutputFiles f = write_table_outputs(o.out, b.tables, b.summary, b.plant);
    std::cout << "== " << b.model.name << " (" << b.model.provenance.config_name << ")\n"
              << b.summary << "wrote " << f.h5.generic_string() << ", " << f.header.generic_string() << ", "
              << f.summary.generic_string() << "\n";
  }
  for (const auto& e : experiments) {
    const std::filesystem::path json = std::filesystem::path(o.out) / (e.config + "_experiments.json");
    const std::filesystem::path text = std::filesystem::path(o.out) / (e.config + "_experiments.txt");
    write_file_atomic(json, ev_experiments_json(e).dump(2) + "\n");
    write_file_atomic(text, ev_experiments_text(e));
    std::cout << "wrote " << json.generic_string() << ", " << text.generic_string() << "\n";
  }
  for (const auto& b : scooters) {
    std::cout << "== " << b.model.name << " (" << b.model.provenance.config_name << ")\n" << b.summary
              << "fuzzy system " << b.tune_source << "\n" << (b.tune ? b.tune->report() : std::string())
              << "stateful fuzzy system " << b.tune_state_source << "\n"
              << (b.tune_state ? b.tune_state->report() : std::string()) << b.comparison_text
              << "wrote";
    for (const auto& f : write_scooter_outputs(o.out, b)) std::cout << " " << f.generic_string();
    std::cout << "\n";
  }
  for (const auto& e : ecu) {
    std::cout << "wrote";
    for (const auto& f : write_ecu_exports(o.out, e)) std::cout << " " << f.generic_string();
    std::cout << "\n";
  }
  // The shipped example studies (calib/studies/*.toml, in name order), at
  // their shipped size; the journal is removed once the study file is written.
  std::vector<std::filesystem::path> specs;
  for (const auto& e : std::filesystem::directory_iterator(calib_dir() / "studies"))
    if (e.path().extension() == ".toml") specs.push_back(e.path());
  std::sort(specs.begin(), specs.end());
  for (const auto& spec_file : specs) {
    const StudySpec spec = load_study_spec(spec_file);
    StudyRunOptions so;
    so.out = std::filesystem::path(o.out) / (spec_file.stem().string() + ".h5");
    so.jobs = std::max(1u, std::thread::hardware_concurrency());
    so.remove_journal = true;
    so.progress_lines = o.progress;
    const StudyOutcome r = run_study(spec, so);
    std::cout << "study " << spec_file.filename().generic_string() << ": " << r.total << " cases\nwrote "
              << r.h5.generic_string() << ", " << r.csv.generic_string() << "\n";
  }
  write_report(o.out);
}
}  // namespace

void add_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "The main job: every table and report for the shipped configs");
  cmd->add_option("--out", opts->out, "Output folder (default tables/)");
  cmd->add_option("--tuned-fuzzy", opts->tuned_fuzzy,
                  "Reuse these tuned scooter fuzzy systems instead of tuning them, for every scooter config "
                  "<config>_fuzzy.fll and <config>_fuzzy_state.fll (the memoryless and the stateful one), or "
                  "<config>_fuzzy.h5 which holds both (the sanitizer test does; the Release run in "
                  "scripts/test.sh tunes)");
  cmd->add_option("--seed", opts->seed, "Seed of the scooter fuzzy tuner (default 1)");
  cmd->add_flag("--progress", opts->progress,
                "Progress lines on stderr when it is not a terminal (on a terminal a bar is always shown)");
  cmd->callback([opts] { run_main_job(*opts); });
}

}  // namespace cf::cli
