#include "ems/ecms.hpp"

#include <cmath>

#include "core/format.hpp"

namespace cf {

GensetCommand EcmsStrategy::operator()(const StrategyInput& in) {
  const ScooterBattery& b = *battery;
  const double voc = b.voc(in.soc);
  const detail::BatteryLimits l = detail::battery_limits(b, in.soc, voc, cap_per_dt, half_inv_r);
  // SOC feedback on s: more expensive battery energy below the window's middle.
  double x = (soc_mid - in.soc) / soc_half;
  x = x < -1 ? -1 : (x > 1 ? 1 : x);
  const double s_eff = s_g_per_J * (1.0 + soc_gain * x * x * x);
  double best = 0;
  std::size_t bc = power_W.size();
  for (std::size_t c = 0; c < power_W.size(); ++c) {
    double p_ba = in.p_motor_W - power_W[c];
    if (p_ba > l.discharge_W) continue;
    if (p_ba < -l.charge_W) p_ba = -l.charge_W;
    const double chem = voc * detail::rint_current(voc, b.r_ohm, half_inv_r, p_ba);  // W
    // Switching: a start costs its fuel; a stop implies a later start, so it is
    // charged the same (both spread over the amortisation horizon, g/s).
    const bool switches = (c > 0) != in.genset.on;
    const double cost = fuel_g_per_s[c] + s_eff * chem + (switches ? switch_g_per_s : 0.0);  // g/s
    if (bc == power_W.size() || cost < best) {
      best = cost;
      bc = c;
    }
  }
  if (bc == power_W.size()) bc = power_W.size() - 1;  // nothing admissible: all the generator has
  return {power_W[bc] > 0, power_W[bc]};
}

EcmsStrategy make_ecms_strategy(const ScooterModel& m, double dt_s, double s, const EcmsSettings& set) {
  if (!(set.power_step_W > 0) || !std::isfinite(set.power_step_W))
    throw UserError("ecms", "power_step_kW = " + num(set.power_step_W / 1000) + ": must be finite and > 0");
  const Genset& g = m.genset;
  EcmsStrategy e;
  e.battery = &m.battery;
  e.s_g_per_J = s;
  e.cap_per_dt = m.battery.capacity_As / dt_s;
  e.half_inv_r = 0.5 / m.battery.r_ohm;
  e.switch_g_per_s = g.start_fuel_g / std::max(dt_s, set.switch_horizon_s);
  e.soc_mid = 0.5 * (m.config.ems.soc_low + m.config.ems.soc_high);
  e.soc_half = 0.5 * (m.config.ems.soc_high - m.config.ems.soc_low);
  e.soc_gain = set.soc_gain;
  e.power_W.push_back(0.0);
  e.fuel_g_per_s.push_back(0.0);
  for (int k = 0;; ++k) {
    const double p = g.power_min_W + set.power_step_W * k;
    if (p > g.power_max_W * (1 + 1e-12)) break;
    e.power_W.push_back(std::min(p, g.power_max_W));
    e.fuel_g_per_s.push_back(g.fuel_rate_g_per_s.clamped(e.power_W.back()));
  }
  return e;
}

EcmsResult run_ecms(const ScooterModel& m, const EmsDemandProfile& prof, double soc0, const EcmsSettings& set,
                    EmsTrace* trace) {
  EcmsResult out;
  auto sim = [&](double s, EmsTrace* t) {
    EcmsStrategy e = make_ecms_strategy(m, prof.dt_s, s, set);
    ++out.iterations;
    return simulate_ems_with(m, prof, e, soc0, t);
  };
  const double s_best = m.genset.best_fuel_per_elec_g_per_J;  // a natural scale of s
  double s_lo = 0, s_hi = s_best;
  EmsResult r_hi = sim(s_hi, nullptr);
  while (r_hi.soc_end < soc0) {
    if (s_hi > 1e3 * s_best)
      throw UserError("ecms", "no equivalence factor up to " + num(s_hi) + " g/J sustains the charge on " +
                                  std::to_string(prof.repeat) + " x " + prof.cycle + " (SOC_end " +
                                  num(100 * r_hi.soc_end, 6) + " % < SOC0 " + num(100 * soc0) + " %)");
    s_lo = s_hi;
    s_hi *= 2;
    r_hi = sim(s_hi, nullptr);
  }
  while (r_hi.soc_end - soc0 > set.soc_tolerance && out.iterations < set.iterations_max) {
    const double mid = 0.5 * (s_lo + s_hi);
    if (mid <= s_lo || mid >= s_hi) break;  // the bracket is one ulp wide
    EmsResult r = sim(mid, nullptr);
    if (r.soc_end >= soc0) {
      s_hi = mid;
      r_hi = r;
    } else {
      s_lo = mid;
    }
  }
  out.s_g_per_J = s_hi;
  if (trace) r_hi = sim(s_hi, trace);
  out.run = r_hi;
  out.run.strategy = "ecms";
  return out;
}

}  // namespace cf
