#include "regen/regen_method.hpp"

#include <cmath>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace cf {

const char* method_name(RegenMethod m) {
  switch (m) {
    case RegenMethod::kGrid: return "grid";
    case RegenMethod::kRefined: return "refined";
    case RegenMethod::kSmooth: return "smooth";
  }
  return "?";
}

RegenMethod parse_method(const std::string& s, const std::string& where) {
  if (s == "grid") return RegenMethod::kGrid;
  if (s == "refined") return RegenMethod::kRefined;
  if (s == "smooth") return RegenMethod::kSmooth;
  throw UserError(where, "method = \"" + s + "\": must be one of grid, refined, smooth");
}

RegenBinding classify_continuous(const RegenProblem& pb, std::size_t c, double tau, const RegenPoint& p) {
  const std::size_t ns = pb.speed_rpm.size();
  const double w = pb.speed_rpm[c % ns] * config::kRpmToRadPerS;
  if (w == 0.0) return RegenBinding::kZeroSpeed;
  const double soc = pb.soc_pct[c / ns] * config::kPctToFraction;
  if (soc > pb.soc_max_regen) return RegenBinding::kSocLimit;
  if (tau + kRegenTorqueTolerance_Nm >= gen_torque_max(pb.motor, w)) return RegenBinding::kTorqueLimit;
  if (std::fabs(p.current_A - pb.pack.charge_current_max_A) <= 1e-6) return RegenBinding::kCurrentLimit;
  if (std::fabs(p.terminal_V - pb.pack.voltage_max_V) <= 1e-6) return RegenBinding::kVoltageLimit;
  return RegenBinding::kInterior;
}

RegenTable table_from_grid(const RegenProblem& pb, const RegenSweep& g) {
  RegenTable t;
  t.method = RegenMethod::kGrid;
  t.torque_Nm = g.torque_Nm;
  t.points = g.optimum;
  t.binding = g.binding;
  for (const auto& p : g.optimum) t.objective_sum_W += p.objective_W;
  t.settings["regen.method"] = "grid";
  t.settings["regen.grid.torque_step_Nm"] = num(pb.torque_Nm.size() > 1 ? pb.torque_Nm[1] - pb.torque_Nm[0] : 0, 17);
  return t;
}

RegenTable solve_regen_table(const RegenProblem& pb, const RegenSweep& grid, RegenMethod method,
                             const SmoothOptions& so, unsigned threads, ProgressMode progress) {
  RegenTable t = table_from_grid(pb, grid);
  if (method == RegenMethod::kGrid) return t;
  const RefineOptions ro;
  RefinedTable r = refine_regen_table(pb, grid, ro, threads, progress);
  t.method = RegenMethod::kRefined;
  t.settings["regen.method"] = "refined";
  t.settings["regen.refined.algorithm"] = "NLopt LD_SLSQP + boundary polish";
  t.settings["regen.refined.xtol_abs_Nm"] = num(ro.xtol_abs_Nm, 17);
  t.improvement_max_W = r.improvement_max_W;
  t.improvement_mean_W = r.improvement_mean_W;
  t.fallbacks = r.fallbacks;
  t.objective_sum_W = r.objective_sum_W;
  for (std::size_t c = 0; c < r.cells.size(); ++c) {
    t.torque_Nm[c] = r.cells[c].torque_Nm;
    t.points[c] = r.cells[c].point;
    t.binding[c] = r.cells[c].fell_back ? grid.binding[c] : classify_continuous(pb, c, t.torque_Nm[c], t.points[c]);
    if (r.cells[c].fell_back)
      t.fallback_notes.push_back("SOC " + num(pb.soc_pct[c / pb.speed_rpm.size()]) + " %, " +
                                 num(pb.speed_rpm[c % pb.speed_rpm.size()]) + " rpm: " + r.cells[c].note +
                                 "; grid value kept");
  }
  if (method == RegenMethod::kRefined) return t;

  SmoothTable s = smooth_regen_table(pb, t.torque_Nm, so);
  const double refined_sum = t.objective_sum_W;
  t.method = RegenMethod::kSmooth;
  t.settings["regen.method"] = "smooth";
  t.settings["regen.smooth.solver"] = "Ipopt, exact sparse Hessian";
  t.settings["regen.smooth.lambda_W_per_Nm2"] = num(so.lambda, 17);
  t.settings["regen.smooth.lambda_soc_W_per_Nm2"] = num(so.lambda_soc, 17);
  t.settings["regen.smooth.max_step_Nm"] = num(so.max_step_Nm, 17);
  t.settings["regen.smooth.tolerance"] = num(so.tolerance, 17);
  t.torque_Nm = s.torque_Nm;
  t.points = s.points;
  t.objective_sum_W = s.objective_sum_W;
  t.smooth_loss_rel = refined_sum > 0 ? 1.0 - s.objective_sum_W / refined_sum : 0.0;
  t.max_speed_step_Nm = s.max_speed_step_Nm;
  t.solver_status = s.status + " after " + std::to_string(s.iterations) + " iterations, " +
                    std::to_string(s.pulled_back) + " cells pulled back to admissibility";
  t.solver_log = s.log;
  double sum_imp = 0;
  t.improvement_max_W = -1e300;
  for (std::size_t c = 0; c < t.points.size(); ++c) {
    t.binding[c] = classify_continuous(pb, c, t.torque_Nm[c], t.points[c]);
    const double imp = t.points[c].objective_W - grid.optimum[c].objective_W;
    t.improvement_max_W = std::max(t.improvement_max_W, imp);
    sum_imp += imp;
  }
  t.improvement_mean_W = sum_imp / static_cast<double>(t.points.size());
  return t;
}

}  // namespace cf
