// The EV config (calib/ev_*.toml): the thesis car, its components and the
// regen grid. load_ev_config reads it strictly, loads the component files it
// names and builds the models, reporting every problem of the config (and
// then of the components) with file:line:col.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/config_override.hpp"
#include "core/table_set.hpp"
#include "ev/sim_params.hpp"
#include "models/brake_blend.hpp"
#include "models/driver.hpp"
#include "models/battery.hpp"
#include "models/battery_thermal.hpp"
#include "models/motor.hpp"
#include "models/vehicle.hpp"
#include "regen/regen_params.hpp"

namespace cf {

struct EvConfig {
  std::string kind;         // "ev"
  std::string description;  // free text for reports
  VehicleParams vehicle;
  DrivetrainParams drivetrain;
  MotorParams motor;
  BatteryParams battery;
  RegenGridParams regen;
  SimulationParams simulation;  // [simulation]: step, initial SOC (issue 3)
  DriverParams driver;          // [driver]: PI gains, feed-forward
  FrictionBrakeParams brake;    // [brake]: pedal -> friction force curve
  BlendParams blending;         // [blending]: regen command hold and rate limit
};
const config::Schema<EvConfig>& ev_config_schema();

struct EvModel {
  std::string name;  // config file stem: names the table set ("ev_thesis")
  std::filesystem::path file;  // the config file as the user named it (for messages)
  EvConfig config;
  Motor motor;
  BatteryPack pack;  // at battery.temperature_C
  // A pack whose temperature moves (issue 21): the cell data, the pack at
  // each of its temperatures, and the thermal model when the data has one.
  CellTableData cells;
  BatteryPackOverTemperature pack_columns;
  std::optional<PackThermal> thermal;
  Provenance provenance;
};

EvModel load_ev_config(const std::filesystem::path& file);
// The same with dotted-key overrides applied on top of the file (batch
// studies). They are read by the same schema; the provenance records them
// (settings "override.<key>") and its inputs hash covers them.
EvModel load_ev_config(const std::filesystem::path& file, const std::vector<config::Override>& overrides);

// The `kind` key of a config file ("ev", ...), or "" when it has none;
// throws UserError on a TOML syntax error.
std::string config_kind(const std::filesystem::path& file);

}  // namespace cf
