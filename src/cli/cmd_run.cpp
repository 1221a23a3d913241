// calforge run [--out DIR]: the main job. Every table the toolchain makes, for
// every shipped config, into DIR (default tables/).
#include <algorithm>
#include <iostream>
#include <thread>
#include <memory>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/paths.hpp"
#include "ems/scooter_build.hpp"
#include "export/ecu_exports.hpp"
#include "ev/experiments.hpp"
#include "regen/regen_build.hpp"
#include "regen/regen_tables.hpp"

namespace cf::cli {

namespace {
struct RunOptions {
  std::string out = "tables";
};

// The shipped configs the main job runs, relative to the calib folder.
const char* const kShippedEvConfigs[] = {"ev_thesis.toml", "ev_realistic.toml"};
const char* const kShippedScooterConfigs[] = {"scooter_rex.toml"};

void run_main_job(const RunOptions& o) {
  // Compute everything first, then write: a failing config writes nothing.
  std::vector<RegenBuild> builds;
  for (const char* name : kShippedEvConfigs) builds.push_back(build_regen(calib_dir() / name, {"smooth", std::max(1u, std::thread::hardware_concurrency()), false}));
  std::vector<ScooterBuild> scooters;
  for (const char* name : kShippedScooterConfigs) scooters.push_back(build_scooter(calib_dir() / name));
  // The thesis's experiment matrix (SPEC A.11) of each EV config, limited by its own regen table.
  std::vector<EvExperiments> experiments;
  for (const auto& b : builds)
    experiments.push_back(run_ev_experiments(b.model, regen_limit_from_tables(b.tables, b.model.name)));
  // DCM, A2L, CDFX, calibratable header and CSV of every set, generated before anything is written.
  std::vector<EcuExports> ecu;
  for (const auto& b : builds) ecu.push_back(ecu_exports(ecu_subset(b.tables), b.tables));
  for (const auto& b : scooters) ecu.push_back(ecu_exports(ecu_subset(b.tables), b.tables));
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
    std::cout << "== " << b.model.name << " (" << b.model.provenance.config_name << ")\n" << b.summary << "wrote";
    for (const auto& f : write_scooter_outputs(o.out, b)) std::cout << " " << f.generic_string();
    std::cout << "\n";
  }
  for (const auto& e : ecu) {
    std::cout << "wrote";
    for (const auto& f : write_ecu_exports(o.out, e)) std::cout << " " << f.generic_string();
    std::cout << "\n";
  }
}
}  // namespace

void add_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "The main job: every table and report for the shipped configs");
  cmd->add_option("--out", opts->out, "Output folder (default tables/)");
  cmd->callback([opts] { run_main_job(*opts); });
}

}  // namespace cf::cli
