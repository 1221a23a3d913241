// The EV simulator's loop (ev/ev_sim.hpp), internal to the two files that
// compile it: ev_sim.cpp instantiates it for a pack at one temperature,
// ev_sim_thermal.cpp for a pack that warms (the thermal model). Two
// translation units, so that each instantiation gets the compiler's whole
// inlining budget: with both in one file GCC stopped inlining the blending
// step into the fixed-temperature loop, +6 % instructions per step.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "cf_regen_blend_step.h"
#include "core/error.hpp"
#include "core/format.hpp"
#include "ev/ev_sim.hpp"
#include "models/driver.hpp"
#include "models/longitudinal.hpp"
#include "models/powertrain.hpp"
#include "plant_battery_thermal.h"

namespace cf::ev_loop {

inline constexpr double kKmh = 3.6;

// Linear interpolation in the cycle's samples at non-decreasing query times
// (the simulator asks t_0, t_1, ... in order), clamped to the ends.
class CycleCursor {
 public:
  explicit CycleCursor(const Cycle& c) : c_(c) {}
  // Sets the segment for t; then speed() and grade() read it.
  void seek(double t) {
    const std::size_t n = c_.time_s.size();
    bool moved = inv_ == 0.0;
    while (j_ + 2 < n && c_.time_s[j_ + 1] <= t) {
      ++j_;
      moved = true;
    }
    const double t0 = c_.time_s[j_], t1 = c_.time_s[j_ + 1];
    if (moved) inv_ = 1.0 / (t1 - t0);  // one division per cycle segment, not per step
    f_ = t <= t0 ? 0.0 : (t >= t1 ? 1.0 : (t - t0) * inv_);
  }
  double speed() const { return (1.0 - f_) * c_.speed_mps[j_] + f_ * c_.speed_mps[j_ + 1]; }
  double grade() const { return (1.0 - f_) * c_.grade_rad[j_] + f_ * c_.grade_rad[j_ + 1]; }

 private:
  const Cycle& c_;
  std::size_t j_ = 0;
  double f_ = 0.0;
  double inv_ = 0.0;  // 1 / duration of segment j_ (0: not yet computed)
};

// The trace's columns, in the order of a TraceRow.
inline constexpr std::size_t kTraceColumns = 13;
inline std::array<std::vector<double>*, kTraceColumns> trace_columns(SimTrace& t) {
  return {&t.time_s,          &t.speed_ref_kmh,     &t.speed_kmh,         &t.motor_torque_Nm,
          &t.motor_speed_rpm, &t.regen_force_N,     &t.friction_force_N,  &t.regen_limit_Nm,
          &t.battery_power_W, &t.battery_current_A, &t.battery_voltage_V, &t.soc_pct,
          &t.battery_temperature_C};
}

inline void reserve_trace(SimTrace& t, std::size_t n) {
  for (auto* c : trace_columns(t)) c->reserve(n);
}

// One row of the trace, built in the branch that records it: the loop's
// variables never have their address taken (push_back's reference would pin
// them to memory).
using TraceRow = std::array<double, kTraceColumns>;

inline void record_trace(SimTrace& t, const TraceRow& row) {
  const auto columns = trace_columns(t);
  for (std::size_t i = 0; i < kTraceColumns; ++i) columns[i]->push_back(row[i]);
}



// The first step k (of n) whose start t0 + k dt is at or after t - snap: the
// step where a stop boundary at t takes effect. n if none.
inline std::size_t first_step_from(double t, double t0, double dt, double snap, std::size_t n) {
  const auto at = [&](std::size_t k) { return t0 + static_cast<double>(k) * dt >= t - snap; };
  const double guess = std::ceil((t - snap - t0) / dt);
  std::size_t k = guess <= 0.0 ? 0 : (guess >= static_cast<double>(n) ? n : static_cast<std::size_t>(guess));
  while (k > 0 && at(k - 1)) --k;  // the guess rounds either way: settle on the exact predicate
  while (k < n && !at(k)) ++k;
  return k;
}

// Where the stops of the reference begin and end, in steps: the loop checks
// one index per step instead of comparing times with every stop.
struct StopEvent {
  std::size_t step;
  std::size_t stop;
  bool begins;  // false: the stop ends (before this step's work)
};

inline std::vector<StopEvent> stop_events(const std::vector<StopRecord>& stops, double t0, double dt, std::size_t n) {
  const double snap = 1e-9 * dt;
  std::vector<StopEvent> ev;
  for (std::size_t i = 0; i < stops.size(); ++i) {
    const std::size_t k0 = first_step_from(stops[i].t_start_s, t0, dt, snap, n);
    const std::size_t k1 = first_step_from(stops[i].t_end_s, t0, dt, snap, n);
    if (k0 >= k1) continue;  // shorter than a step: no step falls in it
    ev.push_back({k0, i, true});
    if (k1 < n) ev.push_back({k1, i, false});  // else it lasts to the end of the run
  }
  // In step order as written: the stops come in time order and each begins
  // after the last one ended (a stop's first sample moves), and the step of a
  // time never decreases with it; an end and the next begin may share a
  // step, the end first.
  return ev;
}

// A stop's energies: the run's sums over its steps (the sums at its end
// minus those at its start), times dt.
inline void close_stop(StopRecord& s, const EvLedgerSums& at_start, const EvLedgerSums& now, double dt) {
  s.e_roll_J = (now.roll_W - at_start.roll_W) * dt;
  s.e_aero_J = (now.aero_W - at_start.aero_W) * dt;
  s.e_brake_friction_J = (now.friction_W - at_start.friction_W) * dt;
  s.e_brake_regen_wheel_J = (now.regen_wheel_W - at_start.regen_wheel_W) * dt;
  s.e_reg_J = (now.reg_W - at_start.reg_W) * dt;
}

// The blending step rejected its input at time t (s): a simulator bug, out
// of the loop's line.
[[noreturn]] [[gnu::cold]] inline void blend_rejected(double t) {
  throw std::runtime_error("cf_blend_step rejected its input at t = " + num(t) + " s");
}

// Interval hints of the run's table lookups (Axis::locate_near): the results
// do not depend on them, only the cost of finding the interval.
struct LookupHints {
  std::size_t torque_max = 0;
  Lut2::Hint drive_eff, gen_eff, regen_limit;
  std::size_t battery_soc = 0;
};

// The pack of a run and its temperature (SimOptions's thermal fields over
// the config's [battery] and [battery.thermal]).
struct RunPack {
  std::optional<BatteryPack> rebuilt;  // the fixed pack at another temperature than the config's
  const BatteryPack* fixed = nullptr;  // the pack of a run without the thermal model
  bool thermal = false;
  plant_pack_thermal kernel{};
  double temperature_start_C = 0;
};


// The run, compiled twice: without the thermal model (kThermal false) the
// loop is the fixed-temperature one, with nothing of the thermal path in it
// (bench_ev_simulate measures it); with it, the pack's temperature moves.
// `limit`: the 3-D table's limit (thermal), or the plane at the pack's
// fixed temperature; `pack`: the fixed pack, or the first temperature
// column's (whose limits and R_conn every column shares).
template <bool kThermal>
SimResult run_ev(const EvModel& model, const RegenLimit& limit, const Cycle& cycle, const SimOptions& opt,
                 const RunPack& rp, const BatteryPack& pack) {
  const EvConfig& cfg = model.config;
  const VehicleParams& veh = cfg.vehicle;
  const DrivetrainParams& dtr = cfg.drivetrain;
  const double dt = opt.dt_s.value_or(cfg.simulation.dt_s);
  if (!std::isfinite(dt) || !(dt > 0.0)) throw UserError("--dt", "dt = " + num(dt) + ": must be finite and > 0 s");
  if (cycle.size() < 2) throw UserError(cycle.name, "a cycle needs at least 2 samples");
  const double t0 = cycle.time_s.front();
  const double span = cycle.time_s.back() - t0;
  if (!(dt <= span)) throw UserError("--dt", "dt = " + num(dt) + " s: longer than the cycle (" + num(span) + " s)");
  const auto n = static_cast<std::size_t>(std::floor(span / dt + 1e-9));
  if (n > 100'000'000) throw UserError("--dt", "dt = " + num(dt) + " s: more than 1e8 steps over " + num(span) + " s");
  const double soc0 = opt.initial_soc.value_or(cfg.simulation.initial_soc);
  if (!(soc0 >= 0.0 && soc0 <= 1.0)) throw UserError("", "initial SOC " + num(soc0 * 100) + " %: must be in 0 .. 100 %");

  // Run constants, held in locals: the loop below stores only to locals, so
  // the compiler keeps these in registers instead of reloading the config.
  const double m_eq = equivalent_mass_kg(veh);
  const double inv_m_eq = 1.0 / m_eq;
  const double m_eq_over_dt = m_eq / dt;
  const double gear_ratio = dtr.gear_ratio, wheel_radius = veh.wheel_radius_m;  // motor_speed_rad_s's formula
  const RoadLoadCoeffs road_k = road_load_coeffs(veh);
  const DriverParams driver = cfg.driver;
  const double fpt_drive = drive_force_per_torque(veh, dtr);
  const auto& tmax_values = model.motor.drive_torque_max_Nm.values();
  const double g_mtr = *std::max_element(tmax_values.begin(), tmax_values.end());  // G_mtr: peak torque
  const double drive_full_N = g_mtr * fpt_drive;
  const double g_brk = cfg.driver.brake_gain_N;  // G_brk (SPEC A.3)
  const double drive_loss_max = model.motor.drive_loss_max_W;  // P_dis <= tau w + this
  // The pack: at one temperature, or warming with the thermal model (then
  // its parameters come from the data's columns at the step's temperature).
  constexpr bool thermal = kThermal;
  const plant_pack_columns columns = model.pack_columns.columns();
  // No discharge limit can bind below this inverter power: skip its lookups
  // (over every temperature column when the temperature moves).
  double p_limit_floor = discharge_power_floor_W(pack);
  if constexpr (thermal)
    p_limit_floor = plant_pack_discharge_power_floor_W(&columns, pack.connection_resistance_ohm, pack.voltage_min_V,
                                                       pack.discharge_current_max_A);
  const cf_blend_params bp = make_blend_params(cfg.brake, cfg.blending, veh, dtr, opt.braking,
                                               model.provenance.config_name);
  cf_blend_state bs;
  cf_blend_reset(&bs);

  SimResult r;
  r.cycle = cycle.name;
  r.braking = opt.braking;
  r.dt_s = dt;
  r.steps = n;
  r.duration_s = static_cast<double>(n) * dt;
  r.soc_start = soc0;
  r.stops = find_stops(cycle);
  const std::vector<StopEvent> events = stop_events(r.stops, t0, dt, n);
  std::size_t next_event = 0;
  std::size_t event_step = events.empty() ? n : events[0].step;
  EvLedgerSums sums, stop_start_sums;  // the run's, and the run's at the start of the present stop
  if (opt.trace) reserve_trace(r.trace, n);
  LookupHints hints;
  BatteryExtremes ext;
  const double i_charge_over = pack.charge_current_max_A * (1.0 + kBatteryLimitTolerance);
  const double v_over = pack.voltage_max_V * (1.0 + kBatteryLimitTolerance);
  BatteryThermalResult th;
  th.enabled = thermal;
  th.ambient_C = thermal ? rp.kernel.ambient_C : opt.ambient_C.value_or(cfg.battery.thermal.ambient_C);
  th.heat_capacity_J_per_K = thermal ? rp.kernel.heat_capacity_J_per_K : 0.0;
  double temp = rp.temperature_start_C;  // the pack's temperature, C
  double temp_max = temp;
  double chem_in_eta_W = 0.0;  // sum of eta_c V_oc I over the charging steps (eta_c moves with temperature)

  CycleCursor cur(cycle);
  cur.seek(t0);
  double v = cur.speed();
  double v_ref = v;
  double soc = soc0;
  DriverState ds;
  const double e_kin_start = 0.5 * m_eq * v * v;
  double err_sq = 0.0, err_max = 0.0;

  for (std::size_t k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    while (k == event_step) {  // a stop of the reference begins or ends here
      const StopEvent& e = events[next_event];
      StopRecord& s = r.stops[e.stop];
      if (e.begins) {
        s.speed_start_mps = v;
        s.e_kin_start_J = 0.5 * m_eq * v * v;
        stop_start_sums = sums;
      } else {
        close_stop(s, stop_start_sums, sums, dt);
      }
      ++next_event;
      event_step = next_event < events.size() ? events[next_event].step : n;
    }
    const double grade = cur.grade();  // segment of t (the cursor sits at t here)
    cur.seek(t0 + static_cast<double>(k + 1) * dt);
    const double v_ref_next = cur.speed();

    // Standing on the flat with the reference standing: the full step below
    // would give no error, no road load, no pedal (u = 0, the integral reset),
    // no force, no motor power and I = 0, so every sum and V and SOC stay
    // exactly as they are (adding +0). Only the driver's reset and the
    // blending's clock (its zero-order hold runs on) change. A traced run
    // takes the full step, and tests compare the two bit for bit.
    if (v == 0.0 && v_ref == 0.0 && v_ref_next == 0.0 && grade == 0.0 && !opt.trace && !thermal) {
      ds.integral_m = 0.0;
      const cf_blend_input idle{0.0, 0.0, 0.0, dt};
      cf_blend_output idle_out;
      if (cf_blend_step_inline(&bp, &bs, &idle, &idle_out) != CF_BLEND_OK) blend_rejected(t);
      continue;
    }
    const Slope slope = slope_of(grade);

    const double err = v_ref - v;
    err_sq += err * err;
    err_max = std::max(err_max, std::fabs(err));

    // 1-2. Feed-forward of the reference and the driver.
    const RoadLoad rl_ref = road_load(road_k, v_ref, slope);
    const double f_ff = plant_feed_forward_N(m_eq_over_dt, v_ref, v_ref_next, rl_ref);
    const DriverOutput drv = driver_step(driver, ds, {v_ref, v_ref_next, v, f_ff, drive_full_N, g_brk, dt});
    ds = drv.next;

    // 3. Motor torque or brakes.
    const double w = plant_motor_speed_rad_s(v, gear_ratio, wheel_radius);
    PackState ps;
    if constexpr (thermal) ps = plant_pack_state_at(&columns, temp, soc);
    double tau_drive = 0.0;
    if (drv.accelerator > 0.0) {
      tau_drive = std::min(g_mtr * drv.accelerator, drive_torque_max(model.motor, w, hints.torque_max));
      if (tau_drive * w + drive_loss_max > p_limit_floor) {  // the battery might limit: check
        double p_lim;
        if constexpr (thermal) p_lim = discharge_power_limit_W(pack, ps.voc_V, ps.r_dis_ohm);
        else p_lim = discharge_power_limit_W(pack, soc);
        const double p = drive_electrical_power(model.motor, tau_drive, w, hints.drive_eff);
        if (p > p_lim) tau_drive *= p_lim / p;
      }
    }
    double tau_limit = 0.0;
    cf_blend_input bin{drv.brake_pedal, g_brk * drv.brake_pedal, 0.0, dt};
    if (drv.brake_pedal > 0.0) {
      if constexpr (thermal) tau_limit = limit.at(soc, w, temp, hints.regen_limit);
      else tau_limit = limit.at(soc, w, hints.regen_limit);
      bin.regen_torque_max_Nm = tau_limit;
    }
    cf_blend_output bout;
    if (cf_blend_step_inline(&bp, &bs, &bin, &bout) != CF_BLEND_OK) blend_rejected(t);

    // 4. Dynamics.
    const LongitudinalStep ls = longitudinal_step(m_eq, inv_m_eq, v, road_load(road_k, v, slope),
                                                  {tau_drive * fpt_drive, bout.friction_force_N, bout.regen_force_N, dt});

    // 5. Motor power at the mean speed, battery.
    EvStepQuantities q;
    q.speed_mean_mps = ls.speed_mean_mps;
    q.drive_N = ls.drive_N;
    q.friction_N = ls.friction_N;
    q.regen_N = ls.regen_N;
    q.roll_N = ls.road.roll_N;
    q.aero_N = ls.road.aero_N;
    q.grade_N = ls.road.grade_N;
    q.motor_speed_mean_rad_s = plant_motor_speed_rad_s(ls.speed_mean_mps, gear_ratio, wheel_radius);
    q.drive_torque_Nm = tau_drive * ls.moving_fraction;
    q.regen_torque_Nm = bout.regen_torque_Nm * ls.moving_fraction;
    q.p_dis_W = drive_electrical_power(model.motor, q.drive_torque_Nm, q.motor_speed_mean_rad_s, hints.drive_eff);
    q.p_reg_W = q.regen_torque_Nm > 0.0
                    ? gen_electrical_power(model.motor, q.regen_torque_Nm, q.motor_speed_mean_rad_s, hints.gen_eff)
                    : 0.0;
    const double p_bus = q.p_dis_W - q.p_reg_W;
    double temp_next = temp;
    if constexpr (thermal) {
      q.battery = plant_battery_step_at(ps.voc_V, p_bus < 0.0 ? ps.r_chg_ohm : ps.r_dis_ohm,
                                        pack.connection_resistance_ohm, ps.coulombic_eff, ps.capacity_Ah, soc, p_bus, dt);
      if (q.battery.current_A < 0.0) chem_in_eta_W += ps.coulombic_eff * q.battery.p_chemical_W;
      const plant_pack_thermal_step ts = plant_pack_thermal_step_at(&rp.kernel, temp, q.battery.loss_internal_W, dt);
      temp_next = ts.temperature_end_C;
      th.heat_out_J += ts.heat_out_J;
      if (ts.fan_on) th.fan_on_s += dt;
      if (ps.outside_data) th.outside_data_s += dt;
    } else {
      q.battery = battery_step(pack, soc, p_bus, dt, hints.battery_soc);
    }
    sums.add(q);
    const double i_charge = -q.battery.current_A;
    ext.charge_current_max_A = std::max(ext.charge_current_max_A, i_charge);
    ext.terminal_voltage_max_V = std::max(ext.terminal_voltage_max_V, q.battery.terminal_V);
    if (i_charge > i_charge_over) ext.over_charge_current_s += dt;
    if (q.battery.terminal_V > v_over) ext.over_voltage_s += dt;

    if (opt.trace)
      record_trace(r.trace, {t, v_ref * kKmh, v * kKmh, q.drive_torque_Nm - q.regen_torque_Nm,
                             w / config::kRpmToRadPerS, q.regen_N, q.friction_N, tau_limit, q.battery.p_terminal_W,
                             q.battery.current_A, q.battery.terminal_V, soc * 100.0, temp});

    v = ls.speed_end_mps;
    v_ref = v_ref_next;
    soc = q.battery.soc_end;
    if constexpr (thermal) {
      temp = temp_next;
      temp_max = std::max(temp_max, temp);
    }
  }
  // Every event falls inside the run; a stop whose last event is its begin
  // lasts to the end of the run.
  if (!events.empty() && events.back().begins) close_stop(r.stops[events.back().stop], stop_start_sums, sums, dt);
  // With the temperature moving, eta_c moved too: the ledger's one eta_c is
  // the charge-weighted mean, so that eta_c * sum(V_oc I) is the steps' sum.
  const double eta_c = thermal && sums.chem_in_W != 0.0 ? chem_in_eta_W / sums.chem_in_W : pack.coulombic_eff;
  r.ledger = sums.ledger(dt, pack.connection_resistance_ohm, eta_c);
  th.temperature_start_C = rp.temperature_start_C;
  th.temperature_end_C = temp;
  th.temperature_max_C = temp_max;
  th.heat_joule_J = sums.i2r_W * dt;
  th.heat_stored_J = th.heat_capacity_J_per_K * (temp - rp.temperature_start_C);
  r.thermal = th;
  r.ledger.e_kin_start_J = e_kin_start;
  r.ledger.e_kin_end_J = 0.5 * m_eq * v * v;
  r.distance_m = sums.distance_mps * dt;
  r.soc_end = soc;
  r.speed_error_rms_mps = std::sqrt(err_sq / static_cast<double>(n));
  r.speed_error_max_mps = err_max;
  for (const auto& s : r.stops) r.e_kin_stops_J += s.e_kin_start_J;
  r.battery = ext;
  return r;
}


// The thermal instantiation (ev_sim_thermal.cpp).
SimResult run_ev_thermal(const EvModel& model, const RegenLimit& limit, const Cycle& cycle, const SimOptions& opt,
                         const RunPack& rp, const BatteryPack& pack);

}  // namespace cf::ev_loop
