#include "regen/refine.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/config.hpp"
#include "core/format.hpp"
#include "core/nlopt_problem.hpp"
#include "core/parallel.hpp"
#include "regen/regen_memory.hpp"
#include "plant_motor.h"
#include "plant_rint.h"

namespace cf {

PowerSlope gen_power_and_slope(const Motor& m, double tau, double w) {
  const Axis& ty = m.gen_loss_W.y();
  double b = 0.0;  // d loss / d tau in the torque cell holding tau (W per N*m)
  if (ty.size() > 1 && tau >= ty.front() && tau < ty.back()) {
    const Axis::Cell c = ty.locate_clamped(tau);
    const double lo = ty[c.i], hi = ty[c.i + 1];
    b = (m.gen_loss_W.clamped(w, hi) - m.gen_loss_W.clamped(w, lo)) / (hi - lo);
  }
  PowerSlope s;
  s.p_W = plant_motor_gen_power(tau, w, m.gen_loss_W.clamped(w, tau));
  s.dp_dtau = w - b;  // d(tau w - loss)/d tau
  s.d2p_dtau2 = 0.0;  // the loss is linear in tau inside a cell
  return s;
}

namespace {

struct CellProblem {
  const Motor* motor;
  RegenBatteryState battery;
  double w;
  int evaluations = 0;
};

// Charge current and its derivative w.r.t. P_e (P_e >= 0, charging): the
// Rint kernel (plant_rint.h) at discharge power -P_e, as magnitudes:
// I = 2P / (V_oc + sqrt(D)), D = V_oc^2 + 4 R P, dI/dP = 1 / sqrt(D).
struct CurrentSlope {
  double i, di_dp;
};
CurrentSlope current_of_power(const RegenBatteryState& b, double p) {
  const double r = b.r_chg_ohm + b.r_conn_ohm;
  const double d = std::max(0.0, plant_rint_discriminant(b.voc_V, r, -p));
  return {-plant_rint_current_d(b.voc_V, -p, d), plant_rint_di_dp(d)};
}

// The cell's objective and constraints (P_e >= 0 in the generator's torque
// tau = x[0]); NloptProblem (core/nlopt_problem.hpp) runs them guarded.
double objective(CellProblem* cp, const double* x, double* grad) {
  ++cp->evaluations;
  const PowerSlope ps = gen_power_and_slope(*cp->motor, x[0], cp->w);
  const CurrentSlope cs = current_of_power(cp->battery, ps.p_W);
  const RegenBatteryState& b = cp->battery;
  // P_reg = (V_oc + I R_chg) I eta_b
  const double preg = (b.voc_V + cs.i * b.r_chg_ohm) * cs.i * b.eta_coulomb;
  if (grad) grad[0] = (b.voc_V + 2.0 * cs.i * b.r_chg_ohm) * b.eta_coulomb * cs.di_dp * ps.dp_dtau;
  return preg;
}

double current_constraint(const CellProblem* cp, const double* x, double* grad) {
  const PowerSlope ps = gen_power_and_slope(*cp->motor, x[0], cp->w);
  const CurrentSlope cs = current_of_power(cp->battery, ps.p_W);
  if (grad) grad[0] = cs.di_dp * ps.dp_dtau;
  return cs.i - cp->battery.current_max_A;
}

double voltage_constraint(const CellProblem* cp, const double* x, double* grad) {
  const PowerSlope ps = gen_power_and_slope(*cp->motor, x[0], cp->w);
  const CurrentSlope cs = current_of_power(cp->battery, ps.p_W);
  const RegenBatteryState& b = cp->battery;
  if (grad) grad[0] = b.r_chg_ohm * cs.di_dp * ps.dp_dtau;
  return b.voc_V + cs.i * b.r_chg_ohm - b.voltage_max_V;
}

RefinedCell refine_cell(const RegenProblem& pb, const RegenSweep& grid, std::size_t c, const RefineOptions& o) {
  const std::size_t k = c / grid.n_speed, j = c % grid.n_speed;
  const double w = pb.speed_rpm[j] * config::kRpmToRadPerS;
  const double tmax = gen_torque_max(pb.motor, w);
  const RegenBatteryState b = regen_battery_state(pb.pack, pb.soc_pct[k] * config::kPctToFraction, pb.soc_max_regen);
  RefinedCell out;
  out.torque_Nm = grid.torque_Nm[c];
  out.point = grid.optimum[c];
  // No regen allowed, or no power at any torque: the grid's 0 is exact.
  if (!b.soc_allows_regen || w == 0.0 || tmax <= 0.0) return out;

  CellProblem cp{&pb.motor, b, w, 0};
  NloptProblem problem(NLOPT_LD_SLSQP, 1);
  const double lb = 0.0, ub = tmax;
  nlopt_set_lower_bounds(problem.handle(), &lb);
  nlopt_set_upper_bounds(problem.handle(), &ub);
  problem.set_max_objective([&cp](unsigned, const double* x, double* g) { return objective(&cp, x, g); });
  problem.add_inequality_constraint(
      [&cp](unsigned, const double* x, double* g) { return current_constraint(&cp, x, g); }, 1e-9);
  problem.add_inequality_constraint(
      [&cp](unsigned, const double* x, double* g) { return voltage_constraint(&cp, x, g); }, 1e-9);
  nlopt_set_xtol_abs1(problem.handle(), o.xtol_abs_Nm);
  nlopt_set_maxeval(problem.handle(), o.max_evaluations);
  double x = std::min(out.torque_Nm, ub), f = 0;
  const nlopt_result res = problem.optimize(&x, &f);  // rethrows a callback's exception
  out.evaluations = cp.evaluations;

  auto admissible = [&](double tau) {
    return evaluate_regen_point(b, tau, tmax, gen_electrical_power(pb.motor, tau, w));
  };
  // ROUNDOFF_LIMITED near an optimum on a constraint is common for SLSQP and
  // its point is still usable: the exact checks below decide.
  if ((res < 0 && res != NLOPT_ROUNDOFF_LIMITED) || !std::isfinite(x)) {
    out.fell_back = true;
    out.note = "NLopt failed (code " + std::to_string(static_cast<int>(res)) + ")";
    return out;
  }
  RegenPoint p = admissible(x);
  if (p.violations != 0) {
    // Overshoot by the constraint tolerance: bisect back towards the grid point.
    double good = out.torque_Nm, bad = x;
    for (int it = 0; it < 60 && std::fabs(bad - good) > 1e-12; ++it) {
      const double mid = 0.5 * (good + bad);
      if (admissible(mid).violations == 0) good = mid;
      else bad = mid;
    }
    x = good;
    p = admissible(x);
  }
  // Polish: SLSQP stops within its round-off of an active constraint. While
  // a small step up keeps the point admissible and raises J, take it
  // (doubling); when it becomes inadmissible, bisect to the boundary. This
  // lands on the binding limit to 1e-12 N*m; it never lowers J.
  if (p.violations == 0) {
    double d = 1e-4;
    for (int it = 0; it < 60 && x < ub && d > 1e-12; ++it) {
      const double x2 = std::min(ub, x + d);
      const RegenPoint p2 = admissible(x2);
      if (p2.violations == 0 && p2.objective_W > p.objective_W) {
        x = x2;
        p = p2;
        d *= 2.0;
      } else if (p2.violations != 0) {
        d *= 0.5;  // bisection towards the boundary
      } else {
        break;  // J falls: an interior optimum
      }
    }
  }
  // A tie within round-off (the grid already sits on the optimum, e.g. on
  // the motor's torque limit where P_e is linear in torque): keep the grid's
  // point; it is no fall-back.
  const double g = grid.optimum[c].objective_W;
  if (p.violations == 0 && p.objective_W < g && g - p.objective_W <= 1e-9 * std::max(1.0, std::fabs(g))) return out;
  if (p.violations != 0 || p.objective_W < g) {
    out.fell_back = true;
    out.note = "solver result " + num(p.objective_W, 9) + " W is not better than the grid's " +
               num(grid.optimum[c].objective_W, 9) + " W";
    return out;
  }
  out.torque_Nm = x;
  out.point = p;
  return out;
}

}  // namespace

RefinedTable refine_regen_table(const RegenProblem& pb, const RegenSweep& grid, const RefineOptions& o,
                                unsigned threads, ProgressMode progress_mode) {
  RefinedTable t;
  t.cells.resize(grid.torque_Nm.size());
  std::unique_ptr<Progress> progress;
  if (progress_mode != ProgressMode::kOff && static_cast<double>(t.cells.size()) >= kRegenProgressCells)
    progress = std::make_unique<Progress>("regen refine (cells)", t.cells.size(), progress_mode);
  parallel_for(t.cells.size(), threads, [&](std::size_t c) {
    t.cells[c] = refine_cell(pb, grid, c, o);
    if (progress) progress->tick();
  });
  double sum_imp = 0;
  for (std::size_t c = 0; c < t.cells.size(); ++c) {
    const double imp = t.cells[c].point.objective_W - grid.optimum[c].objective_W;
    t.improvement_max_W = std::max(t.improvement_max_W, imp);
    sum_imp += imp;
    t.objective_sum_W += t.cells[c].point.objective_W;
    t.fallbacks += t.cells[c].fell_back;
  }
  t.improvement_mean_W = t.cells.empty() ? 0 : sum_imp / static_cast<double>(t.cells.size());
  return t;
}

}  // namespace cf
