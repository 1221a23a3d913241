#include "ems/tuner.hpp"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "core/format.hpp"
#include "core/nlopt_problem.hpp"
#include "core/progress.hpp"
#include "ems/report.hpp"

namespace cf {

namespace {
constexpr std::size_t kS = kFuzzySocSets, kP = kFuzzyPmSets, kO = kFuzzyOutputs;

nlopt_algorithm algorithm_of(const std::string& name) {
  if (name == "GN_CRS2_LM") return NLOPT_GN_CRS2_LM;
  if (name == "GN_ISRES") return NLOPT_GN_ISRES;
  if (name == "GN_ESCH") return NLOPT_GN_ESCH;
  if (name == "LN_BOBYQA") return NLOPT_LN_BOBYQA;
  if (name == "LN_SBPLX") return NLOPT_LN_SBPLX;
  throw UserError("tune", "algorithm \"" + name + "\": unknown (GN_CRS2_LM, GN_ISRES, GN_ESCH, LN_BOBYQA, LN_SBPLX)");
}

// The n + 1 gap weights of n increasing values in [lo, hi], scaled so the largest is 1.
std::vector<double> block_weights(const double* v, std::size_t n, double lo, double hi, const char* what) {
  std::vector<double> g(n + 1);
  g[0] = v[0] - lo;
  for (std::size_t i = 1; i < n; ++i) g[i] = v[i] - v[i - 1];
  g[n] = hi - v[n - 1];
  const double gmax = *std::max_element(g.begin(), g.end());
  bool ok = gmax > 0;
  for (std::size_t i = 0; i <= n && ok; ++i) {
    g[i] /= gmax;
    ok = g[i] >= (i == 0 || i == n ? 0.0 : kTuneGapMin);
  }
  if (!ok)
    throw UserError("tune", std::string("the config's ") + what + " do not fit the tuner's range " + num(lo) + " .. " +
                                num(hi) + " with inner gaps >= " + num(kTuneGapMin) +
                                " x the largest gap (see ems/tuner.hpp; [tune] pm_peak_min_kW / pm_peak_max_kW)");
  return g;
}

void block_values(const double* x, std::size_t n, double lo, double hi, double* v) {
  double sum = 0;
  for (std::size_t i = 0; i <= n; ++i) sum += x[i];
  double acc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    acc += x[i];
    v[i] = lo + (hi - lo) * (acc / sum);
  }
}

constexpr std::size_t kOffPw = kS + 1, kOffOw = kS + 1 + kP + 1;  // the weight blocks' offsets
}  // namespace

TuneRanges tune_ranges(const ScooterModel& m) {
  TuneRanges r;
  r.soc_lo_pct = 100.0 * m.battery.soc_min;
  r.soc_hi_pct = 100.0 * m.battery.soc_max;
  r.pm_lo_kW = 0.001 * m.config.tune.pm_peak_min_W;
  r.pm_hi_kW = 0.001 * m.config.tune.pm_peak_max_W;
  r.y_lo_kW = r.pm_lo_kW - 0.001 * m.genset.power_max_W;
  r.y_hi_kW = r.pm_hi_kW;
  return r;
}

TuneBox tune_box() {
  TuneBox b;
  b.lower.assign(kTuneParams, kTuneGapMin);
  b.upper.assign(kTuneParams, 1.0);
  for (std::size_t end : {std::size_t{0}, kS, kOffPw, kOffPw + kP, kOffOw, kOffOw + kO}) b.lower[end] = 0.0;
  return b;
}

std::vector<double> tune_params_of(const FuzzySystem& f, const TuneRanges& r) {
  std::vector<double> x;
  x.reserve(kTuneParams);
  for (const auto& w : {block_weights(f.soc_peaks_pct.data(), kS, r.soc_lo_pct, r.soc_hi_pct, "SOC peaks"),
                        block_weights(f.pm_peaks_kW.data(), kP, r.pm_lo_kW, r.pm_hi_kW, "P_m peaks"),
                        block_weights(f.singletons_kW.data(), kO, r.y_lo_kW, r.y_hi_kW, "singletons")})
    x.insert(x.end(), w.begin(), w.end());
  return x;
}

FuzzySystem tune_system_of(const std::vector<double>& x, const FuzzySystem& rules_from, const TuneRanges& r) {
  FuzzySystem f = rules_from;
  block_values(x.data(), kS, r.soc_lo_pct, r.soc_hi_pct, f.soc_peaks_pct.data());
  block_values(x.data() + kOffPw, kP, r.pm_lo_kW, r.pm_hi_kW, f.pm_peaks_kW.data());
  block_values(x.data() + kOffOw, kO, r.y_lo_kW, r.y_hi_kW, f.singletons_kW.data());
  return f;
}

std::string tune_run_label(const TuneRunParams& r) {
  const std::string stem = std::filesystem::path(r.cycle).stem().string();
  return std::to_string(r.repeat) + " x " + stem + ", grade " + num(r.grade_pct) + " %, SOC0 " + num(100 * r.soc0) + " %" +
         (r.cap_envelope ? ", motor envelope capped" : "");
}

EmsDemandProfile make_tune_run_profile(const ScooterModel& m, const TuneRunParams& r) {
  check_soc0(m, r.soc0);
  return make_ems_profile(m, EmsRunSpec{r.cycle, r.repeat, r.grade_pct, r.soc0, m.config.ems.dt_s, r.cap_envelope});
}

TuneObjective::TuneObjective(const ScooterModel& m, const std::vector<TuneRunParams>& runs) : m_(&m) {
  const TuneParams& t = m.config.tune;
  for (const auto& rp : runs) {
    TuneRun r;
    r.label = tune_run_label(rp);
    r.profile = make_tune_run_profile(m, rp);
    r.soc0 = rp.soc0;
    const EmsResult d = simulate_ems(m, r.profile, StrategyKind::fuzzy, r.soc0);
    const double var_d = 1e4 * d.soc_std * d.soc_std;  // %^2
    r.fuel_ref_g = t.fuel_ref_g ? *t.fuel_ref_g : d.fuel_soc_corrected_g;
    r.soc_var_ref_pct2 = t.soc_var_ref_pct2 ? *t.soc_var_ref_pct2 : var_d;
    if (!(r.fuel_ref_g > 0) || !(r.soc_var_ref_pct2 > 0))
      throw UserError("tune", "run " + r.label + ": the default system's SOC-corrected fuel " + num(r.fuel_ref_g) +
                                  " g or SOC variance " + num(r.soc_var_ref_pct2) +
                                  " %^2 is not > 0: give tune.fuel_ref_g and tune.soc_variance_ref_pct2");
    runs_.push_back(std::move(r));
  }
}

TuneTerms TuneObjective::terms(const FuzzySystem& f, std::size_t k) const {
  const ScooterModel& m = *m_;
  const TuneParams& t = m.config.tune;
  const TuneRun& run = runs_[k];
  FuzzyStrategy s{FuzzyMap(f), m.genset.power_min_W, m.genset.power_max_W};
  const EmsResult r = simulate_ems_with(m, run.profile, s, run.soc0);
  TuneTerms o;
  const double steps = static_cast<double>(run.profile.steps.size());
  o.fuel = r.fuel_soc_corrected_g / run.fuel_ref_g;
  o.soc_variance = t.weight_soc_variance * 1e4 * r.soc_std * r.soc_std / run.soc_var_ref_pct2;
  o.window = t.weight_window * r.time_outside_window_s / r.duration_s;
  o.soc_end = t.weight_soc_end * std::max(0.0, std::fabs(r.soc_end - run.soc0) - t.soc_end_tolerance) / t.soc_end_tolerance;
  o.current = t.weight_current * static_cast<double>(r.unmet_steps + r.curtailed_steps) / steps;
  return o;
}

double TuneObjective::operator()(const FuzzySystem& f) const {
  double sum = 0;
  for (std::size_t k = 0; k < runs_.size(); ++k) sum += terms(f, k).total();
  return sum;
}

namespace {

struct Shared {
  const TuneObjective* objective = nullptr;
  TuneRanges ranges;
  std::atomic<int> evaluations{0};
  std::mutex mu;
  double best = INFINITY;
  Progress* progress = nullptr;  // evaluations against the nominal budget (none: nullptr)
};

// One more evaluation with value f: counted, and shown with the best so far.
void note_evaluation(Shared& shared, double f) {
  ++shared.evaluations;
  if (shared.progress == nullptr) return;
  double best;
  {
    std::lock_guard<std::mutex> lock(shared.mu);
    shared.best = std::min(shared.best, f);
    best = shared.best;
  }
  shared.progress->tick("best objective " + num(best, 6));
}

// One NLopt stage from x (in place); returns the best value. An exception of
// the objective (a simulation that throws) ends the stage and is rethrown
// here, the NLopt handle freed (core/nlopt_problem.hpp).
double run_stage(nlopt_algorithm alg, const TuneBox& box, std::vector<double>& x, int evals, double time_cap_s,
                 Shared& shared, const FuzzySystem& rules, int& count, bool& time_cap) {
  NloptProblem problem(alg, static_cast<unsigned>(x.size()));
  nlopt_opt opt = problem.handle();
  nlopt_set_lower_bounds(opt, box.lower.data());
  nlopt_set_upper_bounds(opt, box.upper.data());
  int stage_count = 0;
  problem.set_min_objective([&](unsigned n, const double* p, double*) {  // derivative-free algorithms only
    const std::vector<double> v(p, p + n);
    const double f = (*shared.objective)(tune_system_of(v, rules, shared.ranges));
    ++stage_count;
    note_evaluation(shared, f);
    return f;
  });
  nlopt_set_maxeval(opt, evals);
  nlopt_set_maxtime(opt, time_cap_s);
  if (alg == NLOPT_LN_BOBYQA || alg == NLOPT_LN_SBPLX) {
    nlopt_set_xtol_rel(opt, 1e-7);
    // Initial steps: a tenth of each box width.
    std::vector<double> dx(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) dx[i] = 0.1 * (box.upper[i] - box.lower[i]);
    nlopt_set_initial_step(opt, dx.data());
  }
  double f = INFINITY;
  const nlopt_result rc = problem.optimize(x.data(), &f);
  count += stage_count;
  time_cap = time_cap || rc == NLOPT_MAXTIME_REACHED;
  if (rc < 0 && rc != NLOPT_ROUNDOFF_LIMITED && rc != NLOPT_FORCED_STOP)
    throw UserError("tune", "NLopt failed with code " + std::to_string(static_cast<int>(rc)));
  return f;
}

// The discrete pass: coordinate descent over the 42 consequents in a fixed
// order, each tried at every other singleton index (ascending) and moved to
// the best only when the objective falls strictly. f (in/out) is evaluated at
// the reals x; returns the objective, counts evaluations and moves.
double rule_pass(const TuneObjective& objective, const std::vector<double>& x, const TuneRanges& ranges, int sweeps,
                 FuzzySystem& rules, double f_now, Shared& shared, int& count, int& changed) {
  FuzzySystem f = tune_system_of(x, rules, ranges);
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    int moved = 0;
    for (std::size_t r = 0; r < kFuzzyRules; ++r) {
      const int keep = f.rules[r];
      int best = keep;
      double best_f = f_now;
      for (int c = 0; c < static_cast<int>(kO); ++c) {
        if (c == keep) continue;
        f.rules[r] = c;
        const double v = objective(f);
        ++count;
        note_evaluation(shared, v);
        if (v < best_f) {
          best_f = v;
          best = c;
        }
      }
      f.rules[r] = best;
      if (best != keep) {
        f_now = best_f;
        ++moved;
      }
    }
    changed += moved;
    if (moved == 0) break;
  }
  rules.rules = f.rules;
  return f_now;
}

}  // namespace

TuneResult tune_fuzzy(const ScooterModel& m, const TuneOptions& o) {
  const TuneParams& t = m.config.tune;
  const nlopt_algorithm galg = algorithm_of(t.global_algorithm), lalg = algorithm_of(t.local_algorithm);
  const auto t0 = std::chrono::steady_clock::now();
  const TuneObjective objective(m, t.training);
  const TuneBox box = tune_box();
  TuneResult res;
  res.seed = o.seed;
  res.objective_default = objective(m.fuzzy);
  Shared shared;
  shared.objective = &objective;
  shared.ranges = tune_ranges(m);
  // The nominal budget: every start's global and local stages and its rule
  // sweeps (a time cap ends stages early; a second local stage after a rule
  // change runs past it, the bar then stays full).
  const std::size_t budget =
      static_cast<std::size_t>(t.starts) *
      static_cast<std::size_t>(t.global_evaluations + t.local_evaluations +
                               t.rule_sweeps * static_cast<int>(kFuzzyRules * (kO - 1)));
  std::optional<Progress> progress;
  if (o.progress != ProgressMode::kOff) progress.emplace("tune", budget, o.progress);
  shared.progress = progress ? &*progress : nullptr;

  const std::vector<double> x_default = tune_params_of(m.fuzzy, shared.ranges);
  res.starts.resize(static_cast<std::size_t>(t.starts));
  std::atomic<int> next{0};
  std::mutex err_mu;
  std::string error;
  auto worker = [&] {
    for (;;) {
      const int j = next++;
      if (j >= t.starts) return;
      try {
        TuneStart& st = res.starts[static_cast<std::size_t>(j)];
        st.index = j;
        st.seed = o.seed + static_cast<unsigned>(j);
        std::vector<double> x = x_default;
        if (j > 0) {
          std::mt19937_64 rng(st.seed);
          for (std::size_t i = 0; i < kTuneParams; ++i)
            x[i] = box.lower[i] + (box.upper[i] - box.lower[i]) * std::generate_canonical<double, 53>(rng);
        }
        FuzzySystem rules = m.fuzzy;  // this start's rule table (the discrete pass moves it)
        st.objective_start = objective(tune_system_of(x, rules, shared.ranges));
        nlopt_srand(st.seed);  // NLopt's generator is thread-local: this start's stream is its own
        double f = st.objective_start;
        if (t.global_evaluations > 0)
          f = run_stage(galg, box, x, t.global_evaluations, t.time_cap_s, shared, rules, st.evaluations_global,
                        st.time_cap_global);
        st.objective_global = f;
        if (t.local_evaluations > 0)
          f = run_stage(lalg, box, x, t.local_evaluations, t.time_cap_s, shared, rules, st.evaluations_local,
                        st.time_cap_local);
        st.objective_local = f;
        if (t.rule_sweeps > 0) {
          // NLopt returns its best point; evaluate it again so the pass starts from the exact value.
          f = objective(tune_system_of(x, rules, shared.ranges));
          f = rule_pass(objective, x, shared.ranges, t.rule_sweeps, rules, f, shared, st.evaluations_rules,
                        st.rules_changed);
          if (st.rules_changed > 0 && t.local_evaluations > 0) {
            std::vector<double> x2 = x;
            const double f2 = run_stage(lalg, box, x2, t.local_evaluations, t.time_cap_s, shared, rules,
                                        st.evaluations_local, st.time_cap_local);
            if (f2 < f) x = x2;
          }
        }
        st.system = tune_system_of(x, rules, shared.ranges);
        st.objective_final = objective(st.system);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(err_mu);
        if (error.empty()) error = e.what();
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  const unsigned jobs = std::max(1u, std::min(o.jobs, static_cast<unsigned>(t.starts)));
  for (unsigned k = 0; k < jobs; ++k) threads.emplace_back(worker);
  for (auto& th : threads) th.join();
  progress.reset();  // ends the bar before anything else is printed
  if (!error.empty()) throw UserError("tune", error);

  // The best start; ties go to the lower index (deterministic).
  std::size_t best = 0;
  for (std::size_t j = 1; j < res.starts.size(); ++j)
    if (res.starts[j].objective_final < res.starts[best].objective_final) best = j;
  res.best_start = static_cast<int>(best);
  res.tuned = res.starts[best].system;
  res.objective_tuned = res.starts[best].objective_final;
  for (const auto& st : res.starts) {
    res.evaluations += st.evaluations_global + st.evaluations_local + st.evaluations_rules;
    res.time_cap_hit = res.time_cap_hit || st.time_cap_global || st.time_cap_local;
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::string TuneResult::report() const {
  std::ostringstream o;
  o << "tune: objective " << num(objective_default, 8) << " (config's system) -> " << num(objective_tuned, 8)
    << " (start " << best_start << "), " << evaluations << " evaluations, seed " << seed << ", " << num(wall_s, 3)
    << " s wall\n";
  for (const auto& s : starts)
    o << "  start " << s.index << " (seed " << s.seed << "): " << num(s.objective_start, 8) << " -> global "
      << num(s.objective_global, 8) << " (" << s.evaluations_global << " evaluations"
      << (s.time_cap_global ? ", ended by the TIME CAP" : "") << ") -> local " << num(s.objective_local, 8)
      << " -> rule pass " << s.rules_changed << " consequents moved (" << s.evaluations_rules
      << " evaluations) -> final " << num(s.objective_final, 8) << " (local: " << s.evaluations_local
      << " evaluations" << (s.time_cap_local ? ", ended by the TIME CAP" : "") << ")\n";
  if (time_cap_hit)
    o << "  WARNING: the time cap, not the evaluation budget, ended at least one stage: this result is not "
         "reproducible (raise tune.time_cap_s)\n";
  return o.str();
}

}  // namespace cf
