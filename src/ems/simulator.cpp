#include "ems/simulator.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "core/format.hpp"
#include "ems/dp.hpp"
#include "ems/ecms.hpp"
#include "plant_scooter_profile.h"

namespace cf {

namespace detail {
namespace {

void record(EmsTrace& t, const EmsDemandProfile& prof, std::size_t k, const plant_scooter_bus& bus, bool gen_on,
            const plant_scooter_ledger& l) {
  const EmsDemandStep& d = prof.steps[k];
  t.time_s.push_back(prof.t0_s + static_cast<double>(k + 1) * prof.dt_s);
  t.speed_kmh.push_back(d.speed_mps * 3.6);
  t.wheel_power_W.push_back(d.wheel_W);
  t.motor_power_W.push_back(bus.drive_W - bus.regen_used_W - bus.unmet_W);
  t.genset_power_W.push_back(bus.genset_W);
  t.curtailed_power_W.push_back(bus.curtailed_W);
  t.genset_on.push_back(gen_on ? 1.0 : 0.0);
  t.battery_power_W.push_back(bus.battery_W);
  t.battery_current_A.push_back(bus.current_A);
  t.battery_voltage_V.push_back(bus.terminal_V);
  t.soc_pct.push_back(100.0 * bus.soc);
  t.fuel_rate_g_per_s.push_back(bus.fuel_rate_g_per_s);
  t.fuel_g.push_back(l.fuel_run_g + l.fuel_start_g);
  t.unmet_power_W.push_back(bus.unmet_W);
  t.brake_power_W.push_back(d.shaft_brake_W - bus.regen_mech_used_W);
}

EmsResult finish(const ScooterModel& m, const EmsDemandProfile& prof, double soc0, plant_scooter_run& run) {
  EmsResult r;
  plant_scooter_report_finish(&r, &run.ledger, prof.dt_s, soc0, run.soc);
  r.cycle = prof.cycle;
  r.repeat = prof.repeat;
  r.grade_pct = prof.grade_pct;
  r.duration_s = prof.duration_s();
  r.distance_m = prof.distance_m;
  r.envelope_capped_steps = prof.envelope_capped_steps;
  r.energy.envelope_shortfall_J = prof.envelope_shortfall_J;
  r.fuel_soc_corrected_g =
      r.fuel_g + battery_energy_between_J(m.battery, soc0, run.soc) * m.genset.best_fuel_per_elec_g_per_J;
  return r;
}

}  // namespace

// The steps of a run (the strategy, the generator, the bus), out of line
// (PLANT_NOINLINE, plant_scooter_bus.h says why): the run is reached
// through a pointer, not kept as a local of the loop.
template <class S>
PLANT_NOINLINE void run_steps(const ScooterModel& m, const EmsDemandProfile& prof, S& strategy, EmsTrace* trace,
                              plant_scooter_run* run) {
  const std::size_t n = prof.steps.size();
  for (std::size_t k = 0; k < n; ++k) {
    const EmsDemandStep& d = prof.steps[k];
    const GensetCommand cmd =
        strategy(StrategyInput{run->soc, d.motor_W, GensetState{run->gen.on != 0, run->gen.power_W}});
    const plant_genset_state gen = plant_scooter_run_genset(run, cmd.on ? 1 : 0, cmd.power_W);
    const double voc = m.battery.voc(run->soc);
    const double fuel_rate = gen.on ? m.genset.fuel_rate_g_per_s.clamped(gen.power_W) : 0.0;
    const plant_scooter_demand dem{d.motor_W, d.regen_mech_W, d.shaft_brake_W, d.transmission_loss_W,
                                   d.motor_drive_loss_W};
    if (trace) {
      plant_scooter_bus bus;
      plant_scooter_run_bus(run, dem, d.wheel_W, voc, fuel_rate, &bus);
      record(*trace, prof, k, bus, gen.on != 0, run->ledger);
    } else {
      plant_scooter_run_bus(run, dem, d.wheel_W, voc, fuel_rate, nullptr);
    }
  }
}

template <class S>
EmsResult run_ems(const ScooterModel& m, const EmsDemandProfile& prof, S& strategy, double soc0, EmsTrace* trace,
                  bool ideal_generator) {
  const plant_genset g = genset_kernel(m.genset);
  const plant_scooter_battery b = battery_kernel(m.battery);
  plant_scooter_run run;
  plant_scooter_run_init(&run, &g, &b, prof.dt_s, m.config.ems.soc_low, m.config.ems.soc_high,
                         ideal_generator ? 1 : 0, soc0);
  if (trace) trace->reserve(prof.steps.size());
  run_steps(m, prof, strategy, trace, &run);
  return finish(m, prof, soc0, run);
}

#define CF_RUN_EMS(S)                                                                                           \
  template EmsResult run_ems<S>(const ScooterModel&, const EmsDemandProfile&, S&, double, EmsTrace*, bool);
CF_RUN_EMS(ElectricStrategy)
CF_RUN_EMS(ThermostatStrategy)
CF_RUN_EMS(FollowerStrategy)
CF_RUN_EMS(FuzzyStrategy)
CF_RUN_EMS(FuzzyStateStrategy)
CF_RUN_EMS(StrategyRef)
#undef CF_RUN_EMS

}  // namespace detail

void EmsTrace::reserve(std::size_t n) {
  for (auto* v : {&time_s, &speed_kmh, &wheel_power_W, &motor_power_W, &genset_power_W, &genset_on, &battery_power_W,
                  &battery_current_A, &battery_voltage_V, &soc_pct, &fuel_rate_g_per_s, &fuel_g, &unmet_power_W,
                  &brake_power_W, &curtailed_power_W})
    v->reserve(n);
}

EmsDemandProfile make_ems_demand_profile(const ScooterModel& m, const Cycle& cycle_in, double dt, int repeat, double grade_pct,
                                  const std::string& where, bool cap_envelope) {
  if (!(dt > 0) || !std::isfinite(dt)) throw UserError("--dt", "dt = " + num(dt) + " s: must be finite and > 0");
  const ScooterDrivetrain& dr = m.drivetrain;
  const ScooterMotor& mo = m.motor;
  EmsDemandProfile p;
  p.cycle = cycle_in.name;
  p.repeat = repeat;
  p.grade_pct = grade_pct;
  p.dt_s = dt;
  p.t0_s = cycle_in.time_s.empty() ? 0.0 : cycle_in.time_s.front();
  auto too_fast = [&](double t, double v, double vmax) {
    return UserError("--cycle", "cycle " + cycle_in.name + " at t = " + num(t) + " s: " + num(v * 3.6, 4) +
                                    " km/h is beyond the scooter's top speed " + num(vmax * 3.6, 4) + " km/h (motor " +
                                    num(mo.speed_max_rad_s / config::kRpmToRadPerS) + " rpm)");
  };
  if (cycle_in.size() < 2) {  // no step; a lone sample is still held to the top speed
    const double vmax = road_speed_mps(dr, mo.speed_max_rad_s);
    if (cycle_in.size() == 1 && cycle_in.speed_mps[0] > vmax * (1 + 1e-12))
      throw too_fast(cycle_in.time_s[0], cycle_in.speed_mps[0], vmax);
    return p;
  }
  // The trace resampled at dt without a copy (resampled()'s samples), through
  // the one profile loop (plant/plant_scooter_profile.h).
  const plant_cycle view{cycle_in.time_s.data(), cycle_in.speed_mps.data(), cycle_in.grade_rad.data(), cycle_in.size()};
  plant_resampler rs;
  init_resampler(rs, view, dt);
  const plant_scooter_body body = body_kernel(m.config.vehicle);
  const plant_scooter_drivetrain drive = drivetrain_kernel(dr);
  const plant_scooter_motor env = motor_kernel(mo);
  const plant_map drive_loss = mo.map.drive_loss_W.view(), gen_loss = mo.map.gen_loss_W.view();
  plant_scooter_losses losses{&drive_loss, &gen_loss, mo.ideal ? 1 : 0, mo.regen ? 1 : 0, 0, 0, 0};
  p.steps.reserve(rs.k_max);
  plant_scooter_profile_in in{};
  in.body = &body;
  in.drive = &drive;
  in.motor = &env;
  in.losses = &losses;
  in.cap_envelope = cap_envelope ? 1 : 0;
  // One grade in every sample (with_grade's): the loop's constant path, one
  // sin/cos for the run instead of two per step, the same doubles (the mean
  // of two equal angles is the angle).
  const auto& g = cycle_in.grade_rad;
  const auto bits = std::bit_cast<std::uint64_t>(g.front());  // bit for bit: -0 is not +0
  in.constant_grade =
      std::all_of(g.begin(), g.end(), [bits](double x) { return std::bit_cast<std::uint64_t>(x) == bits; }) ? 1 : 0;
  in.grade_rad = g.front();
  in.wheel_work_parts = 1;  // for the energy balance (EmsDemandProfile)
  in.ctx = &p.steps;
  in.step = [](void* ctx, std::size_t, const plant_scooter_profile_step* s) {
    const plant_scooter_demand& d = s->demand;
    static_cast<std::vector<EmsDemandStep>*>(ctx)->push_back(
        {s->need.speed_mps, s->need.wheel_W, d.motor_W, d.regen_mech_W, d.shaft_brake_W, d.transmission_loss_W,
         d.motor_drive_loss_W, s->envelope_shortfall_W});
    return 0;
  };
  plant_scooter_profile_totals tot;
  plant_scooter_profile_fault f;
  const int rc = plant_scooter_profile_run(&in, &rs, dt, &tot, &f);
  if (rc == PLANT_PROFILE_TOO_FAST) throw too_fast(f.t0_s, f.speed_mps, f.top_speed_mps);
  if (rc == PLANT_PROFILE_ENVELOPE)
    throw UserError(where, "the motor cannot follow cycle " + cycle_in.name + " at grade " + num(std::tan(f.alpha_rad) * 100) +
                               " %: at t = " + num(f.t0_s) + " .. " + num(f.t1_s) + " s (" + num(f.need.speed_mps * 3.6, 4) +
                               " km/h, " + num(f.need.motor_speed_rad_s / config::kRpmToRadPerS, 5) + " rpm) it needs " +
                               num(f.need.tau_Nm, 4) + " N*m, its envelope gives " + num(f.need.tau_max_Nm, 4) + " N*m");
  p.t0_s = tot.t0_s;
  p.distance_m = tot.distance_m;
  p.kinetic_J = tot.kinetic_J;
  p.grade_J = tot.grade_J;
  p.rolling_J = tot.rolling_J;
  p.aero_J = tot.aero_J;
  p.envelope_capped_steps = static_cast<int>(tot.envelope_capped_steps);
  p.envelope_shortfall_J = tot.envelope_shortfall_J;
  p.envelope_torque_excess_max = tot.envelope_torque_excess_max;
  p.envelope_worst_time_s = tot.envelope_worst_time_s;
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
    case StrategyKind::fuzzy_state:
    case StrategyKind::tuned_state: {
      if (kind == StrategyKind::tuned_state && !m.tuned_fuzzy_state)
        throw UserError("--strategy", "tuned_state: no tuned stateful system is loaded (give --tables FILE, or run "
                                      "`calforge ems tune`)");
      FuzzyStateStrategy s(kind == StrategyKind::tuned_state ? *m.tuned_fuzzy_state : m.fuzzy_state, prof.dt_s);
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
