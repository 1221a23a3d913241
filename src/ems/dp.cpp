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

namespace {
// ---- grid: the states, the controls and what does not depend on the stage --
struct DpGrid {
  const ScooterBattery* b = nullptr;
  double lo = 0, hi = 0, h = 0;  // SOC window and grid step (fractions)
  std::size_t n = 0;             // SOC points: lo + h i, i = 0 .. n-1
  std::vector<double> u;         // generator control levels (W), u[0] = 0 = off
  std::vector<double> fuel;      // stage fuel per control (g)
  std::vector<double> soc, voc, dis, chg;  // per state: SOC, V_oc, discharge and charge limits (W)
  bool uniform = false;          // V_oc and limits the same at every state: the fast path
  double cap_per_dt = 0, inv_cap = 0, half_inv_r = 0;

  // SOC change of battery power p_ba at state i (fraction, > 0 = discharge);
  // charge beyond the limit is cut, as in the simulator. A value copy of what
  // it reads, for the inner loops (a local the optimiser keeps in registers
  // across the calls there).
  struct SocChange {
    const double *voc, *chg;
    double r_ohm, half_inv_r, inv_cap;
    double operator()(std::size_t i, double p_ba) const {
      if (p_ba < -chg[i]) p_ba = -chg[i];
      return detail::rint_current(voc[i], r_ohm, half_inv_r, p_ba) * inv_cap;
    }
  };
  SocChange soc_change() const { return {voc.data(), chg.data(), b->r_ohm, half_inv_r, inv_cap}; }
  double dsoc(std::size_t i, double p_ba) const { return soc_change()(i, p_ba); }
};

DpGrid make_grid(const ScooterModel& m, const Genset& g, double dt, const DpSettings& s) {
  DpGrid grid;
  const ScooterBattery& b = m.battery;
  grid.b = &b;
  grid.lo = m.config.ems.soc_low;
  grid.hi = m.config.ems.soc_high;
  grid.h = s.soc_step;
  const double h = grid.h, lo = grid.lo;
  const std::size_t n = static_cast<std::size_t>(std::floor((grid.hi - lo) / h + 1e-9)) + 1;
  grid.n = n;
  grid.u = control_levels(g, s.power_step_W);
  const std::size_t nu = grid.u.size();
  grid.fuel.resize(nu);
  for (std::size_t c = 0; c < nu; ++c) grid.fuel[c] = c == 0 ? 0.0 : g.fuel_rate_g_per_s.clamped(grid.u[c]) * dt;
  grid.cap_per_dt = b.capacity_As / dt;
  grid.inv_cap = dt / b.capacity_As;
  grid.half_inv_r = 0.5 / b.r_ohm;

  // State-independent quantities of the grid: V_oc and the limits.
  grid.soc.resize(n);
  grid.voc.resize(n);
  grid.dis.resize(n);
  grid.chg.resize(n);
  bool uniform = b.voc_constant;
  for (std::size_t i = 0; i < n; ++i) {
    grid.soc[i] = lo + h * static_cast<double>(i);
    grid.voc[i] = b.voc(grid.soc[i]);
    const auto l = detail::battery_limits(b, grid.soc[i], grid.voc[i], grid.cap_per_dt, grid.half_inv_r);
    grid.dis[i] = l.discharge_W;
    grid.chg[i] = l.charge_W;
    uniform = uniform && grid.dis[i] == grid.dis[0] && grid.chg[i] == grid.chg[0];
  }
  grid.uniform = uniform;
  return grid;
}

// What an infeasible run reports: the window, SOC_0 and the run.
std::string infeasible_text(const DpGrid& grid, const EmsDemandProfile& prof, double soc0) {
  return "no generator schedule keeps SOC inside " + num(100 * grid.lo) + " .. " + num(100 * grid.hi) +
         " % and ends at SOC >= SOC0 = " + num(100 * soc0) + " % on " + std::to_string(prof.repeat) + " x " +
         prof.cycle + " (grade " + num(prof.grade_pct) + " %)";
}

// ---- band: the exact feasible SOC interval of a stage ------------------------
// In grid coordinates (o = (SOC - lo) / h). From the next stage's [nlo, nhi]:
// the union over the admissible controls of the SOCs whose next state lies in
// it (the SOC change at the interval's ends: exact on the fast path). Empty
// (blo > bhi) when no control is admissible.
struct Band {
  double lo, hi;
};
Band stage_band(const DpGrid& grid, double pm, Band next) {
  const std::size_t n = grid.n;
  const double inv_h0 = 1.0 / grid.h;
  double lo_k = kInf, hi_k = -kInf;
  for (std::size_t c = 0; c < grid.u.size(); ++c) {
    const std::size_t ia = std::min(n - 1, static_cast<std::size_t>(std::max(0.0, next.lo)));
    const double p_ba = pm - grid.u[c];
    if (p_ba > grid.dis[ia]) continue;
    const double d = grid.dsoc(ia, p_ba) * inv_h0;  // grid steps, > 0 discharge
    lo_k = std::min(lo_k, next.lo + d);
    hi_k = std::max(hi_k, next.hi + d);
  }
  return {std::max(0.0, lo_k), std::min(static_cast<double>(n - 1), hi_k)};
}

// ---- backward: the cost-to-go of every stage --------------------------------
// The cost-to-go of stages 1 .. K (float; row k-1 is stage k), for the forward
// pass: one table with the generator on over the previous step, one off; the
// bands of stages 0 .. K; and stage 0's cost-to-go (double) with the
// generator off.
struct CostToGo {
  std::vector<float> on, off;
  std::vector<Band> band;
  std::vector<double> first_off;
};

// One stage, the fast path: each control is one shifted interpolation of the
// next stage's cost-to-go over the whole grid. out_off / out_on: the least
// cost with the control off / on (before the start fuel).
void backward_stage_uniform(const DpGrid& grid, double pm, Band next, const std::vector<double>& next_off,
                            const std::vector<double>& next_on, std::vector<double>& off_val,
                            std::vector<double>& best_on) {
  const std::size_t n = grid.n;
  const double inv_h = 1.0 / grid.h;
  const double nlo = next.lo, nhi = next.hi;
  for (std::size_t c = 0; c < grid.u.size(); ++c) {
    const double p_ba = pm - grid.u[c];
    if (p_ba > grid.dis[0]) continue;  // the battery cannot give it: infeasible at every state
    const double off = -grid.dsoc(0, p_ba) * inv_h;  // grid shift of the next state
    const double fl = std::floor(off);
    const double w = off - fl;
    const long j = static_cast<long>(fl);
    const long last = static_cast<long>(n) - 1 - (w > 0 ? 1 : 0);  // largest usable t
    const long i0 = std::max(0L, -j), i1 = std::min(static_cast<long>(n) - 1, last - j);
    const double f = grid.fuel[c];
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
}

// One stage, exact: every (state, control) pair solved.
void backward_stage_exact(const DpGrid& grid, double pm, Band next, const std::vector<double>& next_off,
                          const std::vector<double>& next_on, std::vector<double>& off_val,
                          std::vector<double>& best_on) {
  // Locals throughout (values, data pointers): the loop calls cost_at, after
  // which anything reached through `grid` would be loaded again.
  const std::size_t n = grid.n, nu = grid.u.size();
  const double inv_h = 1.0 / grid.h, lo = grid.lo;
  const double *u = grid.u.data(), *fuel = grid.fuel.data(), *soc = grid.soc.data(), *dis = grid.dis.data();
  const double *Jn_off = next_off.data(), *Jn_on = next_on.data();
  const DpGrid::SocChange dsoc = grid.soc_change();
  for (std::size_t i = 0; i < n; ++i) {
    double off = off_val[i], on = best_on[i];
    for (std::size_t c = 0; c < nu; ++c) {
      const double p_ba = pm - u[c];
      if (p_ba > dis[i]) continue;
      const double o = (soc[i] - dsoc(i, p_ba) - lo) * inv_h;
      double& out = c == 0 ? off : on;
      const double v = fuel[c] + interp(c == 0 ? Jn_off : Jn_on, n, o, next.lo, next.hi);
      if (v < out) out = v;
    }
    off_val[i] = off;
    best_on[i] = on;
  }
}

// The backward recursion from the terminal cost (0 at SOC >= SOC_0, else
// infeasible). Throws UserError from the first stage whose band is empty.
CostToGo backward(const DpGrid& grid, const EmsDemandProfile& prof, double soc0, double start_g, ProgressMode mode) {
  const std::size_t n = grid.n, K = prof.steps.size();
  CostToGo J;
  J.on.resize(K * n);
  J.off.resize(K * n);
  std::vector<double> next_on(n), next_off(n), cur_on(n), cur_off(n), best_on(n), off_val(n);
  const double inv_h0 = 1.0 / grid.h;
  J.band.resize(K + 1);
  J.band[K] = {(soc0 - grid.lo) * inv_h0, (grid.hi - grid.lo) * inv_h0};
  for (std::size_t i = 0; i < n; ++i)
    next_on[i] = next_off[i] = (static_cast<double>(i) >= J.band[K].lo - 1e-9) ? 0.0 : kInf;
  auto store = [&](std::size_t row) {
    for (std::size_t i = 0; i < n; ++i) {
      J.on[row * n + i] = static_cast<float>(next_on[i]);
      J.off[row * n + i] = static_cast<float>(next_off[i]);
    }
  };
  store(K - 1);
  // Progress in stages of the backward recursion (the forward pass is ~1 %).
  std::optional<Progress> progress;
  if (mode != ProgressMode::kOff) progress.emplace("dp", K, mode);
  for (std::size_t k = K; k-- > 0;) {
    if (progress) progress->tick();
    const double pm = prof.steps[k].motor_W;
    std::fill(best_on.begin(), best_on.end(), kInf);
    std::fill(off_val.begin(), off_val.end(), kInf);
    J.band[k] = stage_band(grid, pm, J.band[k + 1]);
    if (!(J.band[k].lo <= J.band[k].hi + 1e-9))
      throw UserError("dp", infeasible_text(grid, prof, soc0) + ": infeasible from step " + std::to_string(k));
    if (grid.uniform) backward_stage_uniform(grid, pm, J.band[k + 1], next_off, next_on, off_val, best_on);
    else backward_stage_exact(grid, pm, J.band[k + 1], next_off, next_on, off_val, best_on);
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
  J.first_off = std::move(next_off);
  return J;
}

// ---- forward: the schedule from the exact SOC_0, generator off --------------
// At each step the control of least stage cost + interpolated cost-to-go.
std::vector<double> forward(const DpGrid& grid, const CostToGo& J, const EmsDemandProfile& prof, double soc0,
                            double start_g) {
  const ScooterBattery& b = *grid.b;
  const std::size_t n = grid.n, K = prof.steps.size(), nu = grid.u.size();
  const double inv_h = 1.0 / grid.h, lo = grid.lo;
  // Locals, as in backward_stage_exact (the loop calls cost_at).
  const double *u = grid.u.data(), *fuel = grid.fuel.data();
  const double r_ohm = b.r_ohm, half_inv_r = grid.half_inv_r, inv_cap = grid.inv_cap;
  std::vector<double> schedule(K);
  double x = soc0;
  bool on = false;
  for (std::size_t k = 0; k < K; ++k) {
    const double pm = prof.steps[k].motor_W;
    const double v = b.voc(x);
    const auto l = detail::battery_limits(b, x, v, grid.cap_per_dt, grid.half_inv_r);
    const float* Jn_on = J.on.data() + k * n;
    const float* Jn_off = J.off.data() + k * n;
    const Band next = J.band[k + 1];
    double best = kInf, best_near = kInf;
    std::size_t bc = nu, bc_near = nu;
    for (std::size_t c = 0; c < nu; ++c) {
      double p_ba = pm - u[c];
      if (p_ba > l.discharge_W) continue;
      if (p_ba < -l.charge_W) p_ba = -l.charge_W;
      const double xn = x - detail::rint_current(v, r_ohm, half_inv_r, p_ba) * inv_cap;
      const double o = (xn - lo) * inv_h;
      const float* Jn = c == 0 ? Jn_off : Jn_on;
      const double stage = fuel[c] + (c > 0 && !on ? start_g : 0.0);
      const double val = stage + interp(Jn, n, o, next.lo, next.hi);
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
    x -= detail::rint_current(v, r_ohm, half_inv_r, p_ba) * inv_cap;
    schedule[k] = u[bc];
    on = bc > 0;
  }
  return schedule;
}
}  // namespace

DpResult solve_dp(const ScooterModel& m, const EmsDemandProfile& prof, double soc0, const DpSettings& s) {
  const Genset g = ideal_genset(m.genset);
  const double lo = m.config.ems.soc_low, hi = m.config.ems.soc_high;
  if (!(s.soc_step > 0) || !(s.power_step_W > 0) || !std::isfinite(s.soc_step) || !std::isfinite(s.power_step_W))
    throw UserError("dp", "soc_step_pct = " + num(100 * s.soc_step) + ", power_step_kW = " + num(s.power_step_W / 1000) +
                              ": must be finite and > 0");
  if (soc0 < lo || soc0 > hi)
    throw UserError("--soc0-pct", num(100 * soc0) + ": the DP keeps SOC in the window " + num(100 * lo) + " .. " +
                                      num(100 * hi) + " %, so SOC0 must lie in it");
  const DpGrid grid = make_grid(m, g, prof.dt_s, s);
  DpResult res;
  res.soc_points = grid.n;
  res.power_levels = grid.u.size();
  res.stages = prof.steps.size();
  res.fast_path = grid.uniform;

  const CostToGo J = backward(grid, prof, soc0, g.start_fuel_g, s.progress);
  // The generator is off before the run (as in the simulator).
  res.optimal_fuel_g = interp(J.first_off.data(), grid.n, (soc0 - lo) * (1.0 / grid.h), J.band[0].lo, J.band[0].hi);
  if (res.optimal_fuel_g == kInf) throw UserError("dp", infeasible_text(grid, prof, soc0));
  res.genset_power_W = forward(grid, J, prof, soc0, g.start_fuel_g);

  ScooterModel mi = m;
  mi.genset = g;
  ReplayStrategy replay{&res.genset_power_W, 0};
  res.run = simulate_ems_with(mi, prof, replay, soc0, nullptr, /*ideal_generator=*/true);
  res.run.strategy = "dp";
  return res;
}

}  // namespace cf
