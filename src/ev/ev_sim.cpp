#include "ev/ev_sim.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/format.hpp"
#include "models/driver.hpp"
#include "models/longitudinal.hpp"
#include "models/powertrain.hpp"

namespace cf {

namespace {

constexpr double kKmh = 3.6;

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

void reserve_trace(SimTrace& t, std::size_t n) {
  for (auto* v : {&t.time_s, &t.speed_ref_kmh, &t.speed_kmh, &t.motor_torque_Nm, &t.motor_speed_rpm,
                  &t.regen_force_N, &t.friction_force_N, &t.regen_limit_Nm, &t.battery_power_W,
                  &t.battery_current_A, &t.battery_voltage_V, &t.soc_pct})
    v->reserve(n);
}

}  // namespace

std::vector<StopRecord> find_stops(const Cycle& c) {
  std::vector<StopRecord> stops;
  for (std::size_t i = 1; i < c.size(); ++i) {
    if (!(c.speed_mps[i] == 0.0 && c.speed_mps[i - 1] > 0.0)) continue;
    std::size_t j = i - 1;
    while (j > 0 && c.speed_mps[j - 1] > c.speed_mps[j]) --j;
    StopRecord s;
    s.t_start_s = c.time_s[j];
    s.t_end_s = c.time_s[i];
    stops.push_back(s);
  }
  return stops;
}

double top_speed_mps(const EvModel& m) {
  return m.motor.speed_max_rad_s * m.config.vehicle.wheel_radius_m / m.config.drivetrain.gear_ratio;
}

void check_cycle_reachable(const EvModel& m, const Cycle& c, const std::string& where) {
  const double top = top_speed_mps(m);
  double vmax = 0.0;
  for (double v : c.speed_mps) vmax = std::max(vmax, v);
  if (vmax > top * (1.0 + 1e-9))
    throw UserError(where, "cycle " + c.name + " reaches " + num(vmax * kKmh, 5) + " km/h, above the " +
                               num(top * kKmh, 5) + " km/h that the motor's top speed (" +
                               num(m.motor.speed_max_rad_s / config::kRpmToRadPerS, 5) + " rpm) allows with gear_ratio " +
                               num(m.config.drivetrain.gear_ratio) + " and wheel_radius_m " +
                               num(m.config.vehicle.wheel_radius_m) + " (" + m.provenance.config_name + ")");
}

SimResult simulate_ev(const EvModel& model, const RegenLimit& limit, const Cycle& cycle, const SimOptions& opt) {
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

  const double m_eq = equivalent_mass_kg(veh);
  const double inv_m_eq = 1.0 / m_eq;
  const double m_eq_over_dt = m_eq / dt;
  const double fpt_drive = drive_force_per_torque(veh, dtr);
  const auto& tmax_values = model.motor.drive_torque_max_Nm.values();
  const double g_mtr = *std::max_element(tmax_values.begin(), tmax_values.end());  // G_mtr: peak torque
  const double drive_full_N = g_mtr * fpt_drive;
  const double g_brk = brake_pedal_gain_N(cfg.brake);
  const auto& eta_values = model.motor.drive_efficiency.values();
  const double eta_drive_min = *std::min_element(eta_values.begin(), eta_values.end());
  // No discharge limit can bind below this inverter power: skip its lookups.
  const double p_limit_floor = discharge_power_floor_W(model.pack);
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
  if (opt.trace) reserve_trace(r.trace, n);
  EnergyLedger& L = r.ledger;

  CycleCursor cur(cycle);
  cur.seek(t0);
  double v = cur.speed();
  double v_ref = v;
  double soc = soc0;
  DriverState ds;
  L.e_kin_start_J = 0.5 * m_eq * v * v;
  double err_sq = 0.0, err_max = 0.0;
  std::size_t stop_i = 0;
  bool in_stop = false;
  const double snap = 1e-9 * dt;

  for (std::size_t k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    const double grade = cur.grade();  // segment of t (the cursor sits at t here)
    cur.seek(t0 + static_cast<double>(k + 1) * dt);
    const double v_ref_next = cur.speed();

    const double err = v_ref - v;
    err_sq += err * err;
    err_max = std::max(err_max, std::fabs(err));

    // 1-2. Feed-forward of the reference and the driver.
    const RoadLoad rl_ref = road_load(veh, v_ref, grade);
    const double f_ff = m_eq_over_dt * (v_ref_next - v_ref) + rl_ref.roll_N + rl_ref.aero_N + rl_ref.grade_N;
    const DriverOutput drv = driver_step(cfg.driver, ds, {v_ref, v_ref_next, v, f_ff, drive_full_N, g_brk, dt});
    ds = drv.next;

    // 3. Motor torque or brakes.
    const double w = motor_speed_rad_s(veh, dtr, v);
    double tau_drive = 0.0;
    if (drv.accelerator > 0.0) {
      tau_drive = std::min(g_mtr * drv.accelerator, drive_torque_max(model.motor, w));
      if (tau_drive * w / eta_drive_min > p_limit_floor) {  // the battery might limit: check
        const double p_lim = discharge_power_limit_W(model.pack, soc);
        const double p = drive_electrical_power(model.motor, tau_drive, w);
        if (p > p_lim) tau_drive *= p_lim / p;
      }
    }
    double tau_limit = 0.0;
    cf_blend_input bin{drv.brake_pedal, g_brk * drv.brake_pedal, 0.0, dt};
    if (drv.brake_pedal > 0.0) bin.regen_torque_max_Nm = tau_limit = limit.at(soc, w);
    cf_blend_output bout;
    if (cf_blend_step(&bp, &bs, &bin, &bout) != CF_BLEND_OK)
      throw std::runtime_error("cf_blend_step rejected its input at t = " + num(t) + " s");

    // 4. Dynamics.
    const LongitudinalStep ls =
        longitudinal_step(veh, m_eq, inv_m_eq, v, {tau_drive * fpt_drive, bout.friction_force_N, bout.regen_force_N, grade, dt});

    // 5. Motor power at the mean speed, battery.
    EvStepQuantities q;
    q.dt_s = dt;
    q.speed_mean_mps = ls.speed_mean_mps;
    q.drive_N = ls.drive_N;
    q.friction_N = ls.friction_N;
    q.regen_N = ls.regen_N;
    q.roll_N = ls.road.roll_N;
    q.aero_N = ls.road.aero_N;
    q.grade_N = ls.road.grade_N;
    q.motor_speed_mean_rad_s = motor_speed_rad_s(veh, dtr, ls.speed_mean_mps);
    q.drive_torque_Nm = tau_drive * ls.moving_fraction;
    q.regen_torque_Nm = bout.regen_torque_Nm * ls.moving_fraction;
    q.p_dis_W = drive_electrical_power(model.motor, q.drive_torque_Nm, q.motor_speed_mean_rad_s);
    q.p_reg_W = q.regen_torque_Nm > 0.0 ? gen_electrical_power(model.motor, q.regen_torque_Nm, q.motor_speed_mean_rad_s)
                                        : 0.0;
    q.battery = battery_step(model.pack, soc, q.p_dis_W - q.p_reg_W, dt);
    L.add(q);
    r.distance_m += ls.distance_m;

    // Stops of the reference: [t_start, t_end).
    while (stop_i < r.stops.size() && t >= r.stops[stop_i].t_end_s - snap) {
      ++stop_i;
      in_stop = false;
    }
    if (stop_i < r.stops.size() && t >= r.stops[stop_i].t_start_s - snap) {
      StopRecord& s = r.stops[stop_i];
      if (!in_stop) {
        in_stop = true;
        s.speed_start_mps = v;
        s.e_kin_start_J = 0.5 * m_eq * v * v;
      }
      const double dx = ls.distance_m;
      s.e_roll_J += q.roll_N * dx;
      s.e_aero_J += q.aero_N * dx;
      s.e_brake_friction_J += q.friction_N * dx;
      s.e_brake_regen_wheel_J += q.regen_N * dx;
      s.e_reg_J += q.p_reg_W * dt;
    }

    if (opt.trace) {
      SimTrace& tr = r.trace;
      tr.time_s.push_back(t);
      tr.speed_ref_kmh.push_back(v_ref * kKmh);
      tr.speed_kmh.push_back(v * kKmh);
      tr.motor_torque_Nm.push_back(q.drive_torque_Nm - q.regen_torque_Nm);
      tr.motor_speed_rpm.push_back(w / config::kRpmToRadPerS);
      tr.regen_force_N.push_back(q.regen_N);
      tr.friction_force_N.push_back(q.friction_N);
      tr.regen_limit_Nm.push_back(tau_limit);
      tr.battery_power_W.push_back(q.battery.p_terminal_W);
      tr.battery_current_A.push_back(q.battery.current_A);
      tr.battery_voltage_V.push_back(q.battery.terminal_V);
      tr.soc_pct.push_back(soc * 100.0);
    }

    v = ls.speed_end_mps;
    v_ref = v_ref_next;
    soc = q.battery.soc_end;
  }
  L.e_kin_end_J = 0.5 * m_eq * v * v;
  r.soc_end = soc;
  r.speed_error_rms_mps = std::sqrt(err_sq / static_cast<double>(n));
  r.speed_error_max_mps = err_max;
  for (const auto& s : r.stops) r.e_kin_stops_J += s.e_kin_start_J;
  return r;
}

}  // namespace cf
