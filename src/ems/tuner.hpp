// The fuzzy tuner (SPEC C.2, issue 6): moves the 7 SOC set peaks, the 6 P_m
// set peaks and the 13 output singletons of the fuzzy energy manager to
// minimise fuel and SOC variance over a list of training runs; the rule table
// stays the config's (no discrete rule pass).
//
// Parametrisation (26 reals, box-bounded): each ordered list is its first
// value plus strictly positive increments, so every point of the box is a
// valid system (strictly increasing lists, a strong partition, exactly a
// 7 x 6 map). Bounds (file units):
//   SOC peaks: first in [0, 40] %, increments in [3, 40] %;
//   P_m peaks: first in [-1, 1] kW, increments in [0.2, 3] kW;
//   singletons: first in [-8, -2] kW, increments in [0.05, 3] kW.
// The config's system (the SPEC B.5 default) lies inside the box.
//
// Objective, summed over the training runs r (weights and references in [tune]):
//   fuel_corr_r / fuel_ref_r + w_var var_r(SOC) / var_ref_r
//   + w_window (time outside the SOC window) / duration
//   + w_end max(0, |SOC_end - SOC_0| - tol) / tol
//   + w_current (steps at a battery current limit: unmet or curtailed) / steps
// References absent from the config are the default system's values on that run.
//
// Search: `starts` seeded starts (start 0 from the config's system, start j
// from a point drawn uniformly in the box with seed + j), each a global NLopt
// run (GN_CRS2_LM, GN_ISRES or GN_ESCH; global_evaluations) then a local one
// from its best (LN_BOBYQA or LN_SBPLX; local_evaluations). Starts run on
// `jobs` threads; each start seeds NLopt's (thread-local) generator itself, so
// the result depends on the seed only, not on the thread count or order. The
// time cap (seconds per stage) is a safety net: when it, not the evaluation
// budget, ends a stage the result says so (it is then not reproducible).
#pragma once

#include <string>
#include <vector>

#include "ems/simulator.hpp"

namespace cf {

inline constexpr std::size_t kTuneParams = kFuzzySocSets + kFuzzyPmSets + kFuzzyOutputs;  // 26

// The box and the maps between a system and its parameter vector.
struct TuneBox {
  std::vector<double> lower, upper;
};
TuneBox tune_box();
std::vector<double> tune_params_of(const FuzzySystem& f);                       // f must be valid
FuzzySystem tune_system_of(const std::vector<double>& x, const FuzzySystem& rules_from);  // rules copied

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
  const std::vector<TuneRun>& runs() const { return runs_; }

 private:
  const ScooterModel* m_;
  std::vector<TuneRun> runs_;
};

EmsDemandProfile make_tune_run_profile(const ScooterModel& m, const TuneRunParams& r);
std::string tune_run_label(const TuneRunParams& r);

struct TuneStart {
  int index = 0;
  unsigned seed = 0;
  double objective_start = 0, objective_global = 0, objective_final = 0;
  int evaluations_global = 0, evaluations_local = 0;
  bool time_cap_global = false, time_cap_local = false;  // the cap, not the budget, ended the stage
  FuzzySystem system;
};

struct TuneResult {
  FuzzySystem tuned;
  double objective_default = 0, objective_tuned = 0;
  int best_start = 0;
  int evaluations = 0;
  bool time_cap_hit = false;
  double wall_s = 0;
  unsigned seed = 0;
  std::vector<TuneStart> starts;
  std::string report() const;  // one paragraph + a line per start
};

struct TuneOptions {
  unsigned seed = 1;
  unsigned jobs = 1;
  bool progress = false;  // on stderr (the caller decides: a terminal only)
};

// Throws UserError for an unknown algorithm name.
TuneResult tune_fuzzy(const ScooterModel& m, const TuneOptions& o);

}  // namespace cf
