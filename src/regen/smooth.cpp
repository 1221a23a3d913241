#include "regen/smooth.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "core/config.hpp"
#include "core/error.hpp"
#include "plant_rint.h"
#include "regen/refine.hpp"

namespace cf {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Collects Ipopt's output in a string instead of the console.
class StringJournal : public Ipopt::Journal {
 public:
  StringJournal(std::string* out, Ipopt::EJournalLevel level) : Ipopt::Journal("calforge-capture", level), out_(out) {}

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override { *out_ += str; }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* fmt, va_list ap) override {
    char buf[4096];
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    *out_ += buf;
  }
  void FlushBufferImpl() override {}

 private:
  std::string* out_;
};

class SmoothNlp : public Ipopt::TNLP {
 public:
  SmoothNlp(const RegenProblem& pb, const std::vector<double>& start, const SmoothOptions& o)
      : pb_(pb), start_(start), o_(o), ns_(pb.speed_rpm.size()), nk_(pb.soc_pct.size()) {
    const std::size_t n = ns_ * nk_;
    w_.resize(ns_);
    ub_.resize(n);
    for (std::size_t j = 0; j < ns_; ++j) w_[j] = pb.speed_rpm[j] * config::kRpmToRadPerS;
    for (std::size_t k = 0; k < nk_; ++k) {
      battery_.push_back(regen_battery_state(pb.pack, pb.soc_pct[k] * config::kPctToFraction, pb.soc_max_regen));
      for (std::size_t j = 0; j < ns_; ++j)
        ub_[k * ns_ + j] = battery_[k].soc_allows_regen ? gen_torque_max(pb.motor, w_[j]) : 0.0;
    }
    solution_ = start;
  }

  std::vector<double> solution_;
  std::exception_ptr error;
  std::string status;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(ns_ * nk_);
    m = static_cast<Index>(ns_ * nk_ + nk_ * (ns_ - 1));
    nnz_jac = static_cast<Index>(ns_ * nk_ + 2 * nk_ * (ns_ - 1));
    // Exact Hessian of the Lagrangian (lower triangle): the diagonal, the
    // speed-neighbour pairs and, when weighted, the SOC-neighbour pairs.
    nnz_h = static_cast<Index>(ns_ * nk_ + nk_ * (ns_ - 1) + (o_.lambda_soc > 0 ? (nk_ - 1) * ns_ : 0));
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index c = 0; c < n; ++c) {
      xl[c] = 0.0;
      xu[c] = ub_[static_cast<std::size_t>(c)];
    }
    const Index cells = static_cast<Index>(ns_ * nk_);
    for (Index c = 0; c < cells; ++c) {
      gl[c] = -2e19;  // Ipopt's -infinity
      gu[c] = battery_[static_cast<std::size_t>(c) / ns_].p_elec_limit_W;
    }
    for (Index r = cells; r < m; ++r) {
      gl[r] = -o_.max_step_Nm;
      gu[r] = o_.max_step_Nm;
    }
    return true;
  }

  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index c = 0; c < n; ++c)
      x[c] = std::min(start_[static_cast<std::size_t>(c)], ub_[static_cast<std::size_t>(c)]);
    return true;
  }

  // P_stored = V_oc eta I(P_e(tau)) and its first two derivatives for cell
  // c, with I = 2P / (V_oc + sqrt(D)), D = V_oc^2 + 4 R P (I, P charge
  // magnitudes), I' = D^(-1/2), I'' = -2 R D^(-3/2). Signed, as the grid's
  // objective (regen_point.hpp): where the loss exceeds tau w (low speed,
  // high torque) P_e < 0 discharges the pack through R_dis with eta = 1, so
  // the stored power falls below 0 and keeps its slope. (Clipping P_e at 0
  // made the objective flat there while its gradient was not: Ipopt's line
  // search then cycled without end on the Li7 pack at 0 C.) At P_e = 0 the
  // slope steps by the factor eta_b (1 % for Li7) and the curvature by the
  // switch of R: the optimum lies at P_e > 0 wherever regen pays.
  void stored(std::size_t c, double x, double& p, double& dp, double* d2p = nullptr) const {
    const RegenBatteryState& b = battery_[c / ns_];
    const PowerSlope ps = gen_power_and_slope(pb_.motor, x, w_[c % ns_]);
    const bool charging = ps.p_W >= 0.0;
    const double r = (charging ? b.r_chg_ohm : b.r_dis_ohm) + b.r_conn_ohm;
    const double pe = ps.p_W;
    // The Rint kernel (plant_rint.h) at discharge power -P_e, as magnitudes.
    const double d = plant_rint_discriminant(b.voc_V, r, -pe);
    if (!(d > 0.0))  // the motor would drain more than the pack's P_max: not a braking point
      throw std::runtime_error("regen smooth: P_e = " + std::to_string(pe) + " W beyond the pack's power at a cell");
    const double sq = std::sqrt(d);
    const double i = -plant_rint_current_d(b.voc_V, -pe, d);
    const double k = b.voc_V * (charging ? b.eta_coulomb : 1.0);
    p = k * i;
    dp = k / sq * ps.dp_dtau;
    if (d2p) *d2p = k * (-plant_rint_d2i_dp2(r, d) * ps.dp_dtau * ps.dp_dtau + ps.d2p_dtau2 / sq);
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index,
              Index* row, Index* col, Number* v) override {
    return guarded([&] {
      const std::size_t cells = ns_ * nk_;
      std::size_t e = 0;
      if (v == nullptr) {
        for (std::size_t c = 0; c < cells; ++c, ++e) row[e] = col[e] = static_cast<Index>(c);
        for (std::size_t k = 0; k < nk_; ++k)
          for (std::size_t j = 0; j + 1 < ns_; ++j, ++e) {
            row[e] = static_cast<Index>(k * ns_ + j + 1);
            col[e] = static_cast<Index>(k * ns_ + j);
          }
        if (o_.lambda_soc > 0)
          for (std::size_t c = 0; c + ns_ < cells; ++c, ++e) {
            row[e] = static_cast<Index>(c + ns_);
            col[e] = static_cast<Index>(c);
          }
        return;
      }
      for (std::size_t c = 0; c < cells; ++c, ++e) {
        double p, dp, d2p;
        stored(c, x[c], p, dp, &d2p);
        const std::size_t j = c % ns_, k = c / ns_;
        const double speed_nbrs = (j > 0) + (j + 1 < ns_), soc_nbrs = (k > 0) + (k + 1 < nk_);
        const double f2 = -d2p + 2.0 * o_.lambda * speed_nbrs + 2.0 * o_.lambda_soc * soc_nbrs;
        const double g2 = gen_power_and_slope(pb_.motor, x[c], w_[j]).d2p_dtau2;
        v[e] = obj_factor * f2 + lambda[c] * g2;
      }
      for (std::size_t k = 0; k < nk_; ++k)
        for (std::size_t j = 0; j + 1 < ns_; ++j, ++e) v[e] = obj_factor * (-2.0 * o_.lambda);
      if (o_.lambda_soc > 0)
        for (std::size_t c = 0; c + ns_ < cells; ++c, ++e) v[e] = obj_factor * (-2.0 * o_.lambda_soc);
    });
  }

  template <class F>
  bool guarded(F&& f) {
    try {
      f();
      return true;
    } catch (...) {  // no exception may cross Ipopt's C++/Fortran frames
      if (!error) error = std::current_exception();
      return false;
    }
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    return guarded([&] {
      double f = 0;
      for (Index c = 0; c < n; ++c) {
        double p, dp;
        stored(static_cast<std::size_t>(c), x[c], p, dp);
        f -= p;
      }
      for (std::size_t k = 0; k < nk_; ++k)
        for (std::size_t j = 0; j + 1 < ns_; ++j) {
          const double d = x[k * ns_ + j + 1] - x[k * ns_ + j];
          f += o_.lambda * d * d;
        }
      for (std::size_t k = 0; k + 1 < nk_; ++k)
        for (std::size_t j = 0; j < ns_; ++j) {
          const double d = x[(k + 1) * ns_ + j] - x[k * ns_ + j];
          f += o_.lambda_soc * d * d;
        }
      obj = f;
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    return guarded([&] {
      for (Index c = 0; c < n; ++c) {
        double p, dp;
        stored(static_cast<std::size_t>(c), x[c], p, dp);
        g[c] = -dp;
      }
      for (std::size_t k = 0; k < nk_; ++k)
        for (std::size_t j = 0; j + 1 < ns_; ++j) {
          const std::size_t a = k * ns_ + j, b = a + 1;
          const double d = 2.0 * o_.lambda * (x[b] - x[a]);
          g[b] += d;
          g[a] -= d;
        }
      for (std::size_t k = 0; k + 1 < nk_; ++k)
        for (std::size_t j = 0; j < ns_; ++j) {
          const std::size_t a = k * ns_ + j, b = a + ns_;
          const double d = 2.0 * o_.lambda_soc * (x[b] - x[a]);
          g[b] += d;
          g[a] -= d;
        }
    });
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    return guarded([&] {
      const std::size_t cells = ns_ * nk_;
      for (std::size_t c = 0; c < cells; ++c) g[c] = gen_electrical_power(pb_.motor, x[c], w_[c % ns_]);
      std::size_t r = cells;
      for (std::size_t k = 0; k < nk_; ++k)
        for (std::size_t j = 0; j + 1 < ns_; ++j, ++r) g[r] = x[k * ns_ + j + 1] - x[k * ns_ + j];
    });
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col, Number* v) override {
    return guarded([&] {
      const std::size_t cells = ns_ * nk_;
      std::size_t e = 0, r = cells;
      if (v == nullptr) {
        for (std::size_t c = 0; c < cells; ++c, ++e) {
          row[e] = static_cast<Index>(c);
          col[e] = static_cast<Index>(c);
        }
        for (std::size_t k = 0; k < nk_; ++k)
          for (std::size_t j = 0; j + 1 < ns_; ++j, ++r) {
            row[e] = static_cast<Index>(r);
            col[e++] = static_cast<Index>(k * ns_ + j + 1);
            row[e] = static_cast<Index>(r);
            col[e++] = static_cast<Index>(k * ns_ + j);
          }
        return;
      }
      for (std::size_t c = 0; c < cells; ++c) v[e++] = gen_power_and_slope(pb_.motor, x[c], w_[c % ns_]).dp_dtau;
      for (std::size_t k = 0; k < nk_; ++k)
        for (std::size_t j = 0; j + 1 < ns_; ++j) {
          v[e++] = 1.0;
          v[e++] = -1.0;
        }
    });
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution_.assign(x, x + n);
  }

 private:
  const RegenProblem& pb_;
  const std::vector<double>& start_;
  SmoothOptions o_;
  std::size_t ns_, nk_;
  std::vector<double> w_, ub_;
  std::vector<RegenBatteryState> battery_;
};

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "solve succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction becomes too small";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum iterations exceeded";
    case Ipopt::Restoration_Failed: return "restoration failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "maximum CPU time exceeded";
    case Ipopt::User_Requested_Stop: return "user requested stop";
    case Ipopt::Invalid_Number_Detected: return "invalid number detected";
    default: return "failed";
  }
}

}  // namespace

SmoothTable smooth_regen_table(const RegenProblem& pb, const std::vector<double>& start, const SmoothOptions& o) {
  SmoothTable t;
  Ipopt::SmartPtr<SmoothNlp> nlp = new SmoothNlp(pb, start, o);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);  // nothing on the console
  app->Options()->SetStringValue("sb", "yes");         // no banner
  app->Options()->SetNumericValue("tol", o.tolerance);
  app->Options()->SetIntegerValue("max_iter", o.max_iterations);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  // The objective is only piecewise smooth: P_e(tau) interpolates the loss
  // map linearly in torque, so its slope jumps at the map's torque
  // breakpoints, and an optimum may sit on such a kink, where the dual
  // infeasibility cannot vanish. The Li7 pack at 0 C does that at 95 % SOC
  // below 800 rpm: the objective settles to 8 digits in 13 iterations, then
  // 3000 iterations cycle at dual infeasibility 0.14 while a few cells move
  // by 2 N*m along a ridge flat to 1e-8 of the objective. Stop there as
  // "acceptable" once the objective has moved by less than 1e-8 (relative)
  // for 25 iterations with the iterate feasible and complementary. A smooth
  // problem still ends by tol first (both shipped configs at 25 C: 23
  // iterations, "optimal", tables unchanged).
  app->Options()->SetNumericValue("acceptable_tol", 1e6);
  app->Options()->SetNumericValue("acceptable_obj_change_tol", 1e-8);
  app->Options()->SetNumericValue("acceptable_constr_viol_tol", 1e-9);
  app->Options()->SetNumericValue("acceptable_compl_inf_tol", 1e-6);
  app->Options()->SetIntegerValue("acceptable_iter", 25);
  // Keep the iterates inside the original bounds and constraint limits (by
  // default Ipopt relaxes them by 1e-8 relative), so the table it returns
  // needs no correction.
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("honor_original_bounds", "yes");
  if (app->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt: initialisation failed");
  Ipopt::SmartPtr<Ipopt::Journal> capture =
      new StringJournal(&t.log, o.verbose ? Ipopt::J_ITERSUMMARY : Ipopt::J_SUMMARY);
  app->Jnlst()->AddJournal(capture);
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  if (nlp->error) std::rethrow_exception(nlp->error);
  t.status = status_name(st);
  if (Ipopt::IsValid(app->Statistics())) t.iterations = app->Statistics()->IterationCount();
  if (st != Ipopt::Solve_Succeeded && st != Ipopt::Solved_To_Acceptable_Level) {
    if (o.verbose) std::fputs(t.log.c_str(), stderr);  // the iterations that failed, for the user who asked
    throw UserError("regen --method smooth", std::string("Ipopt did not converge: ") + t.status + " after " +
                                                 std::to_string(t.iterations) + " iterations");
  }

  const std::size_t ns = pb.speed_rpm.size(), n = nlp->solution_.size();
  t.torque_Nm = nlp->solution_;
  t.points.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    const std::size_t k = c / ns, j = c % ns;
    const double w = pb.speed_rpm[j] * config::kRpmToRadPerS;
    const RegenBatteryState b = regen_battery_state(pb.pack, pb.soc_pct[k] * config::kPctToFraction, pb.soc_max_regen);
    const double tmax = gen_torque_max(pb.motor, w);
    auto eval = [&](double tau) { return evaluate_regen_point(b, tau, tmax, gen_electrical_power(pb.motor, tau, w)); };
    double x = std::clamp(t.torque_Nm[c], 0.0, b.soc_allows_regen ? tmax : 0.0);
    RegenPoint p = eval(x);
    if (p.violations != 0) {
      double good = 0.0, bad = x;  // tau = 0 is always admissible
      for (int it = 0; it < 80 && bad - good > 1e-13; ++it) {
        const double mid = 0.5 * (good + bad);
        (eval(mid).violations == 0 ? good : bad) = mid;
      }
      x = good;
      p = eval(x);
      ++t.pulled_back;
    }
    t.torque_Nm[c] = x;
    t.points[c] = p;
    t.objective_sum_W += p.objective_W;
    t.stored_sum_W += p.p_stored_W;
    if (j > 0) t.max_speed_step_Nm = std::max(t.max_speed_step_Nm, std::fabs(x - t.torque_Nm[c - 1]));
  }
  return t;
}

}  // namespace cf
