#include "ev/ev_config.hpp"

#include "components/battery_cells.hpp"
#include "components/motor_map.hpp"
#include "core/provenance.hpp"

namespace cf {

const config::Schema<EvConfig>& ev_config_schema() {
  static const config::Schema<EvConfig> s = [] {
    config::Schema<EvConfig> d;
    d.text("kind", &EvConfig::kind, {.choices = {"ev"}, .doc = "config kind"})
        .text("description", &EvConfig::description, {.default_value = "", .doc = "free text"})
        .table("vehicle", &EvConfig::vehicle, vehicle_schema())
        .table("drivetrain", &EvConfig::drivetrain, drivetrain_schema())
        .table("motor", &EvConfig::motor, motor_schema())
        .table("battery", &EvConfig::battery, battery_schema())
        .table("regen", &EvConfig::regen, regen_grid_schema(), /*required=*/false)
        .table("simulation", &EvConfig::simulation, simulation_schema(), /*required=*/false)
        .table("driver", &EvConfig::driver, driver_schema(), /*required=*/false)
        .table("brake", &EvConfig::brake, friction_brake_schema(), /*required=*/false)
        .table("blending", &EvConfig::blending, blend_schema(), /*required=*/false);
    return d;
  }();
  return s;
}

std::string config_kind(const std::filesystem::path& file) {
  toml::table t = config::parse_file(file);
  if (auto k = t["kind"].value<std::string>()) return *k;
  return "";
}

EvModel load_ev_config(const std::filesystem::path& file) { return load_ev_config(file, {}); }

EvModel load_ev_config(const std::filesystem::path& file, const std::vector<config::Override>& overrides) {
  config::Context ctx;
  EvModel m;
  toml::table root = config::parse_file(file);
  if (!overrides.empty()) {
    Problems pr;
    config::apply_overrides(root, overrides, location(file), pr);
    pr.throw_if_any();
  }
  m.config = config::load_table(root, file, ev_config_schema(), &ctx);
  m.name = file.stem().string();
  m.file = file;
  // Components: each loader reports all of its own file's problems; collect
  // the problems of both files before failing.
  Problems pr;
  std::optional<MotorMapData> map;
  std::optional<CellTableData> cells;
  try {
    map = load_motor_map(m.config.motor.map);
  } catch (const UserError& e) {
    for (const auto& p : e.problems()) pr.add(p);
  }
  try {
    cells = load_cell_table(m.config.battery.cells);
  } catch (const UserError& e) {
    for (const auto& p : e.problems()) pr.add(p);
  }
  pr.throw_if_any();
  m.motor = make_motor(*map, m.config.motor.torque_scale, m.config.motor.speed_scale);
  m.pack = make_battery_pack(*cells, m.config.battery, location(file));
  m.pack_columns = make_battery_packs(*cells, m.config.battery);
  if (cells->thermal || m.config.battery.thermal.enabled)
    m.thermal = make_pack_thermal(*cells, m.config.battery, m.config.battery.thermal,
                                  location(file) + ": battery.thermal");
  m.cells = std::move(*cells);
  m.provenance = make_provenance(file, ctx.named_files);
  record_overrides(m.provenance, overrides);
  return m;
}

}  // namespace cf
