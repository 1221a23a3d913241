// The scooter's engine-generator (range extender), SPEC B.1 and B.5.
//
// Engine: a published fuel map (components/engine_map.hpp; default the Geo
// 1.0 L) with its torque axis, full-load curve and fuel rate scaled by
// torque_scale (0.15: 41 kW -> 6.15 kW; BSFC unchanged). Generator + DC/DC:
// a constant efficiency (0.90): P_elec = eta * P_shaft.
//
// The optimal operating line: for each electrical power level, the engine
// speed and torque of least fuel rate, found by a search over engine speed
// (step line_speed_step_rpm) with torque = P_shaft / speed, inside the map's
// torque axis and under the full-load curve, fuel rate interpolated
// bilinearly in the map. The generator runs on this line, so its fuel model
// is a curve P_elec -> fuel rate (or a measured curve from the config).
//
// Operation: off (0 W), or on with P in [power_min, power_max_effective];
// power_max_effective = min(power_max, eta x the engine's maximum shaft
// power). The output follows its command through a first-order lag (time
// constant tau) and a rate limit (W/s); each start costs start_fuel_g. With
// tau = 0 and rate = 0 the generator is ideal (output = command).
#pragma once

#include <filesystem>
#include <vector>

#include "components/engine_map.hpp"
#include "core/config.hpp"
#include "core/lut.hpp"
#include "plant_genset.h"

namespace cf {

// [genset] of a scooter config.
struct GensetParams {
  std::filesystem::path engine_map;
  double torque_scale = 1;             // engine torque (and fuel-rate) scale, -
  double efficiency = 1;               // generator + DC/DC, -
  double power_min_W = 0;              // electrical, when on
  double power_max_W = 0;              // electrical, when on (before the engine's limit)
  double rate_limit_W_per_s = 0;       // 0 = no rate limit
  double time_constant_s = 0;          // 0 = no lag
  double start_fuel_g = 0;             // fuel per start
  double line_power_step_W = 50;       // largest spacing of the optimal-line table (equal steps)
  double line_speed_step_rpm = 2;      // resolution of the speed search
  std::vector<double> fuel_curve_power_W;  // optional measured curve (electrical power)
  std::vector<double> fuel_curve_g_per_s;  // its fuel rates
};
const config::Schema<GensetParams>& genset_schema();

struct OptimalLine {
  std::vector<double> power_elec_W;  // table axis: power_min .. power_max_effective
  std::vector<double> power_shaft_W;
  std::vector<double> speed_rad_s;
  std::vector<double> torque_Nm;
  std::vector<double> fuel_g_per_s;
  std::vector<double> bsfc_g_per_kWh;  // at the shaft
  // The point of least BSFC over the whole line (searched on a 1 W grid around
  // the best table level).
  double best_power_shaft_W = 0, best_speed_rad_s = 0, best_torque_Nm = 0, best_bsfc_g_per_kWh = 0;
  double engine_power_max_W = 0;  // shaft, along the scaled full-load curve
};

struct Genset {
  OptimalLine line;
  Lut1 fuel_rate_g_per_s;  // over electrical power (W): the line, or the measured curve
  double efficiency = 1;
  double power_min_W = 0;
  double power_max_W = 0;  // effective
  double rate_limit_W_per_s = 0;
  double time_constant_s = 0;
  double start_fuel_g = 0;
  double fuel_lhv_J_per_g = 0;
  bool measured_curve = false;
  // Fuel per electrical energy at the best point, g/J (values stored battery
  // energy in SOC-corrected fuel).
  double best_fuel_per_elec_g_per_J = 0;
};

// Least-fuel operating point for a shaft power (W) on the scaled map; returns
// false if no speed of the map can make it. Exposed for tests.
struct EnginePoint {
  double speed_rad_s = 0, torque_Nm = 0, fuel_g_per_s = 0;
};
bool least_fuel_point(const EngineMapData& map, double torque_scale, double power_shaft_W, double speed_step_rad_s,
                      EnginePoint& out);

// Throws UserError (where = `where`) if power_min exceeds what the engine can make.
Genset make_genset(const EngineMapData& map, const GensetParams& p, const std::string& where);

struct GensetState {
  bool on = false;
  double power_W = 0;  // electrical output over the last step
};
struct GensetCommand {
  bool on = false;
  double power_W = 0;  // ignored when off; clamped into [power_min, power_max]
};

// The generator's constants as the plant kernels take them (plant/plant_genset.h).
inline plant_genset genset_kernel(const Genset& g) {
  return plant_genset{g.power_min_W, g.power_max_W, g.rate_limit_W_per_s, g.time_constant_s, g.start_fuel_g,
                      g.efficiency};
}

// 1 - exp(-dt / tau), or 1 when tau = 0: the lag's share per step.
inline double genset_lag_factor(const Genset& g, double dt_s) {
  return plant_genset_lag_factor(g.time_constant_s, dt_s);
}

// The output over the next step (plant_genset_step): off -> 0; a start ->
// power_min; on -> the lagged, rate-limited move toward the clamped command.
inline GensetState genset_step(const Genset& g, const GensetState& s, const GensetCommand& cmd, double dt_s,
                               double lag_factor) {
  const plant_genset k = genset_kernel(g);
  const plant_genset_state n =
      plant_genset_step(&k, plant_genset_state{s.on ? 1 : 0, s.power_W}, cmd.on ? 1 : 0, cmd.power_W, dt_s, lag_factor);
  return {n.on != 0, n.power_W};
}

}  // namespace cf
