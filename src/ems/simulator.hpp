// The scooter's backward simulator (SPEC B.2): the speed trace is followed
// exactly. make_ems_demand_profile turns a cycle into, per step of dt, the wheel
// power and what the traction drive draws from (or can return to) the DC bus;
// that part does not depend on the strategy and is computed once per run.
// simulate_ems() then runs a strategy over the profile: generator command ->
// generator dynamics -> bus balance P_m = P_re + P_ba (eq 13) -> battery
// (Rint, eq 11) -> SOC (eq 12). The equations are the plant kernels'
// (plant/plant_scooter.h for the demand and plant_scooter_profile.h its loop,
// plant/plant_scooter_bus.h for the bus, its unmet / regen-cut / curtailed
// accounting and the ledger), the ones calforge-rt's scooter mode calls.
//
// Step k covers [t_k, t_k + dt]: mean speed V = (v_k + v_k+1)/2, acceleration
// (v_k+1 - v_k)/dt, so the inertial work is exactly the kinetic-energy change
// and the distance is the trapezoid rule.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "core/cycle.hpp"
#include "ems/scooter_config.hpp"
#include "ems/fuzzy_state.hpp"
#include "ems/strategies.hpp"
#include "plant_scooter_bus.h"
#include "plant_scooter_report.h"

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

// `cycle` is resampled at dt (the samples of resampled(), without the copy)
// and run through the one profile loop (plant_scooter_profile.h). Throws
// UserError if the motor cannot follow the trace: a speed beyond the motor's
// top speed ("--cycle"), or (unless cap_envelope) a torque beyond its
// envelope (where = `where`, e.g. "--grade-pct"; names time, speed, grade,
// needed and available torque); a too-fast sample anywhere comes first. With cap_envelope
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

// The run's energy account, J (plant_scooter_report.h, calforge-rt's too).
using EmsEnergyAccount = plant_scooter_energy;

// A run's result: plant_scooter_report (what the run did, SI, SOC as a
// fraction; the fields both simulators report) with the names of the
// strategy and the cycle.
struct EmsResult : plant_scooter_report {
  std::string strategy, cycle;
  EmsResult() : plant_scooter_report{} {
    repeat = 1;
    dt_s = 1;
  }
};

namespace detail {
// A strategy behind a function pointer: how simulate_ems_with runs the
// strategies the loop is not compiled for (the DP's replay, ECMS, tests).
struct StrategyRef {
  void* obj;
  GensetCommand (*call)(void* obj, const StrategyInput& in);
  GensetCommand operator()(const StrategyInput& in) const { return call(obj, in); }
};
// The simulator loop (ems/simulator.cpp) over the plant kernels'
// plant_scooter_run, compiled there for the strategies of ems/strategies.hpp
// (the benchmarked ones and the tuner's) and for StrategyRef.
template <class S>
EmsResult run_ems(const ScooterModel& m, const EmsDemandProfile& prof, S& strategy, double soc0, EmsTrace* trace,
                  bool ideal_generator);
template <class S>
inline constexpr bool kCompiledStrategy =
    std::is_same_v<S, ElectricStrategy> || std::is_same_v<S, ThermostatStrategy> ||
    std::is_same_v<S, FollowerStrategy> || std::is_same_v<S, FuzzyStrategy> ||
    std::is_same_v<S, FuzzyStateStrategy>;
}  // namespace detail

// A strategy object as in ems/strategies.hpp (reset before calling).
// ideal_generator: the generator's output is its command clamped into
// [power_min, power_max] from the first step on (no lag, rate limit or start
// ramp; the DP's generator), instead of genset_step().
template <class Strategy>
EmsResult simulate_ems_with(const ScooterModel& m, const EmsDemandProfile& prof, Strategy& strategy, double soc0,
                            EmsTrace* trace = nullptr, bool ideal_generator = false) {
  if constexpr (detail::kCompiledStrategy<Strategy>) {
    return detail::run_ems(m, prof, strategy, soc0, trace, ideal_generator);
  } else {
    detail::StrategyRef ref{const_cast<void*>(static_cast<const void*>(&strategy)),
                            [](void* o, const StrategyInput& in) { return (*static_cast<Strategy*>(o))(in); }};
    return detail::run_ems(m, prof, ref, soc0, trace, ideal_generator);
  }
}

// Builds the named strategy from the model and runs it.
EmsResult simulate_ems(const ScooterModel& m, const EmsDemandProfile& prof, StrategyKind kind, double soc0,
                   EmsTrace* trace = nullptr);

// Throws UserError (where "--soc0-pct") unless soc0 lies in the battery's SOC range.
void check_soc0(const ScooterModel& m, double soc0);

namespace detail {
// The battery's power limits over a step from `soc` (plant_scooter_limits:
// one formula for the simulator, DP and ECMS, so their SOC trajectories agree
// bit for bit). cap_per_dt = 3600 Q / dt (A), half_inv_r = 1 / (2 R).
using BatteryLimits = plant_scooter_battery_limits;
inline BatteryLimits battery_limits(const ScooterBattery& b, double soc, double voc, double cap_per_dt,
                                    double half_inv_r) {
  const plant_scooter_battery k = battery_kernel(b);
  return plant_scooter_limits(&k, soc, voc, cap_per_dt, half_inv_r);
}

// The Rint current (A, > 0 discharge) for terminal power p_W (W) inside the
// limits (plant_scooter_rint_current). One formula for the simulator, DP and
// ECMS. half_inv_r is no longer needed (the solve divides by V + sqrt D).
inline double rint_current(double voc, double r_ohm, double /*half_inv_r*/, double p_W) {
  return plant_scooter_rint_current(voc, r_ohm, p_W);
}
}  // namespace detail

}  // namespace cf
