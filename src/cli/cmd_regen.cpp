// calforge regen build --config F [--out DIR] [--method grid]
#include <algorithm>
#include <chrono>
#include <thread>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/progress.hpp"
#include "pipeline/regen_build.hpp"
#include "pipeline/table_outputs.hpp"

namespace cf::cli {

namespace {
struct RegenOptions {
  std::string config;
  std::string out = "tables";
  std::string method;  // empty: the config's regen.method
  bool verbose = false;
  bool quiet = false;
  bool progress = false;  // progress lines on stderr when it is not a terminal
  std::optional<double> max_memory_GB;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
};

void run_regen_build(const RegenOptions& o) {
  check_output_dir(o.out);  // before the solve: a bad --out fails at once
  const auto t0 = std::chrono::steady_clock::now();
  RegenBuild b = build_regen(o.config, {o.method, o.jobs, o.verbose, progress_mode(o.progress), o.max_memory_GB});
  const auto t1 = std::chrono::steady_clock::now();
  OutputFiles f = write_table_outputs(o.out, b.tables, b.summary, b.plant);
  if (o.verbose)
    for (const RegenPlane& p : b.planes) std::cerr << p.final.solver_log;
  if (o.quiet) return;
  std::cout << b.model.name << ": " << b.summary;
  std::cout << "swept in " << std::chrono::duration<double, std::milli>(t1 - t0).count()
            << " ms (including loading)\nwrote " << f.h5.generic_string() << ", " << f.header.generic_string()
            << ", " << f.summary.generic_string() << "\n";
}
}  // namespace

void add_regen_command(CLI::App& app) {
  CLI::App* regen = app.add_subcommand("regen", "Regenerative-braking tables (SPEC Part A)");
  regen->require_subcommand(1);
  auto opts = std::make_shared<RegenOptions>();
  CLI::App* build = regen->add_subcommand("build", "Sweep the regen grid of an EV config and write its tables");
  build->add_option("--config", opts->config, "EV config (TOML), e.g. calib/ev_thesis.toml")->required();
  build->add_option("--out", opts->out, "Output folder (default tables/)");
  build->add_option("--method", opts->method,
                    "grid (the thesis's sweep), refined (per-cell NLopt), smooth (whole-table Ipopt); "
                    "default: the config's regen.method")
      ->check(CLI::IsMember({"grid", "refined", "smooth"}));
  build->add_flag("--verbose", opts->verbose, "Print the solver's log (Ipopt) on stderr");
  build->add_flag("--quiet", opts->quiet, "Print nothing on success");
  build->add_flag("--progress", opts->progress,
                  "Progress lines on stderr when it is not a terminal, for large grids (on a terminal a bar is "
                  "shown for them)");
  build->add_option("--max-memory-GB", opts->max_memory_GB,
                    "Refuse a build whose memory estimate is above this (default: half the available memory)");
  build->add_option("--jobs", opts->jobs, "Threads for the sweep (default: the core count); tables do not depend on it")
      ->check(CLI::Range(1u, 1024u));
  build->callback([opts] { run_regen_build(*opts); });
}

}  // namespace cf::cli
