#include "ems/simulator.hpp"

#include "core/format.hpp"
#include "ems/dp.hpp"
#include "ems/ecms.hpp"

namespace cf {

void EmsTrace::reserve(std::size_t n) {
  for (auto* v : {&time_s, &speed_kmh, &wheel_power_W, &motor_power_W, &genset_power_W, &genset_on, &battery_power_W,
                  &battery_current_A, &battery_voltage_V, &soc_pct, &fuel_rate_g_per_s, &fuel_g, &unmet_power_W,
                  &brake_power_W, &curtailed_power_W})
    v->reserve(n);
}

EmsDemandProfile make_ems_demand_profile(const ScooterModel& m, const Cycle& cycle_in, double dt, int repeat, double grade_pct,
                                  const std::string& where, bool cap_envelope) {
  if (!(dt > 0) || !std::isfinite(dt)) throw UserError("--dt", "dt = " + num(dt) + " s: must be finite and > 0");
  const Cycle c = resampled(cycle_in, dt);
  const ScooterVehicleParams& v = m.config.vehicle;
  const ScooterDrivetrain& dr = m.drivetrain;
  const ScooterMotor& mo = m.motor;
  EmsDemandProfile p;
  p.cycle = cycle_in.name;
  p.repeat = repeat;
  p.grade_pct = grade_pct;
  p.dt_s = dt;
  p.t0_s = c.time_s.empty() ? 0.0 : c.time_s.front();
  const std::size_t n = c.size() < 2 ? 0 : c.size() - 1;
  p.steps.reserve(n);
  const double vmax = road_speed_mps(dr, mo.speed_max_rad_s);
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c.speed_mps[k] > vmax * (1 + 1e-12))
      throw UserError("--cycle", "cycle " + cycle_in.name + " at t = " + num(c.time_s[k]) + " s: " +
                                 num(c.speed_mps[k] * 3.6, 4) + " km/h is beyond the scooter's top speed " +
                                 num(vmax * 3.6, 4) + " km/h (motor " + num(mo.speed_max_rad_s / config::kRpmToRadPerS) +
                                 " rpm)");
  const double r_w = dr.wheel_radius_m, G = dr.ratio, eta_t = dr.efficiency;
  const double A = road_load_A_N(v), B = road_load_B_N_per_kmh2(v);
  for (std::size_t k = 0; k < n; ++k) {
    const double v0 = c.speed_mps[k], v1 = c.speed_mps[k + 1];
    const double V = 0.5 * (v0 + v1), a = (v1 - v0) / dt;
    const double alpha = 0.5 * (c.grade_rad[k] + c.grade_rad[k + 1]);
    const double F = wheel_force_N(v, V, a, alpha);
    EmsDemandStep s;
    s.speed_mps = V;
    s.wheel_W = F * V;
    p.distance_m += V * dt;
    p.grade_J += v.mass_kg * v.gravity_mps2 * std::sin(alpha) * V * dt;
    if (V > 0) {
      const double vk = V * 3.6;
      p.rolling_J += A * std::cos(alpha) * V * dt;
      p.aero_J += B * vk * vk * V * dt;
    }
    const double w = motor_speed_rad_s(dr, V);
    if (s.wheel_W > 0) {
      double tau = F * r_w / (G * eta_t);  // motor torque, N*m
      const double tau_max = envelope_torque_Nm(mo, w);
      if (tau > tau_max * (1 + 1e-9)) {
        if (!cap_envelope)
          throw UserError(where, "the motor cannot follow cycle " + cycle_in.name + " at grade " + num(std::tan(alpha) * 100) +
                                     " %: at t = " + num(c.time_s[k]) + " .. " + num(c.time_s[k + 1]) + " s (" +
                                     num(V * 3.6, 4) + " km/h, " + num(w / config::kRpmToRadPerS, 5) + " rpm) it needs " +
                                     num(tau, 4) + " N*m, its envelope gives " + num(tau_max, 4) + " N*m");
        // Capped: the envelope torque; the wheel gets tau_max w eta_t, the rest is the shortfall.
        const double excess = tau / tau_max - 1;
        if (excess > p.envelope_torque_excess_max) {
          p.envelope_torque_excess_max = excess;
          p.envelope_worst_time_s = c.time_s[k];
        }
        tau = tau_max;
        s.envelope_shortfall_W = s.wheel_W - tau * w * eta_t;
        p.envelope_shortfall_J += s.envelope_shortfall_W * dt;
        ++p.envelope_capped_steps;
      }
      const double shaft = tau * w;
      s.transmission_loss_W = shaft - (s.wheel_W - s.envelope_shortfall_W);
      s.motor_W = drive_electrical_power_W(mo, tau, w);
      s.motor_drive_loss_W = s.motor_W - shaft;
    } else if (s.wheel_W < 0) {
      const double tau_brake = -F * r_w * eta_t / G;  // braking torque at the motor shaft, N*m
      s.shaft_brake_W = tau_brake * w;
      s.transmission_loss_W = -s.wheel_W - s.shaft_brake_W;
      if (mo.regen && w > 0) {
        const double tau_gen = std::min(tau_brake, envelope_torque_Nm(mo, w));
        const double eta = mo.map.gen_efficiency.clamped(w, tau_gen);
        if (eta > 0) {  // where 2 - 1/eta <= 0 the mirrored map says regeneration would cost power: brakes only
          s.regen_mech_W = tau_gen * w;
          s.motor_W = -s.regen_mech_W * eta;
        }
      }
    }
    p.steps.push_back(s);
  }
  if (n > 0) p.kinetic_J = 0.5 * v.mass_kg * (c.speed_mps.back() * c.speed_mps.back() - c.speed_mps[0] * c.speed_mps[0]);
  return p;
}

void check_soc0(const ScooterModel& m, double soc0) {
  if (!(soc0 >= 0.0 && soc0 <= 1.0))
    throw UserError("--soc0-pct", num(soc0 * 100) + ": must be in [0, 100] %");
  if (soc0 < m.battery.soc_min || soc0 > m.battery.soc_max)
    throw UserError("--soc0-pct", num(soc0 * 100) + ": outside the battery's SOC range " + num(m.battery.soc_min * 100) +
                                      " .. " + num(m.battery.soc_max * 100) + " % (battery.soc_min_pct/soc_max_pct)");
}

EmsResult simulate_ems(const ScooterModel& m, const EmsDemandProfile& prof, StrategyKind kind, double soc0, EmsTrace* trace) {
  check_soc0(m, soc0);
  const EmsParams& ems = m.config.ems;
  EmsResult r;
  switch (kind) {
    case StrategyKind::electric: {
      ElectricStrategy s;
      r = simulate_ems_with(m, prof, s, soc0, trace);
      break;
    }
    case StrategyKind::thermostat: {
      ThermostatStrategy s{ems.soc_low, ems.soc_high, m.thermostat_power_W};
      s.reset(soc0);
      r = simulate_ems_with(m, prof, s, soc0, trace);
      break;
    }
    case StrategyKind::follower: {
      FollowerStrategy s{ems.soc_low, ems.soc_high, m.config.follower.correction_power_max_W, m.genset.power_min_W,
                         m.genset.power_max_W};
      r = simulate_ems_with(m, prof, s, soc0, trace);
      break;
    }
    case StrategyKind::fuzzy:
    case StrategyKind::tuned: {
      if (kind == StrategyKind::tuned && !m.tuned_fuzzy)
        throw UserError("--strategy", "tuned: no tuned fuzzy system is loaded (give --tables FILE, or run `calforge ems tune`)");
      FuzzyStrategy s{FuzzyMap(kind == StrategyKind::tuned ? *m.tuned_fuzzy : m.fuzzy), m.genset.power_min_W,
                      m.genset.power_max_W};
      r = simulate_ems_with(m, prof, s, soc0, trace);
      break;
    }
    case StrategyKind::ecms:
      r = run_ecms(m, prof, soc0, EcmsSettings{m.config.ecms.power_step_W, m.config.ecms.soc_tolerance,
                                               m.config.ecms.iterations_max, m.config.ecms.switch_horizon_s,
                                               m.config.ecms.soc_gain}, trace).run;
      break;
    case StrategyKind::dp: {
      DpResult d = solve_dp(m, prof, soc0, DpSettings{m.config.dp.soc_step, m.config.dp.power_step_W, m.dp_progress});
      if (trace) {  // the schedule replayed once more, recorded
        ScooterModel mi = m;
        mi.genset = ideal_genset(m.genset);
        std::size_t k = 0;
        auto replay = [&](const StrategyInput&) {
          const double p = d.genset_power_W[k++];
          return GensetCommand{p > 0, p};
        };
        simulate_ems_with(mi, prof, replay, soc0, trace, true);
      }
      r = d.run;
      break;
    }
  }
  r.strategy = strategy_name(kind);
  return r;
}

}  // namespace cf
