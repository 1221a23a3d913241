// The scooter's backward simulator (SPEC B.2): the speed trace is followed
// exactly. make_ems_demand_profile turns a cycle into, per step of dt, the wheel
// power and what the traction drive draws from (or can return to) the DC bus;
// that part does not depend on the strategy and is computed once per run.
// simulate_ems() then runs a strategy over the profile: generator command ->
// generator dynamics -> bus balance P_m = P_re + P_ba (eq 13) -> battery
// (Rint, eq 11) -> SOC (eq 12).
//
// Step k covers [t_k, t_k + dt]: mean speed V = (v_k + v_k+1)/2, acceleration
// (v_k+1 - v_k)/dt, so the inertial work is exactly the kinetic-energy change
// and the distance is the trapezoid rule.
//
// Nothing is clipped silently. What the bus cannot satisfy is counted:
//   - demand above what battery and generator can give: unmet energy and steps;
//   - regeneration the battery cannot take (charge-current limit, SOC max):
//     cut, the mechanical brakes take it (regen_cut energy);
//   - generator output the bus cannot take even with regeneration cut (the
//     generator lags its command): curtailed energy and steps (fuel is burned).
// When the charge limit cuts regeneration, the motor's operating point is
// scaled at the efficiency of the full regeneration point (documented
// approximation; the energy accounting stays exact).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/cycle.hpp"
#include "ems/scooter_config.hpp"
#include "ems/strategies.hpp"

namespace cf {

struct EmsDemandStep {
  double speed_mps = 0;    // mean over the step
  double wheel_W = 0;      // wheel power, > 0 traction, < 0 braking
  double motor_W = 0;      // electrical: > 0 drawn for traction, < 0 regeneration available (after limits)
  double regen_mech_W = 0; // mechanical power into the motor for that full regeneration (>= 0)
  double shaft_brake_W = 0;         // braking power at the motor shaft, after the transmission (>= 0)
  double transmission_loss_W = 0;   // >= 0
  double motor_drive_loss_W = 0;    // >= 0, when driving
  double envelope_shortfall_W = 0;  // wheel power the motor's envelope could not give (>= 0; capped profiles only)
};

struct EmsDemandProfile {
  std::string cycle;      // name, e.g. "ece15"
  int repeat = 1;
  double grade_pct = 0;
  double dt_s = 1;
  double t0_s = 0;
  std::vector<EmsDemandStep> steps;
  // Closed-form parts of the wheel work (J), for the energy balance.
  double distance_m = 0;
  double kinetic_J = 0;  // 1/2 m (v_end^2 - v_0^2)
  double grade_J = 0;    // sum of m g sin(alpha) V dt
  double rolling_J = 0;  // sum of A cos(alpha) V dt (moving steps)
  double aero_J = 0;     // sum of B V_kmh^2 V dt
  // Steps where the trace needs more torque than the motor's envelope (a
  // profile built with cap_envelope): the motor gives its envelope torque and
  // the missing wheel work is counted here (the trace is still followed, so
  // the wheel-work closed forms above include it).
  int envelope_capped_steps = 0;
  double envelope_shortfall_J = 0;       // sum of envelope_shortfall_W dt
  double envelope_torque_excess_max = 0; // largest (needed / envelope - 1) of those steps
  double envelope_worst_time_s = 0;      // start time of that step
  double duration_s() const { return dt_s * static_cast<double>(steps.size()); }
};

// `cycle` is resampled at dt. Throws UserError (where = `where`, e.g.
// "--grade-pct") if the motor cannot follow the trace: a speed beyond the
// motor's top speed, or (unless cap_envelope) a torque beyond its envelope
// (names time, speed, grade, needed and available torque). With cap_envelope
// such steps run at the envelope torque, flagged: their count, the wheel work
// not delivered and the worst step are in the profile (and every result),
// and the energy account carries the shortfall as a source beside the unmet
// bus energy, so the balance still closes.
EmsDemandProfile make_ems_demand_profile(const ScooterModel& m, const Cycle& cycle, double dt_s, int repeat,
                                  double grade_pct, const std::string& where, bool cap_envelope = false);

// Per-step record (optional). Times are step ends.
struct EmsTrace {
  std::vector<double> time_s, speed_kmh, wheel_power_W, motor_power_W, genset_power_W, genset_on, battery_power_W,
      battery_current_A, battery_voltage_V, soc_pct, fuel_rate_g_per_s, fuel_g, unmet_power_W, brake_power_W,
      curtailed_power_W;
  void reserve(std::size_t n);
};

struct EmsEnergyAccount {  // J over the run
  double wheel_traction_J = 0, wheel_braking_J = 0;  // positive / negative wheel work (magnitudes)
  double transmission_loss_J = 0, motor_loss_J = 0, brake_J = 0;  // brake: mechanical brakes at the shaft
  double motor_drive_J = 0, motor_regen_J = 0;  // electrical into / out of the drive (regen as used)
  double regen_cut_J = 0;                       // regeneration cut by the battery's charge limit
  double battery_chemical_J = 0;                // sum V_oc I dt (net out)
  double battery_terminal_J = 0;                // sum V I dt
  double battery_loss_J = 0;                    // sum I^2 R dt
  double genset_electrical_J = 0;               // delivered to the bus
  double genset_curtailed_J = 0;
  double genset_shaft_J = 0;                    // engine output along the line
  double unmet_J = 0;
  double envelope_shortfall_J = 0;              // wheel work beyond the motor's envelope (capped profiles)
};

struct EmsResult {
  std::string strategy, cycle;
  int repeat = 1;
  double grade_pct = 0, dt_s = 1, duration_s = 0, distance_m = 0;
  double fuel_g = 0, fuel_start_g = 0, fuel_soc_corrected_g = 0;
  double soc_start = 0, soc_end = 0, soc_mean = 0, soc_std = 0, soc_min = 0, soc_max = 0;
  double battery_current_min_A = 0, battery_current_max_A = 0, battery_current_rms_A = 0;
  double battery_power_max_W = 0;
  double genset_power_std_W = 0, genset_power_rate_mean_W_per_s = 0, genset_on_time_s = 0;
  int genset_starts = 0;
  double bsfc_mean_g_per_kWh = 0;  // running fuel / shaft energy (0 if it never ran)
  int unmet_steps = 0, curtailed_steps = 0, regen_cut_steps = 0;
  int envelope_capped_steps = 0;  // the profile's steps at the motor's envelope (the shortfall: energy.envelope_shortfall_J)
  double time_outside_window_s = 0;  // SOC outside [soc_low, soc_high] at a step end
  EmsEnergyAccount energy;
};

// A strategy object as in ems/strategies.hpp (reset before calling).
// ideal_generator: the generator's output is its command clamped into
// [power_min, power_max] from the first step on (no lag, rate limit or start
// ramp; the DP's generator), instead of genset_step().
template <class Strategy>
EmsResult simulate_ems_with(const ScooterModel& m, const EmsDemandProfile& prof, Strategy& strategy, double soc0,
                        EmsTrace* trace = nullptr, bool ideal_generator = false);

// Builds the named strategy from the model and runs it.
EmsResult simulate_ems(const ScooterModel& m, const EmsDemandProfile& prof, StrategyKind kind, double soc0,
                   EmsTrace* trace = nullptr);

// Throws UserError (where "--soc0-pct") unless soc0 lies in the battery's SOC range.
void check_soc0(const ScooterModel& m, double soc0);

// ---------------------------------------------------------------------------

namespace detail {
// Mean and population standard deviation from sums shifted by a reference
// value (the first sample), which keeps the cancellation small: no division
// per sample in the hot loop.
struct ShiftedMoments {
  double ref = 0, n = 0, s1 = 0, s2 = 0;
  bool has_ref = false;
  void add(double x) {
    if (!has_ref) {
      ref = x;
      has_ref = true;
    }
    const double d = x - ref;
    n += 1;
    s1 += d;
    s2 += d * d;
  }
  double mean() const { return n > 0 ? ref + s1 / n : 0.0; }
  double std_pop() const {
    if (n <= 0) return 0.0;
    const double m = s1 / n, v = s2 / n - m * m;
    return v > 0 ? std::sqrt(v) : 0.0;
  }
};

// The battery's power limits over a step from `soc` (as
// battery_*_power_max_W, inlined; one formula for the simulator, DP and ECMS
// so their SOC trajectories agree bit for bit). cap_per_dt = 3600 Q / dt (A),
// half_inv_r = 1 / (2 R).
struct BatteryLimits {
  double discharge_W = 0, charge_W = 0;  // magnitudes, >= 0
};
inline BatteryLimits battery_limits(const ScooterBattery& b, double soc, double voc, double cap_per_dt,
                                    double half_inv_r) {
  double i_dis = (soc - b.soc_min) * cap_per_dt;
  i_dis = i_dis < 0 ? 0 : (i_dis > b.discharge_current_max_A ? b.discharge_current_max_A : i_dis);
  BatteryLimits l;
  l.discharge_W = i_dis >= voc * half_inv_r ? voc * voc / (4.0 * b.r_ohm) : voc * i_dis - b.r_ohm * i_dis * i_dis;
  double i_chg = (b.soc_max - soc) * cap_per_dt;
  i_chg = i_chg < 0 ? 0 : (i_chg > b.charge_current_max_A ? b.charge_current_max_A : i_chg);
  l.charge_W = voc * i_chg + b.r_ohm * i_chg * i_chg;
  return l;
}

// The Rint current (A, > 0 discharge) for terminal power p_W (W), as
// rint_solve() but inlined and without its division: I = (V_oc - sqrt(V_oc^2
// - 4 R P)) / (2 R), and the Rint maximum-power current V_oc / (2 R) when P
// exceeds V_oc^2 / 4R (callers keep P inside the limits, so that branch is a
// guard). One formula for the simulator, DP and ECMS.
inline double rint_current(double voc, double r_ohm, double half_inv_r, double p_W) {
  const double disc = voc * voc - 4.0 * r_ohm * p_W;
  return (voc - (disc > 0.0 ? std::sqrt(disc) : 0.0)) * half_inv_r;
}
}  // namespace detail

template <class Strategy>
EmsResult simulate_ems_with(const ScooterModel& m, const EmsDemandProfile& prof, Strategy& strategy, double soc0,
                        EmsTrace* trace, bool ideal_generator) {
  const ScooterBattery& b = m.battery;
  const Genset& g = m.genset;
  const double dt = prof.dt_s;
  const double lag = genset_lag_factor(g, dt);
  const double inv_cap = dt / b.capacity_As;
  const double cap_per_dt = b.capacity_As / dt;
  const double half_inv_r = 0.5 / b.r_ohm;
  const double lo = m.config.ems.soc_low, hi = m.config.ems.soc_high;

  EmsResult r;
  r.cycle = prof.cycle;
  r.repeat = prof.repeat;
  r.grade_pct = prof.grade_pct;
  r.dt_s = dt;
  r.duration_s = prof.duration_s();
  r.distance_m = prof.distance_m;
  r.soc_start = soc0;
  r.envelope_capped_steps = prof.envelope_capped_steps;
  EmsEnergyAccount& e = r.energy;
  detail::ShiftedMoments soc_stats, gen_stats;
  soc_stats.add(soc0);
  double soc = soc0, soc_min = soc0, soc_max = soc0;
  double i_min = 0, i_max = 0, i_sq = 0, rate_sum = 0, fuel_run = 0;
  std::size_t rate_n = 0;
  GensetState gen;
  if (trace) trace->reserve(prof.steps.size());

  for (std::size_t k = 0; k < prof.steps.size(); ++k) {
    const EmsDemandStep& d = prof.steps[k];
    const GensetCommand cmd = strategy(StrategyInput{soc, d.motor_W, gen});
    const GensetState next =
        ideal_generator ? (cmd.on ? GensetState{true, cmd.power_W < g.power_min_W
                                                          ? g.power_min_W
                                                          : (cmd.power_W > g.power_max_W ? g.power_max_W : cmd.power_W)}
                                  : GensetState{false, 0.0})
                        : genset_step(g, gen, cmd, dt, lag);
    if (next.on && !gen.on) {
      ++r.genset_starts;
      r.fuel_start_g += g.start_fuel_g;
    }
    if (next.on && gen.on) {
      rate_sum += std::fabs(next.power_W - gen.power_W);  // W per step; / dt after the loop
      ++rate_n;
    }
    gen = next;
    const double p_re = gen.power_W;
    const double p_drive = d.motor_W > 0 ? d.motor_W : 0.0;
    double regen = d.motor_W < 0 ? -d.motor_W : 0.0;
    double p_ba = p_drive - regen - p_re;
    double unmet = 0, curtailed = 0, cut = 0;
    const double voc = b.voc(soc);
    const detail::BatteryLimits lim = detail::battery_limits(b, soc, voc, cap_per_dt, half_inv_r);
    const double dis_max = lim.discharge_W, chg_max = lim.charge_W;
    if (p_ba > dis_max) {
      unmet = p_ba - dis_max;
      p_ba = dis_max;
      ++r.unmet_steps;
    } else if (p_ba < -chg_max) {
      double excess = -chg_max - p_ba;
      cut = excess < regen ? excess : regen;
      excess -= cut;
      if (cut > 0) ++r.regen_cut_steps;
      if (excess > 0) {
        curtailed = excess;
        ++r.curtailed_steps;
      }
      p_ba = -chg_max;
    }
    // Regeneration actually used, its mechanical share at the full point's efficiency.
    const double regen_used = regen - cut;
    const double mech_used = regen > 0 ? d.regen_mech_W * (regen_used / regen) : 0.0;
    const double i = detail::rint_current(voc, b.r_ohm, half_inv_r, p_ba);
    const double terminal_V = voc - b.r_ohm * i;
    const double fuel_rate = gen.on ? g.fuel_rate_g_per_s.clamped(p_re) : 0.0;
    fuel_run += fuel_rate * dt;
    soc -= i * inv_cap;
    // Rounding guard only: at a limit the current was chosen to land SOC exactly
    // on soc_min / soc_max; the division-free Rint form can overshoot by an ulp.
    soc = soc < b.soc_min ? b.soc_min : (soc > b.soc_max ? b.soc_max : soc);

    // Accounting: powers summed here (W x steps), scaled by dt once after the loop.
    e.wheel_traction_J += (d.wheel_W > 0 ? d.wheel_W : 0.0);
    e.wheel_braking_J += (d.wheel_W < 0 ? -d.wheel_W : 0.0);
    e.transmission_loss_J += d.transmission_loss_W;
    e.motor_loss_J += (d.motor_drive_loss_W + (mech_used - regen_used));
    e.brake_J += (d.shaft_brake_W - mech_used);
    e.motor_drive_J += p_drive;
    e.motor_regen_J += regen_used;
    e.regen_cut_J += cut;
    e.battery_chemical_J += voc * i;
    e.battery_terminal_J += terminal_V * i;
    e.battery_loss_J += i * i * b.r_ohm;
    e.genset_electrical_J += (p_re - curtailed);
    e.genset_curtailed_J += curtailed;
    e.genset_shaft_J += p_re / g.efficiency;
    e.unmet_J += unmet;

    soc_stats.add(soc);
    soc_min = soc < soc_min ? soc : soc_min;
    soc_max = soc > soc_max ? soc : soc_max;
    if (soc < lo || soc > hi) r.time_outside_window_s += dt;
    i_min = k == 0 || i < i_min ? i : i_min;
    i_max = k == 0 || i > i_max ? i : i_max;
    i_sq += i * i;
    if (p_ba > r.battery_power_max_W) r.battery_power_max_W = p_ba;
    if (gen.on) {
      gen_stats.add(p_re);
      r.genset_on_time_s += dt;
    }
    if (trace) {
      EmsTrace& t = *trace;
      t.time_s.push_back(prof.t0_s + static_cast<double>(k + 1) * dt);
      t.speed_kmh.push_back(d.speed_mps * 3.6);
      t.wheel_power_W.push_back(d.wheel_W);
      t.motor_power_W.push_back(p_drive - regen_used - unmet);
      t.genset_power_W.push_back(p_re);
      t.curtailed_power_W.push_back(curtailed);
      t.genset_on.push_back(gen.on ? 1.0 : 0.0);
      t.battery_power_W.push_back(p_ba);
      t.battery_current_A.push_back(i);
      t.battery_voltage_V.push_back(terminal_V);
      t.soc_pct.push_back(100.0 * soc);
      t.fuel_rate_g_per_s.push_back(fuel_rate);
      t.fuel_g.push_back(fuel_run + r.fuel_start_g);
      t.unmet_power_W.push_back(unmet);
      t.brake_power_W.push_back(d.shaft_brake_W - mech_used);
    }
  }
  const double n = static_cast<double>(prof.steps.size());
  r.soc_end = soc;
  r.soc_mean = soc_stats.mean();
  r.soc_std = soc_stats.std_pop();
  r.soc_min = soc_min;
  r.soc_max = soc_max;
  r.battery_current_min_A = i_min;
  r.battery_current_max_A = i_max;
  r.battery_current_rms_A = n > 0 ? std::sqrt(i_sq / n) : 0.0;
  r.genset_power_std_W = gen_stats.std_pop();
  r.genset_power_rate_mean_W_per_s = rate_n ? rate_sum / dt / static_cast<double>(rate_n) : 0.0;
  for (double EmsEnergyAccount::*f :
       {&EmsEnergyAccount::wheel_traction_J, &EmsEnergyAccount::wheel_braking_J, &EmsEnergyAccount::transmission_loss_J,
        &EmsEnergyAccount::motor_loss_J, &EmsEnergyAccount::brake_J, &EmsEnergyAccount::motor_drive_J,
        &EmsEnergyAccount::motor_regen_J, &EmsEnergyAccount::regen_cut_J, &EmsEnergyAccount::battery_chemical_J,
        &EmsEnergyAccount::battery_terminal_J, &EmsEnergyAccount::battery_loss_J, &EmsEnergyAccount::genset_electrical_J,
        &EmsEnergyAccount::genset_curtailed_J, &EmsEnergyAccount::genset_shaft_J, &EmsEnergyAccount::unmet_J})
    e.*f *= dt;
  e.envelope_shortfall_J = prof.envelope_shortfall_J;
  r.fuel_g = fuel_run + r.fuel_start_g;
  r.bsfc_mean_g_per_kWh = e.genset_shaft_J > 0 ? fuel_run / (e.genset_shaft_J / 3.6e6) : 0.0;
  r.fuel_soc_corrected_g = r.fuel_g + battery_energy_between_J(b, soc0, soc) * g.best_fuel_per_elec_g_per_J;
  return r;
}

}  // namespace cf
