// The range-extender scooter config (calib/scooter_rex.toml, kind =
// "scooter_rex"): vehicle, transmission, motor, battery, genset, the energy
// manager's window and strategies, and the paper's experiments. Read strictly
// (one Schema per section, next to its struct); load_scooter_config also loads
// the components it names and builds the models, reporting every problem.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/table_set.hpp"
#include "ems/fuzzy.hpp"
#include "models/genset.hpp"
#include "models/scooter_battery.hpp"
#include "models/scooter_motor.hpp"
#include "models/scooter_vehicle.hpp"

namespace cf {

// [ems]: the SOC window and the run defaults.
struct EmsParams {
  double soc_low = 0.5;    // fraction; window low (thermostat on below it)
  double soc_high = 0.8;   // fraction; window high (thermostat off above it)
  double soc0 = 0.65;      // initial SOC of a run unless --soc0-pct
  double dt_s = 1.0;       // simulation step unless --dt
};
struct ThermostatParams {
  std::optional<double> power_W;  // absent: the optimal line's best point (electrical)
};
struct FollowerParams {
  double correction_power_max_W = 0;  // P_chg,max of the SOC correction (SPEC B.3)
};
struct FuzzyParams {
  std::vector<double> soc_peaks_pct, pm_peaks_kW, singletons_kW;  // in file units (%, kW)
  std::array<int, kFuzzyRules> rules{};  // read by a custom reader ([fuzzy] rules = 7 rows of 6)
};
// [experiments]: SPEC B.4.
struct ExperimentParams {
  std::string electric_cycle = "ece15";
  int electric_repeat = 31;
  double electric_grade_pct = 0;
  double electric_soc0 = 1.0;
  std::string hybrid_cycle = "ece15";
  int hybrid_repeat = 300;
  double hybrid_grade_pct = 5;
  double hybrid_soc0 = 0.65;
};

struct ScooterConfig {
  std::string kind;  // "scooter_rex"
  std::string description;
  ScooterVehicleParams vehicle;
  ScooterTransmissionParams transmission;
  ScooterMotorParams motor;
  ScooterBatteryParams battery;
  GensetParams genset;
  EmsParams ems;
  ThermostatParams thermostat;
  FollowerParams follower;
  FuzzyParams fuzzy;
  ExperimentParams experiments;
};
const config::Schema<ScooterConfig>& scooter_config_schema();

struct ScooterModel {
  std::string name;  // config stem ("scooter_rex"): names the table set
  std::filesystem::path file;
  ScooterConfig config;
  ScooterDrivetrain drivetrain;
  ScooterMotor motor;
  ScooterBattery battery;
  Genset genset;
  FuzzySystem fuzzy;
  double thermostat_power_W = 0;
  Provenance provenance;
};

ScooterModel load_scooter_config(const std::filesystem::path& file);

// Top speed (m/s) the drivetrain allows at the motor's top speed (paper: 8000 rpm
// -> 65.0 km/h with 14/55 x 21/49 and D = 0.3952 m; the paper prints 71).
double scooter_top_speed_mps(const ScooterModel& m);

}  // namespace cf
