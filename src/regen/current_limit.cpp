#include "regen/current_limit.hpp"

#include "core/config.hpp"

#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <cmath>
#include <vector>
#include <stdexcept>

namespace cf {

double charge_power_at_current_limit(const RegenBatteryState& b) {
  const double i = b.current_max_A;
  const double v_b = b.voc_V + i * b.r_chg_ohm;
  return i * (v_b + i * b.r_conn_ohm);
}

namespace {
// Both methods start from the motor's limit; at standstill that is the answer.
bool start_at_motor_limit(CurrentLimit& out, double tmax, double w) {
  out.torque_Nm = tmax;
  out.binding = w <= 0.0 ? CurrentLimitBinding::kZeroSpeed : CurrentLimitBinding::kMotorTorque;
  return w <= 0.0;
}
}  // namespace

CurrentLimit current_limit_torque(const Motor& m, const RegenBatteryState& b, double w, double tol_Nm) {
  CurrentLimit out;
  const double tmax = gen_torque_max(m, w);
  if (start_at_motor_limit(out, tmax, w)) return out;
  const double target = charge_power_at_current_limit(b);
  auto f = [&](double tau) { return gen_electrical_power(m, tau, w) - target; };
  // Bracket: walk the loss map's torque breakpoints (P_e is linear in
  // between) up to tau_gen,max; stop at the first sign change.
  const Axis& taxis = m.gen_loss_W.y();
  std::vector<double> ends;
  for (double t : taxis.values())
    if (t > 0.0 && t < tmax) ends.push_back(t);
  ends.push_back(tmax);
  double a = 0.0, fa = f(0.0);
  int evals = 1;
  for (double bt : ends) {
    const double fb = f(bt);
    ++evals;
    if (fb >= 0.0) {
      out.torque_Nm = bt;
      if (fb > 0.0) {
        boost::uintmax_t iters = 200;
        auto tol = [tol_Nm](double lo, double hi) { return std::fabs(hi - lo) <= tol_Nm; };
        const auto r = boost::math::tools::toms748_solve(f, a, bt, fa, fb, tol, iters);
        evals += static_cast<int>(iters);
        out.torque_Nm = r.first;  // the lower end keeps the current at or below the limit
      }
      out.binding = CurrentLimitBinding::kChargeCurrent;
      out.iterations = evals;
      return out;
    }
    a = bt;
    fa = fb;
  }
  out.iterations = evals;
  return out;
}

CurrentLimit current_limit_torque_stepping(const Motor& m, const RegenBatteryState& b, double w, double step_Nm,
                                           double tol_Nm) {
  CurrentLimit out;
  const double tmax = gen_torque_max(m, w);
  if (start_at_motor_limit(out, tmax, w)) return out;
  const double target = charge_power_at_current_limit(b);
  int n = 0;
  for (double guess = step_Nm; guess <= tmax; guess += step_Nm) {
    ++n;
    const double eta = gen_efficiency(m, w, guess);  // derived from the loss map
    const double tau_calc = target / (w * eta);
    if (std::fabs(tau_calc - guess) < tol_Nm) {
      // The power balance's torque at the converged guess (closer to the
      // fixed point than the guess itself), capped by the motor.
      out.torque_Nm = std::min(tau_calc, tmax);
      out.binding = CurrentLimitBinding::kChargeCurrent;
      break;
    }
    if (n > 1000000) throw std::runtime_error("current-limit stepping did not terminate");
  }
  out.iterations = n;
  return out;
}

CurrentLimitTables current_limit_tables(const RegenProblem& pb) {
  CurrentLimitTables t;
  const std::size_t ns = pb.speed_rpm.size();
  auto row = [&](double soc, std::vector<double>& tau, std::vector<CurrentLimitBinding>& bind) {
    const RegenBatteryState b = regen_battery_state(pb.pack, soc, pb.soc_max_regen);
    for (std::size_t j = 0; j < ns; ++j) {
      const CurrentLimit c = current_limit_torque(pb.motor, b, pb.speed_rpm[j] * config::kRpmToRadPerS);
      tau.push_back(c.torque_Nm);
      bind.push_back(c.binding);
    }
  };
  for (std::size_t k = 0; k < pb.soc_pct.size(); ++k)
    row(pb.soc_pct[k] * config::kPctToFraction, t.torque_Nm, t.binding);
  row(pb.soc_nominal, t.nominal_torque_Nm, t.nominal_binding);
  return t;
}

}  // namespace cf
