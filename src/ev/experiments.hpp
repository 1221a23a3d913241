// The thesis's experiment matrix (SPEC A.11) on one EV config:
//   1. constant-slope stops from 30/60/90 km/h in 10/15/20 s, ending at
//      t = 100 s of a 100 s run (constant speed before), both strategies:
//      E_kin, E_aero, E_roll and recoverable energy over the stop, E_reg, ERR;
//      and the active/passive ratio of the energy recovered over the stop;
//   2. FTP-75, ECE-15 and ECE-40 (6 x ECE-15), both strategies: E_reg, E_dis,
//      ERR, active/passive;
//   3. UDDS, passive: the total braking energy at the wheels;
//   4. what the optimal table buys: FTP-75, US06 (capped at the car's top
//      speed) and the 90 km/h stops, active, limited once by the regen table
//      and once by the motor's generating-torque curve alone: E_reg, the
//      battery's largest charge current and terminal voltage, and the time
//      spent above the charge-current and voltage limits;
//   5. over battery temperature (issue 21): FTP-75 and US06 (capped), active,
//      at 0, 25 and 41 C ambient with the pack soaked there, the thermal
//      model off and on: E_reg, ERR, the largest charge current, the pack's
//      temperature rise and heat;
//   6. what the temperature axis buys (a 3-D table): the same cycles from 90 %
//      SOC at 0 and 41 C ambient, the pack warming, limited by the 3-D table
//      and by its plane at battery.temperature_C alone: E_reg, the largest
//      charge current and terminal voltage, the time over the limits.
// Both strategies are limited by the same regen table (SPEC A.6).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ev/ev_sim.hpp"

namespace cf {

// A 100 s run (by default): v0 (m/s) until run_s - stop_s, then linear to 0 at run_s.
Cycle constant_slope_stop(double v0_mps, double stop_s, double run_s = 100.0);

struct EvStopExperiment {
  double v0_kmh = 0, stop_s = 0;
  Braking braking = Braking::kPassive;
  double e_kin_J = 0, e_aero_J = 0, e_roll_J = 0, e_recoverable_J = 0;  // over the stop
  double e_reg_stop_J = 0;  // recovered (electrical) over the stop
  double e_reg_J = 0, e_dis_J = 0, err_pct = 0;  // over the whole run (ERR = E_reg / E_dis, eq 2.21)
  double speed_error_max_kmh = 0;
  // E_reg over the stop, active / passive, on both rows of the pair; empty
  // when the passive run recovers nothing.
  std::optional<double> e_reg_ratio;
  bool followed() const;  // max speed error <= kStopFollowedKmh
};
// SPEC A.11 item 1: every stop is followed within this (km/h).
inline constexpr double kStopFollowedKmh = 0.5;

struct EvCycleExperiment {
  std::string cycle;
  SimResult passive, active;  // without traces
  // E_reg(active) / E_reg(passive); empty when passive recovers nothing.
  std::optional<double> e_reg_ratio() const;
};

struct EvUddsBraking {
  double e_brake_total_wheel_J = 0, e_brake_friction_J = 0, e_brake_regen_wheel_J = 0;
  double e_kin_stops_J = 0;
  std::size_t stops = 0;
  double distance_km = 0, speed_error_rms_kmh = 0;
};

// One run of item 4 under both limits (active braking, without traces).
struct EvTableValue {
  std::string run;        // e.g. "ftp75", "us06_capped_115kmh", "stop_90kmh_10s"
  SimResult table;        // limited by the regen table tau*(SOC, speed)
  SimResult curve;        // limited by the generating-torque curve alone
};

// One run of item 5 (issue 21): active braking at an ambient temperature,
// the pack soaked at it, with the thermal model off (the pack stays at the
// ambient) or on (it warms from there).
struct EvTemperatureRun {
  std::string run;  // "ftp75", "us06_capped_115kmh"
  double ambient_C = 0;
  bool thermal = false;
  SimResult result;  // without trace
};

// One run of item 6 (issue 21): what the temperature axis buys. Active
// braking from kTemperatureAxisSoc, the pack soaked at the ambient and
// warming, limited by the 3-D table at the pack's temperature and by its
// plane at battery.temperature_C alone (the 2-D map a calibration without
// the axis would flash).
struct EvTemperatureAxisValue {
  std::string run;
  double ambient_C = 0;
  SimResult table, plane;  // without traces
};
inline constexpr double kTemperatureAxisSoc = 0.90;  // where the voltage limit binds
inline constexpr double kTemperatureAxisAmbientsC[] = {0.0, 41.0};

struct EvExperiments {
  std::string config;  // config name, e.g. "ev_thesis"
  std::vector<EvStopExperiment> stops;
  std::vector<EvCycleExperiment> cycles;
  EvUddsBraking udds;
  std::vector<EvTableValue> table_value;
  double charge_current_limit_A = 0, voltage_limit_V = 0;  // the pack's, for item 4
  // 5. over battery temperature (only when the cell data has a thermal model)
  std::vector<EvTemperatureRun> battery_temperature;
  std::vector<double> table_temperatures_C;  // the regen table's temperature axis; empty: a 2-D table
  double table_temperature_C = 0;            // the 2-D table's battery temperature
  // 6. what the temperature axis buys (3-D tables and a thermal model only)
  std::vector<EvTemperatureAxisValue> temperature_axis_value;
};

// Item 5's ambient temperatures, C: the cell data's columns.
inline constexpr double kExperimentAmbientsC[] = {0.0, 25.0, 41.0};

// `cycle` with its speed capped at v_max (m/s), named NAME_capped_<km/h>kmh:
// for a cycle faster than the car's top speed (US06 on the shipped gear).
Cycle capped_cycle(const Cycle& cycle, double v_max_mps);

// Runs the matrix; the shipped cycles are loaded by name.
EvExperiments run_ev_experiments(const EvModel& model, const RegenLimit& limit);

// `--json`: {"config", "stops": [...], "cycles": [...], "udds_braking": [{...}],
// "table_value": [...]},
// one object per row;
// numbers rounded to what the model resolves (mJ, 1e-6 %, 1e-6 km/h), so
// the committed report is stable.
nlohmann::ordered_json ev_experiments_json(const EvExperiments& e);
// The readable table, units on every number.
std::string ev_experiments_text(const EvExperiments& e);

}  // namespace cf
