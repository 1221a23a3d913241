// The fuzzy tuner (SPEC C.2, issue 6): moves the 7 SOC set peaks, the 6 P_m
// set peaks and the 13 output singletons of the fuzzy energy manager to
// minimise fuel and SOC variance over a list of training runs, then (optional)
// a discrete pass over the 42 rule consequents.
//
// Parametrisation (29 reals in [0, 1] or [gap_min, 1]): each ordered list of n
// values inside its physical range [L, H] is n + 1 gap weights w_0 .. w_n
// (w_0: L to the first value, w_n: the last value to H), value i =
// L + (H - L) sum_{k <= i} w_k / sum_k w_k. The end weights may be 0 (a value
// on the range's end), the inner ones are >= kTuneGapMin, so every point of
// the box is a valid system: strictly increasing lists inside their ranges, a
// strong partition, exactly a 7 x 6 map. (The weights' common scale is a free
// direction; it does not change the system.) The ranges (TuneRanges):
//   SOC peaks: the battery's SOC range (soc_min .. soc_max, 0 .. 100 %);
//   P_m peaks: [tune] pm_peak_min_kW .. pm_peak_max_kW (config; the drive's
//     electrical power, < 0 regenerating). A first peak below 0 lets the map
//     see braking: P_m is clamped to the end peaks before the map, while
//     P_re = P_m - P_ba uses the true P_m, so with the map's slope 1 in P_m
//     (consequents P_m peak - P*) the generator holds P* through a brake
//     instead of dropping below its minimum and stopping;
//   singletons: what P_ba = P_m - P_re can be, [pm_peak_min - P_re,max,
//     pm_peak_max] (P_re in {0} u [P_re,min, P_re,max]).
// The config's system (the SPEC B.5 default) must lie inside the ranges.
//
// Objective, summed over the training runs r (weights and references in [tune]):
//   fuel_corr_r / fuel_ref_r + w_var var_r(SOC) / var_ref_r
//   + w_window (time outside the SOC window) / duration
//   + w_end max(0, |SOC_end - SOC_0| - tol) / tol
//   + w_current (steps at a battery current limit: unmet or curtailed) / steps
// References absent from the config are the default system's values on that run.
//
// Search, per seeded start (start 0 from the config's system, start j from a
// point drawn uniformly in the box with seed + j): a global NLopt run
// (GN_CRS2_LM, GN_ISRES or GN_ESCH; global_evaluations), a local one from its
// best (LN_BOBYQA or LN_SBPLX; local_evaluations), then `rule_sweeps` sweeps
// of the discrete rule pass: coordinate descent over the 42 consequents in a
// fixed order (rule 0 .. 41), each tried at every other singleton index and
// moved to the best only when the objective falls strictly; a sweep that
// moves none ends the pass; when it moved any, one more local run
// (local_evaluations) re-fits the reals to the new rules. Starts run on `jobs`
// threads; each start seeds NLopt's (thread-local) generator itself, so the
// result depends on the seed only, not on the thread count or order. The
// time cap (seconds per stage) is a safety net: when it, not the evaluation
// budget, ends a stage the result says so (it is then not reproducible).
#pragma once

#include <string>
#include <vector>

#include "core/progress.hpp"
#include "ems/fuzzy_state.hpp"
#include "ems/simulator.hpp"

namespace cf {

// n + 1 gap weights per list: 8 + 7 + 14.
inline constexpr std::size_t kTuneParams = kFuzzySocSets + kFuzzyPmSets + kFuzzyOutputs + 3;  // 29
inline constexpr double kTuneGapMin = 0.01;  // an inner gap weight's floor (the largest weight is <= 1)

// The physical ranges of the three lists (file units: %, kW, kW).
struct TuneRanges {
  double soc_lo_pct = 0, soc_hi_pct = 100, pm_lo_kW = -4, pm_hi_kW = 6, y_lo_kW = -10, y_hi_kW = 6;
  // The stateful manager's thresholds: P_start, P_stop in [0, p_re_hi_kW] (the
  // generator's largest power), the minimum on-time in [0, on_time_hi_s].
  double p_re_hi_kW = 6, on_time_hi_s = 600;
};
TuneRanges tune_ranges(const ScooterModel& m);

// The box and the maps between a system and its parameter vector.
struct TuneBox {
  std::vector<double> lower, upper;
};
TuneBox tune_box();
// Throws UserError (where "tune") when f does not lie inside the ranges.
std::vector<double> tune_params_of(const FuzzySystem& f, const TuneRanges& r);
FuzzySystem tune_system_of(const std::vector<double>& x, const FuzzySystem& rules_from,
                           const TuneRanges& r);  // rules copied

// One training or validation run, prepared once.
struct TuneRun {
  std::string label;  // "300 x ece15, grade 5 %, SOC0 65 %"
  EmsDemandProfile profile;
  double soc0 = 0.65;
  double fuel_ref_g = 1, soc_var_ref_pct2 = 1;
};

// The objective's terms of one run (and their weighted sum).
struct TuneTerms {
  double fuel = 0, soc_variance = 0, window = 0, soc_end = 0, current = 0;
  double total() const { return fuel + soc_variance + window + soc_end + current; }
};

class TuneObjective {
 public:
  // Builds the run profiles of `runs` and the references (from the config or
  // the default system m.fuzzy).
  TuneObjective(const ScooterModel& m, const std::vector<TuneRunParams>& runs);
  TuneTerms terms(const FuzzySystem& f, std::size_t run) const;
  double operator()(const FuzzySystem& f) const;  // sum of totals over the runs
  // The stateful manager on the same runs, the same terms and references.
  TuneTerms terms(const FuzzyStateSystem& z, std::size_t run) const;
  double operator()(const FuzzyStateSystem& z) const;
  const std::vector<TuneRun>& runs() const { return runs_; }

 private:
  TuneTerms terms_of(const EmsResult& r, std::size_t run, bool stateful) const;  // [tune] or [tune.state] weights
  const ScooterModel* m_;
  std::vector<TuneRun> runs_;
};

EmsDemandProfile make_tune_run_profile(const ScooterModel& m, const TuneRunParams& r);
std::string tune_run_label(const TuneRunParams& r);

// One seeded start of the search (either system's).
struct TuneStart {
  int index = 0;
  unsigned seed = 0;
  double objective_start = 0, objective_global = 0, objective_final = 0;
  double objective_local = 0;                 // after the first local run
  int evaluations_global = 0, evaluations_local = 0;  // evaluations_local: both local runs
  int evaluations_rules = 0, rules_changed = 0;       // the discrete pass
  bool time_cap_global = false, time_cap_local = false;  // the cap, not the budget, ended the stage
  std::vector<double> x;   // the start's final reals (the parameter vector)
  std::vector<int> rules;  // and its consequents
};

// What a search did, whichever system it tuned.
struct TuneStats {
  double objective_default = 0, objective_tuned = 0;
  int best_start = 0;
  int evaluations = 0;
  bool time_cap_hit = false;
  double wall_s = 0;
  unsigned seed = 0;
  std::vector<TuneStart> starts;
  // One paragraph + a line per start; `what`: "tune" or "tune_state".
  std::string report(const std::string& what) const;
};

struct TuneResult : TuneStats {
  FuzzySystem tuned;
  std::string report() const { return TuneStats::report("tune"); }
};

struct TuneOptions {
  unsigned seed = 1;
  unsigned jobs = 1;
  ProgressMode progress = ProgressMode::kOff;  // on stderr: bar, lines or nothing (core/progress.hpp)
};

// Throws UserError for an unknown algorithm name.
TuneResult tune_fuzzy(const ScooterModel& m, const TuneOptions& o);

// ---- The stateful manager `tuned_state` (SPEC C.2, issue 20 item 2) ----
// Parameter vector: the 29 gap weights of the shared lists (as above; the
// stateful system's two engines share their membership functions and
// singletons, ems/fuzzy_state.hpp), then 3 reals in [0, 1]:
//   p_start_kW = x[29] * P_re,max, p_stop_kW = x[30] * P_re,max (kW; a
//   request outside [0, P_re,max] behaves like its end), min_on_time_s =
//   x[31] * [tune] min_on_time_max_s;
// and 84 consequents for the discrete pass: rules_off (42) then rules_on.
// The search is the one above (same budgets, algorithms, starts and seed;
// start 0 from the config's [fuzzy_state]); the objective is the same sum
// over the same training runs, normalised by the same references (the
// config's memoryless default on each run), so `tuned` and `tuned_state`
// are judged on one scale.
inline constexpr std::size_t kTuneStateParams = kTuneParams + 3;  // 32

std::vector<double> tune_state_params_of(const FuzzyStateSystem& z, const TuneRanges& r, const ScooterModel& m);
FuzzyStateSystem tune_state_system_of(const std::vector<double>& x, const FuzzyStateSystem& rules_from,
                                      const TuneRanges& r, const ScooterModel& m);  // rules copied
TuneBox tune_state_box();

struct TuneStateResult : TuneStats {
  FuzzyStateSystem tuned;
  std::string report() const { return TuneStats::report("tune_state"); }
};
TuneStateResult tune_fuzzy_state(const ScooterModel& m, const TuneOptions& o);

}  // namespace cf
