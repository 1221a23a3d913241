#include "ems/dp.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "core/format.hpp"

namespace cf {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Generator control levels (W): 0 = off, then power_min, power_min + step, ...
// up to the effective maximum (a level beyond it by rounding only is kept at it).
std::vector<double> control_levels(const Genset& g, double step_W) {
  std::vector<double> u{0.0};
  for (int k = 0;; ++k) {
    const double p = g.power_min_W + step_W * k;
    if (p > g.power_max_W * (1 + 1e-12)) break;
    u.push_back(std::min(p, g.power_max_W));
  }
  return u;
}

// Cost-to-go at grid coordinate o (0 .. n-1): +inf outside the stage's exact
// feasible interval [olo, ohi] (grid coordinates); inside it, linear
// interpolation of the two neighbours, or the feasible neighbour's value when
// the other lies outside the interval (the feasible set is tracked exactly;
// only the value next to its boundary is approximated).
// Next to the boundary the value is extrapolated linearly from the two
// feasible grid points on the inner side (or the one, if only one): taking
// the neighbour's value as is would hand out the SOC between them for free
// at every step.
template <class T>
double cost_at(const T* J, std::size_t n, std::size_t t, double w) {
  const double a = J[t];
  if (w == 0.0) return a;
  const double b = J[t + 1];
  if (a != kInf && b != kInf) return a + w * (b - a);
  if (a == kInf && b == kInf) return kInf;
  if (a == kInf) {  // lower boundary: extrapolate down from t+1, t+2
    const double c = t + 2 < n ? static_cast<double>(J[t + 2]) : kInf;
    return c == kInf ? b : b + (w - 1.0) * (c - b);
  }
  const double z = t >= 1 ? static_cast<double>(J[t - 1]) : kInf;  // upper boundary: up from t-1, t
  return z == kInf ? a : a + w * (a - z);
}

template <class T>
double interp(const T* J, std::size_t n, double o, double olo, double ohi) {
  if (o < olo - 1e-9 || o > ohi + 1e-9 || !(o >= 0.0) || o > static_cast<double>(n - 1)) return kInf;
  const auto t = std::min(static_cast<std::size_t>(o), n - 1);
  const double w = o - static_cast<double>(t);
  return cost_at(J, n, t, w);
}
}  // namespace

Genset ideal_genset(const Genset& g) {
  Genset i = g;
  i.rate_limit_W_per_s = 0;
  i.time_constant_s = 0;
  return i;
}

namespace {
// Replays a schedule (one generator power per step, 0 = off).
struct ReplayStrategy {
  const std::vector<double>* power_W = nullptr;
  std::size_t k = 0;
  GensetCommand operator()(const StrategyInput&) {
    const double p = (*power_W)[k++];
    return {p > 0, p};
  }
};
}  // namespace

DpResult solve_dp(const ScooterModel& m, const EmsDemandProfile& prof, double soc0, const DpSettings& s) {
  const ScooterBattery& b = m.battery;
  const Genset g = ideal_genset(m.genset);
  const double lo = m.config.ems.soc_low, hi = m.config.ems.soc_high;
  if (!(s.soc_step > 0) || !(s.power_step_W > 0) || !std::isfinite(s.soc_step) || !std::isfinite(s.power_step_W))
    throw UserError("dp", "soc_step_pct = " + num(100 * s.soc_step) + ", power_step_kW = " + num(s.power_step_W / 1000) +
                              ": must be finite and > 0");
  if (soc0 < lo || soc0 > hi)
    throw UserError("--soc0-pct", num(100 * soc0) + ": the DP keeps SOC in the window " + num(100 * lo) + " .. " +
                                      num(100 * hi) + " %, so SOC0 must lie in it");
  const double h = s.soc_step, dt = prof.dt_s;
  const std::size_t n = static_cast<std::size_t>(std::floor((hi - lo) / h + 1e-9)) + 1;
  const std::size_t K = prof.steps.size();
  const std::vector<double> u = control_levels(g, s.power_step_W);
  const std::size_t nu = u.size();
  std::vector<double> fuel(nu);  // stage cost per control, g
  for (std::size_t c = 0; c < nu; ++c) fuel[c] = c == 0 ? 0.0 : g.fuel_rate_g_per_s.clamped(u[c]) * dt;
  const double cap_per_dt = b.capacity_As / dt, inv_cap = dt / b.capacity_As, half_inv_r = 0.5 / b.r_ohm;

  // State-independent quantities of the grid: V_oc and the limits.
  std::vector<double> soc(n), voc(n), dis(n), chg(n);
  bool uniform = b.voc_constant;
  for (std::size_t i = 0; i < n; ++i) {
    soc[i] = lo + h * static_cast<double>(i);
    voc[i] = b.voc(soc[i]);
    const auto l = detail::battery_limits(b, soc[i], voc[i], cap_per_dt, half_inv_r);
    dis[i] = l.discharge_W;
    chg[i] = l.charge_W;
    uniform = uniform && dis[i] == dis[0] && chg[i] == chg[0];
  }
  // SOC change of battery power p at state i (fraction, > 0 = discharge).
  auto dsoc = [&](std::size_t i, double p_ba) {
    if (p_ba < -chg[i]) p_ba = -chg[i];
    return detail::rint_current(voc[i], b.r_ohm, half_inv_r, p_ba) * inv_cap;
  };

  DpResult res;
  res.soc_points = n;
  res.power_levels = nu;
  res.stages = K;
  res.fast_path = uniform;
  const double start_g = g.start_fuel_g;
  // Cost-to-go of stages 1 .. K (float; row k-1 is stage k), for the forward
  // pass: one table with the generator on over the previous step, one off.
  std::vector<float> Jon(K * n), Joff(K * n);
  std::vector<double> next_on(n), next_off(n), cur_on(n), cur_off(n), best_on(n), off_val(n);
  // The exact feasible SOC interval of each stage, in grid coordinates
  // (o = (SOC - lo) / h): terminal [SOC_0, hi]; backward, the union over the
  // admissible controls of the SOCs whose next state lies in the next interval.
  const double inv_h0 = 1.0 / h;
  std::vector<double> blo(K + 1), bhi(K + 1);
  blo[K] = (soc0 - lo) * inv_h0;
  bhi[K] = (hi - lo) * inv_h0;
  for (std::size_t i = 0; i < n; ++i)
    next_on[i] = next_off[i] = (static_cast<double>(i) >= blo[K] - 1e-9) ? 0.0 : kInf;
  auto store = [&](std::size_t row) {
    for (std::size_t i = 0; i < n; ++i) {
      Jon[row * n + i] = static_cast<float>(next_on[i]);
      Joff[row * n + i] = static_cast<float>(next_off[i]);
    }
  };
  store(K - 1);
  const double inv_h = 1.0 / h;
  // Progress in stages of the backward recursion (the forward pass is ~1 %).
  std::optional<Progress> progress;
  if (s.progress != ProgressMode::kOff) progress.emplace("dp", K, s.progress);
  for (std::size_t k = K; k-- > 0;) {
    if (progress) progress->tick();
    const double pm = prof.steps[k].motor_W;
    std::fill(best_on.begin(), best_on.end(), kInf);
    std::fill(off_val.begin(), off_val.end(), kInf);
    {  // this stage's interval (the SOC change at the interval's ends: exact on the fast path)
      double lo_k = kInf, hi_k = -kInf;
      for (std::size_t c = 0; c < nu; ++c) {
        const std::size_t ia = std::min(n - 1, static_cast<std::size_t>(std::max(0.0, blo[k + 1])));
        const double p_ba = pm - u[c];
        if (p_ba > dis[ia]) continue;
        const double d = dsoc(ia, p_ba) * inv_h0;  // grid steps, > 0 discharge
        lo_k = std::min(lo_k, blo[k + 1] + d);
        hi_k = std::max(hi_k, bhi[k + 1] + d);
      }
      blo[k] = std::max(0.0, lo_k);
      bhi[k] = std::min(static_cast<double>(n - 1), hi_k);
      if (!(blo[k] <= bhi[k] + 1e-9))
        throw UserError("dp", "no generator schedule keeps SOC inside " + num(100 * lo) + " .. " + num(100 * hi) +
                                  " % and ends at SOC >= SOC0 = " + num(100 * soc0) + " % on " +
                                  std::to_string(prof.repeat) + " x " + prof.cycle + " (grade " +
                                  num(prof.grade_pct) + " %): infeasible from step " + std::to_string(k));
    }
    const double nlo = blo[k + 1], nhi = bhi[k + 1];
    if (uniform) {
      for (std::size_t c = 0; c < nu; ++c) {
        const double p_ba = pm - u[c];
        if (p_ba > dis[0]) continue;  // the battery cannot give it: infeasible at every state
        const double off = -dsoc(0, p_ba) * inv_h;  // grid shift of the next state
        const double fl = std::floor(off);
        const double w = off - fl;
        const long j = static_cast<long>(fl);
        const long last = static_cast<long>(n) - 1 - (w > 0 ? 1 : 0);  // largest usable t
        const long i0 = std::max(0L, -j), i1 = std::min(static_cast<long>(n) - 1, last - j);
        const double f = fuel[c];
        const double* Jn = c == 0 ? next_off.data() : next_on.data();
        double* out = c == 0 ? off_val.data() : best_on.data();
        for (long i = i0; i <= i1; ++i) {
          const double o = static_cast<double>(i + j) + w;  // the next state's grid coordinate
          if (o < nlo - 1e-9 || o > nhi + 1e-9) continue;   // outside the next stage's feasible interval
          double v = cost_at(Jn, n, static_cast<std::size_t>(i + j), w);
          if (v == kInf) continue;
          v += f;
          if (v < out[i]) out[i] = v;
        }
      }
    } else {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < nu; ++c) {
          const double p_ba = pm - u[c];
          if (p_ba > dis[i]) continue;
          const double o = (soc[i] - dsoc(i, p_ba) - lo) * inv_h;
          double& out = c == 0 ? off_val[i] : best_on[i];
          const double v = fuel[c] + interp(c == 0 ? next_off.data() : next_on.data(), n, o, nlo, nhi);
          if (v < out) out = v;
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double start = best_on[i] == kInf ? kInf : start_g + best_on[i];
      cur_on[i] = std::min(off_val[i], best_on[i]);  // stopping is free
      cur_off[i] = std::min(off_val[i], start);      // starting costs the start fuel
    }
    next_on.swap(cur_on);
    next_off.swap(cur_off);
    if (k > 0) store(k - 1);
  }
  progress.reset();  // ends the bar
  // The generator is off before the run (as in the simulator).
  res.optimal_fuel_g = interp(next_off.data(), n, (soc0 - lo) * inv_h, blo[0], bhi[0]);
  if (res.optimal_fuel_g == kInf)
    throw UserError("dp", "no generator schedule keeps SOC inside " + num(100 * lo) + " .. " + num(100 * hi) +
                              " % and ends at SOC >= SOC0 = " + num(100 * soc0) + " % on " + std::to_string(prof.repeat) +
                              " x " + prof.cycle + " (grade " + num(prof.grade_pct) + " %)");

  // Forward pass from the exact SOC_0, generator off.
  res.genset_power_W.resize(K);
  double x = soc0;
  bool on = false;
  for (std::size_t k = 0; k < K; ++k) {
    const double pm = prof.steps[k].motor_W;
    const double v = b.voc(x);
    const auto l = detail::battery_limits(b, x, v, cap_per_dt, half_inv_r);
    const float* Jn_on = Jon.data() + k * n;
    const float* Jn_off = Joff.data() + k * n;
    double best = kInf, best_near = kInf;
    std::size_t bc = nu, bc_near = nu;
    for (std::size_t c = 0; c < nu; ++c) {
      double p_ba = pm - u[c];
      if (p_ba > l.discharge_W) continue;
      if (p_ba < -l.charge_W) p_ba = -l.charge_W;
      const double xn = x - detail::rint_current(v, b.r_ohm, half_inv_r, p_ba) * inv_cap;
      const double o = (xn - lo) * inv_h;
      const float* Jn = c == 0 ? Jn_off : Jn_on;
      const double stage = fuel[c] + (c > 0 && !on ? start_g : 0.0);
      const double val = stage + interp(Jn, n, o, blo[k + 1], bhi[k + 1]);
      if (val < best) {
        best = val;
        bc = c;
      }
      // Fallback: the nearest grid point, for a state between a feasible and an
      // infeasible neighbour (the conservative rule above may leave no candidate).
      if (o > -0.5 && o < static_cast<double>(n) - 0.5) {
        const double near = stage + static_cast<double>(Jn[static_cast<std::size_t>(std::lround(o))]);
        if (near < best_near) {
          best_near = near;
          bc_near = c;
        }
      }
    }
    if (bc == nu) bc = bc_near;
    if (bc == nu)
      throw UserError("dp", "the forward pass left the feasible set at step " + std::to_string(k) + " (SOC " +
                                num(100 * x, 6) + " %): refine dp.soc_step_pct");
    double p_ba = pm - u[bc];
    if (p_ba < -l.charge_W) p_ba = -l.charge_W;
    x -= detail::rint_current(v, b.r_ohm, half_inv_r, p_ba) * inv_cap;
    res.genset_power_W[k] = u[bc];
    on = bc > 0;
  }

  ScooterModel mi = m;
  mi.genset = g;
  ReplayStrategy replay{&res.genset_power_W, 0};
  res.run = simulate_ems_with(mi, prof, replay, soc0, nullptr, /*ideal_generator=*/true);
  res.run.strategy = "dp";
  return res;
}

}  // namespace cf
