#include "ems/tuner.hpp"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "core/format.hpp"
#include "ems/report.hpp"

namespace cf {

namespace {
constexpr std::size_t kS = kFuzzySocSets, kP = kFuzzyPmSets, kO = kFuzzyOutputs;
constexpr std::size_t kOffP = kS, kOffO = kS + kP;

nlopt_algorithm algorithm_of(const std::string& name) {
  if (name == "GN_CRS2_LM") return NLOPT_GN_CRS2_LM;
  if (name == "GN_ISRES") return NLOPT_GN_ISRES;
  if (name == "GN_ESCH") return NLOPT_GN_ESCH;
  if (name == "LN_BOBYQA") return NLOPT_LN_BOBYQA;
  if (name == "LN_SBPLX") return NLOPT_LN_SBPLX;
  throw UserError("tune", "algorithm \"" + name + "\": unknown (GN_CRS2_LM, GN_ISRES, GN_ESCH, LN_BOBYQA, LN_SBPLX)");
}

void fill_block(TuneBox& b, std::size_t off, std::size_t n, double first_lo, double first_hi, double inc_lo,
                double inc_hi) {
  b.lower[off] = first_lo;
  b.upper[off] = first_hi;
  for (std::size_t i = 1; i < n; ++i) {
    b.lower[off + i] = inc_lo;
    b.upper[off + i] = inc_hi;
  }
}
}  // namespace

TuneBox tune_box() {
  TuneBox b;
  b.lower.resize(kTuneParams);
  b.upper.resize(kTuneParams);
  fill_block(b, 0, kS, 0.0, 40.0, 3.0, 40.0);
  fill_block(b, kOffP, kP, -1.0, 1.0, 0.2, 3.0);
  fill_block(b, kOffO, kO, -8.0, -2.0, 0.05, 3.0);
  return b;
}

std::vector<double> tune_params_of(const FuzzySystem& f) {
  std::vector<double> x(kTuneParams);
  auto block = [&](const double* v, std::size_t off, std::size_t n) {
    x[off] = v[0];
    for (std::size_t i = 1; i < n; ++i) x[off + i] = v[i] - v[i - 1];
  };
  block(f.soc_peaks_pct.data(), 0, kS);
  block(f.pm_peaks_kW.data(), kOffP, kP);
  block(f.singletons_kW.data(), kOffO, kO);
  return x;
}

FuzzySystem tune_system_of(const std::vector<double>& x, const FuzzySystem& rules_from) {
  FuzzySystem f = rules_from;
  auto block = [&](double* v, std::size_t off, std::size_t n) {
    v[0] = x[off];
    for (std::size_t i = 1; i < n; ++i) v[i] = v[i - 1] + x[off + i];
  };
  block(f.soc_peaks_pct.data(), 0, kS);
  block(f.pm_peaks_kW.data(), kOffP, kP);
  block(f.singletons_kW.data(), kOffO, kO);
  return f;
}

std::string tune_run_label(const TuneRunParams& r) {
  const std::string stem = std::filesystem::path(r.cycle).stem().string();
  return std::to_string(r.repeat) + " x " + stem + ", grade " + num(r.grade_pct) + " %, SOC0 " + num(100 * r.soc0) + " %";
}

EmsDemandProfile make_tune_run_profile(const ScooterModel& m, const TuneRunParams& r) {
  check_soc0(m, r.soc0);
  return make_ems_profile(m, EmsRunSpec{r.cycle, r.repeat, r.grade_pct, r.soc0, m.config.ems.dt_s});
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
  const FuzzySystem* rules = nullptr;
  std::atomic<int> evaluations{0};
  std::mutex mu;
  double best = INFINITY;
  bool progress = false;
  std::chrono::steady_clock::time_point t0, last_print;
};

struct StageData {
  Shared* shared;
  int count = 0;
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  auto* d = static_cast<StageData*>(data);
  const std::vector<double> v(x, x + n);
  const double f = (*d->shared->objective)(tune_system_of(v, *d->shared->rules));
  ++d->count;
  const int total = ++d->shared->evaluations;
  if (d->shared->progress) {
    std::lock_guard<std::mutex> lock(d->shared->mu);
    d->shared->best = std::min(d->shared->best, f);
    const auto now = std::chrono::steady_clock::now();
    if (now - d->shared->last_print > std::chrono::milliseconds(500)) {
      d->shared->last_print = now;
      std::fprintf(stderr, "\rtune: %d evaluations, best objective %.6f, %.1f s   ", total, d->shared->best,
                   std::chrono::duration<double>(now - d->shared->t0).count());
      std::fflush(stderr);
    }
  }
  return f;
}

// One NLopt stage from x (in place); returns the best value.
double run_stage(nlopt_algorithm alg, const TuneBox& box, std::vector<double>& x, int evals, double time_cap_s,
                 Shared& shared, int& count, bool& time_cap) {
  StageData data{&shared, 0};
  nlopt_opt opt = nlopt_create(alg, static_cast<unsigned>(x.size()));
  nlopt_set_lower_bounds(opt, box.lower.data());
  nlopt_set_upper_bounds(opt, box.upper.data());
  nlopt_set_min_objective(opt, nlopt_objective, &data);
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
  const nlopt_result rc = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  count = data.count;
  time_cap = rc == NLOPT_MAXTIME_REACHED;
  if (rc < 0 && rc != NLOPT_ROUNDOFF_LIMITED && rc != NLOPT_FORCED_STOP)
    throw UserError("tune", "NLopt failed with code " + std::to_string(static_cast<int>(rc)));
  return f;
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
  shared.rules = &m.fuzzy;
  shared.progress = o.progress;
  shared.t0 = shared.last_print = t0;

  const std::vector<double> x_default = tune_params_of(m.fuzzy);
  for (std::size_t i = 0; i < kTuneParams; ++i)
    if (x_default[i] < box.lower[i] || x_default[i] > box.upper[i])
      throw UserError("tune", "the config's fuzzy system lies outside the tuner's box (parameter " + std::to_string(i) +
                                  " = " + num(x_default[i]) + ", bounds " + num(box.lower[i]) + " .. " +
                                  num(box.upper[i]) + "): see ems/tuner.hpp");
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
        st.objective_start = objective(tune_system_of(x, m.fuzzy));
        nlopt_srand(st.seed);  // NLopt's generator is thread-local: this start's stream is its own
        double f = st.objective_start;
        if (t.global_evaluations > 0)
          f = run_stage(galg, box, x, t.global_evaluations, t.time_cap_s, shared, st.evaluations_global,
                        st.time_cap_global);
        st.objective_global = f;
        if (t.local_evaluations > 0)
          f = run_stage(lalg, box, x, t.local_evaluations, t.time_cap_s, shared, st.evaluations_local,
                        st.time_cap_local);
        st.system = tune_system_of(x, m.fuzzy);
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
  if (o.progress) std::fprintf(stderr, "\n");
  if (!error.empty()) throw UserError("tune", error);

  // The best start; ties go to the lower index (deterministic).
  std::size_t best = 0;
  for (std::size_t j = 1; j < res.starts.size(); ++j)
    if (res.starts[j].objective_final < res.starts[best].objective_final) best = j;
  res.best_start = static_cast<int>(best);
  res.tuned = res.starts[best].system;
  res.objective_tuned = res.starts[best].objective_final;
  for (const auto& st : res.starts) {
    res.evaluations += st.evaluations_global + st.evaluations_local;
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
      << (s.time_cap_global ? ", ended by the TIME CAP" : "") << ") -> local " << num(s.objective_final, 8) << " ("
      << s.evaluations_local << " evaluations" << (s.time_cap_local ? ", ended by the TIME CAP" : "") << ")\n";
  if (time_cap_hit)
    o << "  WARNING: the time cap, not the evaluation budget, ended at least one stage: this result is not "
         "reproducible (raise tune.time_cap_s)\n";
  return o.str();
}

}  // namespace cf
