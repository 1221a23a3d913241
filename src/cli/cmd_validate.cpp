// calforge validate FILE: check a config, a component map, a cycle or a table
// file without running anything. Exit 0 and one line of what it is, or exit 1
// with every problem. A table file's sets that calforge-rt runs (an EV's
// regen table with its plant, a scooter's fuzzy manager with its plant) are
// also loaded by the runtime's own loader (rt_model/rt_load_set.h), so that
// validate refuses what calforge-rt or the embedded build would.
#include <cstring>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "components/battery_cells.hpp"
#include "components/component_file.hpp"
#include "components/engine_map.hpp"
#include "components/motor_map.hpp"
#include "core/config.hpp"
#include "core/cycle.hpp"
#include "core/hdf5_io.hpp"
#include "core/paths.hpp"
#include "ems/scooter_config.hpp"
#include "ev/ev_config.hpp"
#include "plant_ev_tables.h"
#include "plant_scooter_tables.h"
#include "rt_load_set.h"

namespace cf::cli {

namespace {
namespace fs = std::filesystem;

void validate_toml(const fs::path& file) {
  toml::table t = config::parse_file(file);
  const std::string kind = t["kind"].value_or(std::string());
  if (kind == "ev") {
    EvModel m = load_ev_config(file);
    std::cout << file.generic_string() << ": ok (EV config; " << m.provenance.inputs.size()
              << " input files, inputs sha256 " << m.provenance.inputs_sha256.substr(0, 16) << ")\n";
    return;
  }
  if (kind == "scooter_rex") {
    ScooterModel m = load_scooter_config(file);
    std::cout << file.generic_string() << ": ok (scooter_rex config; " << m.provenance.inputs.size()
              << " input files, inputs sha256 " << m.provenance.inputs_sha256.substr(0, 16) << ")\n";
    return;
  }
  if (!kind.empty())
    throw UserError(location(file), "kind = \"" + kind + "\": unknown config kind (known: ev, scooter_rex)");
  // Component files have no kind: recognise them by their tables.
  if (t.at_path("map.efficiency_quadrants")) {
    MotorMapData m = load_motor_map(file);
    std::cout << file.generic_string() << ": ok (motor map, " << m.speed_rad_s.size() << " speeds x "
              << m.torque_Nm.size() << " torques)\n";
  } else if (t.at_path("cell.voc_V")) {
    CellTableData c = load_cell_table(file);
    std::cout << file.generic_string() << ": ok (Rint cell data, " << c.temperature_C.size() << " temperatures x "
              << c.soc.size() << " SOC)\n";
  } else if (t.at_path("map.bsfc_g_per_kWh")) {
    EngineMapData e = load_engine_map(file);
    std::cout << file.generic_string() << ": ok (engine map, " << e.speed_rad_s.size() << " speeds x "
              << e.torque_Nm.size() << " torques)\n";
  } else {
    throw UserError(location(file), "not a calforge config (no kind = \"...\") nor a known component map");
  }
}

// The sets that calforge-rt runs (an EV's regen table with its plant, a
// scooter's fuzzy manager with its plant), each loaded and checked as the
// runtime takes it: "ev_thesis (EV)", ... in `taken`; a set the runtime
// refuses goes into `problems` with the loader's line ("<dataset>: <rule>").
void check_runtime_set(const std::string& name, const cf_ts_set& s, std::vector<std::string>& taken,
                       Problems& problems) {
  const bool scooter = cf_ts_table_get(&s, plant_scooter_table(PLANT_SCOOTER_scooter_mass_kg)->name) != nullptr;
  const bool ev = cf_ts_table_get(&s, "regen_torque_opt_Nm") != nullptr &&
                  cf_ts_table_get(&s, plant_ev_table(PLANT_EV_vehicle_mass_kg)->name) != nullptr;
  if (!scooter && !ev) return;  // tables for the ECU or a report alone: not calforge-rt's
  rt_loaded model;
  char err[2048];
  if (rt_load_set(name.c_str(), &s, &model, err, sizeof err) != 0) {
    const std::size_t skip = std::strncmp(err, (name + ": ").c_str(), name.size() + 2) == 0 ? name.size() + 2 : 0;
    problems.add(name, err + skip);
    return;
  }
  rt_loaded_free(&model);
  taken.push_back(std::string(s.name) + (scooter ? " (scooter)" : " (EV)"));
}

void validate_file(const std::string& name, bool allow_unhashed) {
  const fs::path file(name);
  check_input_file(file, "a file to check");
  const std::string ext = file.extension().string();
  if (ext == ".toml") {
    validate_toml(file);
  } else if (ext == ".h5" || ext == ".hdf5") {
    std::vector<std::string> rt;
    Problems runtime;
    ReadH5Options opt;
    opt.allow_unhashed = allow_unhashed;
    opt.on_set = [&](const cf_ts_set& s) { check_runtime_set(name, s, rt, runtime); };
    auto sets = read_h5(file, opt);
    runtime.throw_if_any();
    std::size_t n = 0;
    for (const auto& s : sets) n += s.tables.size();
    // calforge-rt takes a file of one set; a file of several (a study's) has
    // sets its loader takes, each to be written alone for it.
    std::string runs;
    for (const auto& r : rt)
      runs += (!runs.empty() ? ", " : sets.size() == 1 ? "; calforge-rt runs " : "; calforge-rt's loader takes ") + r;
    if (!rt.empty() && sets.size() > 1) runs += " (calforge-rt reads a file of one set)";
    std::cout << name << ": ok (" << sets.size() << " table set(s), " << n << " tables, checksums verified" << runs
              << ")\n";
  } else if (ext == ".csv") {
    Cycle c = load_cycle_csv(file);
    std::cout << name << ": ok (drive cycle, " << c.time_s.size() << " samples)\n";
  } else {
    throw UserError(name, "unknown file type \"" + ext + "\": expected .toml, .h5 or .csv");
  }
}
}  // namespace

void add_validate_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto allow_unhashed = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("validate", "Check a config, component map, cycle or table file");
  cmd->add_option("FILE", *file, "File to check")->required();
  cmd->add_flag("--allow-unhashed", *allow_unhashed,
                "Accept a table set without its content_sha256 (a foreign file), saying so");
  cmd->callback([file, allow_unhashed] { validate_file(*file, *allow_unhashed); });
}

}  // namespace cf::cli
