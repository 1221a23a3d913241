// The EV forward simulator (SPEC A.2-A.7): the driver follows a drive cycle,
// the motor drives or regenerates, the friction brake and the regen motor are
// blended by the runtime's C code (runtime/cf_regen_blend.h), the battery
// integrates SOC; fixed step dt. Every step's quantities feed the energy
// ledger (ev/energy_ledger.hpp), which therefore closes.
//
// The loop is the one of calforge-rt too (src/plant/plant_ev_sim.h); this
// file gives it the C++ models and the double-precision regen tables.
// One step k, from t_k to t_k + dt (forces at the start, works at the mean
// speed, see models/longitudinal.hpp):
//   1. reference V_ref(t_k), V_ref(t_k + dt) (linear in the cycle's samples);
//      feed-forward force m_eq dV_ref/dt + road load at V_ref
//   2. driver -> accelerator / brake pedal
//   3. accelerator: tau = min(G_mtr alpha, tau_max(w_k), battery discharge
//      limit), F_drv = tau n eta / R_w
//      brake pedal: F_cmd = G_brk alpha; tau*(SOC_k, w_k) from the regen
//      table; cf_blend_step -> regen torque and friction force
//   4. longitudinal step -> V_{k+1} (stopping inside the step if need be)
//   5. motor electrical power at the mean motor speed; battery step at
//      P_e = P_dis - P_reg -> SOC_{k+1}
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/cycle.hpp"
#include "ev/energy_ledger.hpp"
#include "ev/ev_config.hpp"
#include "ev/regen_limit.hpp"
#include "models/brake_blend.hpp"
#include "plant_ev_sim.h"

namespace cf {

struct SimOptions {
  Braking braking = Braking::kActive;
  std::optional<double> dt_s;         // absent: [simulation] dt_s
  std::optional<double> initial_soc;  // fraction; absent: [simulation] initial_soc_pct
  bool trace = false;                 // record the time series
  // The pack's temperature (issue 21). battery_temperature_C: where the pack
  // starts (with the thermal model) or stays (without); absent:
  // battery.temperature_C, or ambient_C when only that is given (a car soaked
  // at the ambient). thermal: absent = [battery.thermal] enabled.
  std::optional<double> ambient_C;              // absent: [battery.thermal] ambient_C
  std::optional<double> battery_temperature_C;
  std::optional<bool> thermal;
};

// The pack's temperature over a run (issue 21, models/battery_thermal.hpp).
// Heat balance: heat_joule_J = heat_stored_J + heat_out_J, with heat_stored_J
// = C (T_end - T_start).
// The fields (plant_ev_thermal_result): enabled (1: the thermal model ran,
// else the pack sat at temperature_start_C), ambient_C, temperature_start_C,
// temperature_end_C, temperature_max_C, heat_capacity_J_per_K (C; 0 without
// the model), heat_joule_J (the cells' I^2 R_b over the run), heat_stored_J,
// heat_out_J (to the ambient air), fan_on_s, outside_data_s (time outside the
// cell data's temperatures, held at the end column).
struct BatteryThermalResult : plant_ev_thermal_result {
  BatteryThermalResult() : plant_ev_thermal_result{} {}
  explicit BatteryThermalResult(const plant_ev_thermal_result& t) : plant_ev_thermal_result(t) {}
};

// One stop of the reference: its final strictly decreasing run of samples
// down to standstill, [t_start, t_end], and what the car did over it
// (plant_ev_stop: t_start_s, t_end_s, speed_start_mps, e_kin_start_J = 1/2
// m_eq V^2 at t_start (the thesis's "total kinetic energy"), e_roll_J,
// e_aero_J, e_brake_friction_J, e_brake_regen_wheel_J and the electrical
// e_reg_J over the stop).
struct StopRecord : plant_ev_stop {
  StopRecord() : plant_ev_stop{} {}
  StopRecord(const plant_ev_stop& s) : plant_ev_stop(s) {}  // NOLINT: the loop's record, as is
  double recoverable_J() const { return e_kin_start_J - e_roll_J - e_aero_J; }  // SPEC A.7
};

// Time series, one row per step (values at the start of the step; forces,
// torques and battery quantities are the step's).
struct SimTrace {
  std::vector<double> time_s, speed_ref_kmh, speed_kmh, motor_torque_Nm, motor_speed_rpm, regen_force_N,
      friction_force_N, regen_limit_Nm, battery_power_W, battery_current_A, battery_voltage_V, soc_pct,
      battery_temperature_C;
  // The columns in the order above: a row is pushed and reserved through them.
  static constexpr std::size_t kColumns = 13;
  std::array<std::vector<double>*, kColumns> columns() {
    return {&time_s,          &speed_ref_kmh,     &speed_kmh,         &motor_torque_Nm, &motor_speed_rpm,
            &regen_force_N,   &friction_force_N,  &regen_limit_Nm,    &battery_power_W, &battery_current_A,
            &battery_voltage_V, &soc_pct,         &battery_temperature_C};
  }
};

// The battery's extremes over a run and the time it spends above its charge
// limits (SPEC A.11 item 4: what a regen limit that ignores the battery
// costs). The limits are the pack's charge_current_max_A and voltage_max_V;
// a step counts as over a limit when it exceeds it by more than
// kBatteryLimitTolerance (relative), so that a table that holds the limit
// exactly (its cells sit on it to 1e-12) is not counted for the round-off of
// a step's mean speed.
inline constexpr double kBatteryLimitTolerance = 1e-3;
// The fields (plant_ev_extremes): charge_current_max_A (largest charge
// current, magnitude >= 0), terminal_voltage_max_V, over_charge_current_s
// and over_voltage_s (time above charge_current_max_A / voltage_max_V).
struct BatteryExtremes : plant_ev_extremes {
  BatteryExtremes() : plant_ev_extremes{} {}
  explicit BatteryExtremes(const plant_ev_extremes& e) : plant_ev_extremes(e) {}
};

// |heat_joule - heat_stored - heat_out| / the largest of the three (0 when all are 0).
double thermal_balance_rel_error(const BatteryThermalResult& t);

struct SimResult {
  std::string cycle;
  Braking braking = Braking::kActive;
  double dt_s = 0;
  std::size_t steps = 0;
  double duration_s = 0;
  double distance_m = 0;
  double soc_start = 0, soc_end = 0;  // fractions
  EnergyLedger ledger;
  double speed_error_rms_mps = 0, speed_error_max_mps = 0;
  std::vector<StopRecord> stops;
  double e_kin_stops_J = 0;  // sum of the stops' E_kin
  BatteryExtremes battery;
  BatteryThermalResult thermal;
  SimTrace trace;
};

// Stops of a cycle (in the cycle's own samples).
std::vector<StopRecord> find_stops(const Cycle& cycle);

// The top speed (m/s) the motor's speed range allows through the drivetrain.
double top_speed_mps(const EvModel& model);
// UserError naming `where` (e.g. "--cycle") if the cycle is faster than top_speed_mps.
void check_cycle_reachable(const EvModel& model, const Cycle& cycle, const std::string& where);

// The plant of a run as the shared loop (plant_ev_sim.h) reads it: views of
// the model's arrays and of `pack`'s (the fixed pack, or the config's, whose
// limits and R_conn every temperature column shares), which must outlive it.
plant_ev ev_plant_view(const EvModel& model, const BatteryPack& pack);

// Runs the cycle. `limit` is the regen table both strategies are limited by
// (SPEC A.6: F_reg <= F_reg,max(V, SOC)). Throws UserError on a bad dt.
SimResult simulate_ev(const EvModel& model, const RegenLimit& limit, const Cycle& cycle, const SimOptions& options);

}  // namespace cf
