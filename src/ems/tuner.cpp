#include "ems/tuner.hpp"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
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
  r.p_re_hi_kW = 0.001 * m.genset.power_max_W;
  r.on_time_hi_s = m.config.tune.min_on_time_max_s;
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

TuneTerms TuneObjective::terms_of(const EmsResult& r, std::size_t k, bool stateful) const {
  const TuneWeights w = m_->config.tune.weights(stateful);
  const TuneRun& run = runs_[k];
  TuneTerms o;
  const double steps = static_cast<double>(run.profile.steps.size());
  o.fuel = r.fuel_soc_corrected_g / run.fuel_ref_g;
  o.soc_variance = w.soc_variance * 1e4 * r.soc_std * r.soc_std / run.soc_var_ref_pct2;
  o.window = w.window * r.time_outside_window_s / r.duration_s;
  o.soc_end = w.soc_end * std::max(0.0, std::fabs(r.soc_end - run.soc0) - w.soc_end_tolerance) / w.soc_end_tolerance;
  o.current = w.current * static_cast<double>(r.unmet_steps + r.curtailed_steps) / steps;
  return o;
}

TuneTerms TuneObjective::terms(const FuzzySystem& f, std::size_t k) const {
  const ScooterModel& m = *m_;
  FuzzyStrategy s{FuzzyMap(f), m.genset.power_min_W, m.genset.power_max_W};
  return terms_of(simulate_ems_with(m, runs_[k].profile, s, runs_[k].soc0), k, false);
}

TuneTerms TuneObjective::terms(const FuzzyStateSystem& z, std::size_t k) const {
  FuzzyStateStrategy s(z, runs_[k].profile.dt_s);
  return terms_of(simulate_ems_with(*m_, runs_[k].profile, s, runs_[k].soc0), k, true);
}

double TuneObjective::operator()(const FuzzySystem& f) const {
  double sum = 0;
  for (std::size_t k = 0; k < runs_.size(); ++k) sum += terms(f, k).total();
  return sum;
}

double TuneObjective::operator()(const FuzzyStateSystem& z) const {
  double sum = 0;
  for (std::size_t k = 0; k < runs_.size(); ++k) sum += terms(z, k).total();
  return sum;
}

std::vector<double> tune_state_params_of(const FuzzyStateSystem& z, const TuneRanges& r, const ScooterModel& m) {
  std::vector<double> x = tune_params_of(z.engine(false), r);
  auto share = [&](const char* key, double v, double hi) {
    if (!(v >= 0 && v <= hi))
      throw UserError("tune", m.name + ": fuzzy_state." + key + " = " + num(v) + " lies outside the stateful tuner's range 0 .. " +
                                  num(hi) + " (the generator's largest power, kW; [tune] min_on_time_max_s, s)");
    return v / hi;
  };
  x.push_back(share("p_start_kW", z.p_start_kW, r.p_re_hi_kW));
  x.push_back(share("p_stop_kW", z.p_stop_kW, r.p_re_hi_kW));
  x.push_back(share("min_on_time_s", z.min_on_time_s, r.on_time_hi_s));
  return x;
}

FuzzyStateSystem tune_state_system_of(const std::vector<double>& x, const FuzzyStateSystem& rules_from,
                                      const TuneRanges& r, const ScooterModel&) {
  const FuzzySystem e = tune_system_of(x, rules_from.engine(false), r);
  FuzzyStateSystem z = rules_from;
  z.soc_peaks_pct = e.soc_peaks_pct;
  z.pm_peaks_kW = e.pm_peaks_kW;
  z.singletons_kW = e.singletons_kW;
  z.p_start_kW = x[kTuneParams] * r.p_re_hi_kW;
  z.p_stop_kW = x[kTuneParams + 1] * r.p_re_hi_kW;
  z.min_on_time_s = x[kTuneParams + 2] * r.on_time_hi_s;
  return z;
}

TuneBox tune_state_box() {
  TuneBox b = tune_box();
  b.lower.insert(b.lower.end(), 3, 0.0);
  b.upper.insert(b.upper.end(), 3, 1.0);
  return b;
}

namespace {

// The objective of a point of the search space: the reals x (in the box) and
// the consequents. Called from several threads at once: it must not share
// mutable state.
using SearchObjective = std::function<double(const std::vector<double>& x, const std::vector<int>& rules)>;

struct Shared {
  const SearchObjective* objective = nullptr;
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
                 Shared& shared, const std::vector<int>& rules, int& count, bool& time_cap) {
  NloptProblem problem(alg, static_cast<unsigned>(x.size()));
  nlopt_opt opt = problem.handle();
  nlopt_set_lower_bounds(opt, box.lower.data());
  nlopt_set_upper_bounds(opt, box.upper.data());
  int stage_count = 0;
  problem.set_min_objective([&](unsigned n, const double* p, double*) {  // derivative-free algorithms only
    const std::vector<double> v(p, p + n);
    const double f = (*shared.objective)(v, rules);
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

// The discrete pass: coordinate descent over the consequents in a fixed
// order, each tried at every other output index 0 .. choices-1 (ascending)
// and moved to the best only when the objective falls strictly. f_now is the
// objective at (x, rules); returns the objective, counts evaluations and moves.
double rule_pass(const std::vector<double>& x, int choices, int sweeps, std::vector<int>& rules, double f_now,
                 Shared& shared, int& count, int& changed) {
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    int moved = 0;
    for (std::size_t r = 0; r < rules.size(); ++r) {
      const int keep = rules[r];
      int best = keep;
      double best_f = f_now;
      for (int c = 0; c < choices; ++c) {
        if (c == keep) continue;
        rules[r] = c;
        const double v = (*shared.objective)(x, rules);
        ++count;
        note_evaluation(shared, v);
        if (v < best_f) {
          best_f = v;
          best = c;
        }
      }
      rules[r] = best;
      if (best != keep) {
        f_now = best_f;
        ++moved;
      }
    }
    changed += moved;
    if (moved == 0) break;
  }
  return f_now;
}

// The search of ems/tuner.hpp over any system: per seeded start a global
// stage, a local one, the discrete pass (and a local stage again if it moved
// any consequent); the best start wins, ties to the lower index.
// objective_default: the config's system's value, evaluated by the caller on
// that exact system (x_default is its parameter vector, which maps back only
// to within rounding).
TuneStats search(const TuneParams& t, const TuneBox& box, const std::vector<double>& x_default,
                 const std::vector<int>& rules_default, int choices, const SearchObjective& objective,
                 double objective_default, const TuneOptions& o, const char* bar) {
  const nlopt_algorithm galg = algorithm_of(t.global_algorithm), lalg = algorithm_of(t.local_algorithm);
  TuneStats res;
  res.seed = o.seed;
  res.objective_default = objective_default;
  Shared shared;
  shared.objective = &objective;
  // The nominal budget: every start's global and local stages and its rule
  // sweeps (a time cap ends stages early; a second local stage after a rule
  // change runs past it, the bar then stays full).
  const std::size_t budget =
      static_cast<std::size_t>(t.starts) *
      (static_cast<std::size_t>(t.global_evaluations + t.local_evaluations) +
       static_cast<std::size_t>(t.rule_sweeps) * rules_default.size() * static_cast<std::size_t>(choices - 1));
  std::optional<Progress> progress;
  if (o.progress != ProgressMode::kOff) progress.emplace(bar, budget, o.progress);
  shared.progress = progress ? &*progress : nullptr;

  const std::size_t n = x_default.size();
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
          for (std::size_t i = 0; i < n; ++i)
            x[i] = box.lower[i] + (box.upper[i] - box.lower[i]) * std::generate_canonical<double, 53>(rng);
        }
        std::vector<int> rules = rules_default;  // this start's consequents (the discrete pass moves them)
        st.objective_start = objective(x, rules);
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
          f = objective(x, rules);
          f = rule_pass(x, choices, t.rule_sweeps, rules, f, shared, st.evaluations_rules, st.rules_changed);
          if (st.rules_changed > 0 && t.local_evaluations > 0) {
            std::vector<double> x2 = x;
            const double f2 = run_stage(lalg, box, x2, t.local_evaluations, t.time_cap_s, shared, rules,
                                        st.evaluations_local, st.time_cap_local);
            if (f2 < f) x = x2;
          }
        }
        st.objective_final = objective(x, rules);
        st.x = std::move(x);
        st.rules = std::move(rules);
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

  std::size_t best = 0;
  for (std::size_t j = 1; j < res.starts.size(); ++j)
    if (res.starts[j].objective_final < res.starts[best].objective_final) best = j;
  res.best_start = static_cast<int>(best);
  res.objective_tuned = res.starts[best].objective_final;
  for (const auto& st : res.starts) {
    res.evaluations += st.evaluations_global + st.evaluations_local + st.evaluations_rules;
    res.time_cap_hit = res.time_cap_hit || st.time_cap_global || st.time_cap_local;
  }
  return res;  // wall_s: the caller's, which counts the runs' preparation too
}

}  // namespace

namespace {

// Either tuner: the search from the config's system z0 (its parameter vector
// x0 and consequents rules0) over `box`, where system(x, rules) is the system
// a point stands for; the result holds the best start's system. The wall
// time counts the runs' preparation too.
template <class Result, class System, class MakeSystem>
Result tune_system(const ScooterModel& m, const TuneOptions& o, const TuneBox& box, const System& z0,
                   const std::vector<double>& x0, const std::vector<int>& rules0, const MakeSystem& system,
                   const char* bar) {
  const auto t0 = std::chrono::steady_clock::now();
  const TuneObjective objective(m, m.config.tune.training);
  const SearchObjective obj = [&](const std::vector<double>& x, const std::vector<int>& rules) {
    return objective(system(x, rules));
  };
  Result res;
  static_cast<TuneStats&>(res) =
      search(m.config.tune, box, x0, rules0, static_cast<int>(kO), obj, objective(z0), o, bar);
  const TuneStart& b = res.starts[static_cast<std::size_t>(res.best_start)];
  res.tuned = system(b.x, b.rules);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace

TuneResult tune_fuzzy(const ScooterModel& m, const TuneOptions& o) {
  const TuneRanges ranges = tune_ranges(m);
  const std::vector<int> rules0(m.fuzzy.rules.begin(), m.fuzzy.rules.end());
  auto system = [&](const std::vector<double>& x, const std::vector<int>& rules) {
    FuzzySystem f = tune_system_of(x, m.fuzzy, ranges);
    std::copy(rules.begin(), rules.end(), f.rules.begin());
    return f;
  };
  return tune_system<TuneResult>(m, o, tune_box(), m.fuzzy, tune_params_of(m.fuzzy, ranges), rules0, system, "tune");
}

TuneStateResult tune_fuzzy_state(const ScooterModel& m, const TuneOptions& o) {
  const TuneRanges ranges = tune_ranges(m);
  const FuzzyStateSystem& z0 = m.fuzzy_state;
  std::vector<int> rules0(z0.rules_off.begin(), z0.rules_off.end());
  rules0.insert(rules0.end(), z0.rules_on.begin(), z0.rules_on.end());
  auto system = [&](const std::vector<double>& x, const std::vector<int>& rules) {
    FuzzyStateSystem z = tune_state_system_of(x, z0, ranges, m);
    std::copy(rules.begin(), rules.begin() + kFuzzyRules, z.rules_off.begin());
    std::copy(rules.begin() + kFuzzyRules, rules.end(), z.rules_on.begin());
    return z;
  };
  return tune_system<TuneStateResult>(m, o, tune_state_box(), z0, tune_state_params_of(z0, ranges, m), rules0, system,
                                      "tune_state");
}

std::string TuneStats::report(const std::string& what) const {
  std::ostringstream o;
  o << what << ": objective " << num(objective_default, 8) << " (config's system) -> " << num(objective_tuned, 8)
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
