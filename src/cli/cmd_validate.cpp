// calforge validate FILE: check a config, a component map, a cycle or a table
// file without running anything. Exit 0 and one line of what it is, or exit 1
// with every problem.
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

void validate_file(const std::string& name, bool allow_unhashed) {
  const fs::path file(name);
  check_input_file(file, "a file to check");
  const std::string ext = file.extension().string();
  if (ext == ".toml") {
    validate_toml(file);
  } else if (ext == ".h5" || ext == ".hdf5") {
    auto sets = read_h5(file, {allow_unhashed});
    std::size_t n = 0;
    for (const auto& s : sets) n += s.tables.size();
    std::cout << name << ": ok (" << sets.size() << " table set(s), " << n << " tables, checksums verified)\n";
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
