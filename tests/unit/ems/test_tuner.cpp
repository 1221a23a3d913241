// The fuzzy tuner: the ordered parametrisation (every point of the box is a
// valid strong-partition system), the objective's references, and a short
// tune that improves the objective, is bit-reproducible for a seed and does
// not depend on the thread count.
#include "ems/tuner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/test_support.hpp"

namespace cf {
namespace {

ScooterModel small_model() {
  ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_rex.toml");
  m.config.tune.training = {{"ece15", 8, 5.0, 0.65}};
  m.config.tune.starts = 2;
  m.config.tune.global_evaluations = 60;
  m.config.tune.local_evaluations = 40;
  m.config.tune.rule_sweeps = 1;
  return m;
}

TEST(Tuner, ParametersRoundTripAndTheBoxHoldsOnlyValidSystemsInsideTheRanges) {
  const ScooterModel m = small_model();
  const TuneRanges r = tune_ranges(m);
  // The ranges: the battery's SOC range, the config's P_m range, and what P_ba = P_m - P_re can be.
  EXPECT_EQ(r.soc_lo_pct, 0.0);
  EXPECT_EQ(r.soc_hi_pct, 100.0);
  EXPECT_EQ(r.pm_lo_kW, -4.0);
  EXPECT_EQ(r.pm_hi_kW, 6.0);
  CF_EXPECT_CLOSE(r.y_lo_kW, -4.0 - 0.001 * m.genset.power_max_W, 1e-12);
  EXPECT_EQ(r.y_hi_kW, 6.0);
  const FuzzySystem f = FuzzySystem::paper_default();
  const std::vector<double> x = tune_params_of(f, r);
  ASSERT_EQ(x.size(), kTuneParams);
  const FuzzySystem g = tune_system_of(x, f, r);
  for (std::size_t i = 0; i < 7; ++i) CF_EXPECT_CLOSE(g.soc_peaks_pct[i], f.soc_peaks_pct[i], 1e-12);
  for (std::size_t i = 0; i < 6; ++i) CF_EXPECT_CLOSE(g.pm_peaks_kW[i], f.pm_peaks_kW[i], 1e-12);
  for (std::size_t i = 0; i < 13; ++i) CF_EXPECT_CLOSE(g.singletons_kW[i], f.singletons_kW[i], 1e-12);
  EXPECT_EQ(g.rules, f.rules);
  const TuneBox box = tune_box();
  for (std::size_t i = 0; i < kTuneParams; ++i) {
    EXPECT_GE(x[i], box.lower[i]) << i;
    EXPECT_LE(x[i], box.upper[i]) << i;
  }
  // Random points and the box's corners: valid systems, every list inside its range.
  std::mt19937 rng(3);
  for (int t = 0; t < 400; ++t) {
    std::vector<double> y(kTuneParams);
    for (std::size_t i = 0; i < kTuneParams; ++i) {
      const int corner = t < 100 ? static_cast<int>(rng() % 2) : -1;
      y[i] = corner == 0 ? box.lower[i]
             : corner == 1 ? box.upper[i]
                           : std::uniform_real_distribution<double>(box.lower[i], box.upper[i])(rng);
    }
    const FuzzySystem h = tune_system_of(y, f, r);
    EXPECT_TRUE(h.check("x").empty());
    EXPECT_GE(h.soc_peaks_pct.front(), 0.0);
    EXPECT_LE(h.soc_peaks_pct.back(), 100.0);
    EXPECT_GE(h.pm_peaks_kW.front(), r.pm_lo_kW);
    EXPECT_LE(h.pm_peaks_kW.back(), r.pm_hi_kW);
    EXPECT_GE(h.singletons_kW.front(), r.y_lo_kW);
    EXPECT_LE(h.singletons_kW.back(), r.y_hi_kW);
  }
  // A system outside the ranges is refused, naming the list.
  FuzzySystem out = f;
  out.pm_peaks_kW = {-6, -5, 0, 1, 2, 3};
  try {
    tune_params_of(out, r);
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("P_m peaks"), std::string::npos) << e.what();
  }
}

TEST(Tuner, ObjectiveOfTheDefaultSystemIsItsReferences) {
  const ScooterModel m = small_model();
  const TuneObjective obj(m, m.config.tune.training);
  const TuneTerms t = obj.terms(m.fuzzy, 0);
  CF_EXPECT_CLOSE(t.fuel, 1.0, 1e-12);  // fuel_ref = its own SOC-corrected fuel
  CF_EXPECT_CLOSE(t.soc_variance, m.config.tune.weight_soc_variance, 1e-12);
  EXPECT_GE(t.window, 0.0);
  EXPECT_GE(t.soc_end, 0.0);
  EXPECT_GE(t.current, 0.0);
  CF_EXPECT_CLOSE(obj(m.fuzzy), t.total(), 1e-15);
}

TEST(Tuner, ShortTuneImprovesAndIsReproducibleForAnyThreadCount) {
  const ScooterModel m = small_model();
  const TuneResult a = tune_fuzzy(m, TuneOptions{7, 1});
  EXPECT_LT(a.objective_tuned, a.objective_default);
  EXPECT_TRUE(a.tuned.check("t").empty());
  EXPECT_FALSE(a.time_cap_hit);
  EXPECT_EQ(a.starts.size(), 2u);
  int sum = 0;
  for (const auto& s : a.starts) {
    sum += s.evaluations_global + s.evaluations_local + s.evaluations_rules;
    EXPECT_LE(s.evaluations_global, 60);
    EXPECT_LE(s.evaluations_local, 2 * 40);  // the second local run only after the rule pass moved a consequent
    EXPECT_EQ(s.evaluations_rules, 42 * 12);  // one sweep: every other index of every rule
    // Each stage keeps or lowers the objective; the rule pass only accepts a strict fall.
    EXPECT_LE(s.objective_final, s.objective_local);
    if (s.rules_changed == 0) EXPECT_EQ(s.objective_final, s.objective_local);
  }
  EXPECT_EQ(a.evaluations, sum);
  const TuneResult b = tune_fuzzy(m, TuneOptions{7, 2});
  EXPECT_EQ(a.objective_tuned, b.objective_tuned);  // bit for bit
  EXPECT_EQ(a.tuned.soc_peaks_pct, b.tuned.soc_peaks_pct);
  EXPECT_EQ(a.tuned.singletons_kW, b.tuned.singletons_kW);
  EXPECT_EQ(a.tuned.pm_peaks_kW, b.tuned.pm_peaks_kW);
  EXPECT_EQ(a.tuned.rules, b.tuned.rules);
  const TuneResult c = tune_fuzzy(m, TuneOptions{8, 2});
  EXPECT_NE(c.starts[1].objective_start, a.starts[1].objective_start);  // another seed, another start
}

// Why the P_m range reaches below 0: with P_m peaks p_j (the first one < 0)
// and consequents p_j - P* the map has slope 1 in P_m, so P_re = P_m - P_ba
// stays at P* for every P_m between the end peaks, braking included; with the
// first peak at 0 (the SPEC B.5 universe) the clamped input hides the brake
// and P_re = P_m - F(SOC, 0) falls below the minimum: the generator stops.
TEST(Tuner, NegativePmPeaksLetTheMapHoldTheGeneratorThroughABrake) {
  const ScooterModel m = small_model();
  const double p_star = 3.0;  // kW
  FuzzySystem f = FuzzySystem::paper_default();
  f.pm_peaks_kW = {-4, -2, 0, 2, 4, 6};
  // the needed consequents p_j - P* = -7, -5, -3, -1, 1, 3 kW are six of the singletons
  f.singletons_kW = {-10, -9, -8, -7, -6, -5, -4, -3, -2, -1, 1, 3, 6};
  const int idx[6] = {3, 5, 7, 9, 10, 11};
  for (std::size_t s = 0; s < 7; ++s)
    for (std::size_t p = 0; p < 6; ++p) f.rules[s * 6 + p] = idx[p];
  ASSERT_TRUE(f.check("f").empty());
  FuzzyStrategy hold{FuzzyMap(f), m.genset.power_min_W, m.genset.power_max_W};
  for (double pm_kW : {-3.5, -2.0, -0.4, 0.0, 1.3, 4.9}) {
    const GensetCommand c = hold(StrategyInput{0.6, 1000 * pm_kW, {}});
    EXPECT_TRUE(c.on) << pm_kW;
    CF_EXPECT_CLOSE(c.power_W, 1000 * p_star, 1e-9);
  }
  FuzzyStrategy def{FuzzyMap(FuzzySystem::paper_default()), m.genset.power_min_W, m.genset.power_max_W};
  EXPECT_FALSE(def(StrategyInput{0.5, -3000, {}}).on);  // F(50 %, 0) = -3 kW: P_re = 0 kW < 1 kW
}

// The stateful tuner (tuned_state, issue 20): its 32 reals map back to the
// config's system exactly, every point of its box is a valid stateful system
// with thresholds and on-time inside their ranges, and a short tune improves
// the objective, moves consequents of both tables and is bit-reproducible
// for any thread count.
TEST(Tuner, StateParametersRoundTripAndTheBoxHoldsOnlyValidSystems) {
  const ScooterModel m = small_model();
  const TuneRanges r = tune_ranges(m);
  CF_EXPECT_CLOSE(r.p_re_hi_kW, 0.001 * m.genset.power_max_W, 1e-15);
  EXPECT_EQ(r.on_time_hi_s, m.config.tune.min_on_time_max_s);
  const FuzzyStateSystem& z = m.fuzzy_state;
  const std::vector<double> x = tune_state_params_of(z, r, m);
  ASSERT_EQ(x.size(), kTuneStateParams);
  const FuzzyStateSystem y = tune_state_system_of(x, z, r, m);
  for (std::size_t i = 0; i < 7; ++i) CF_EXPECT_CLOSE(y.soc_peaks_pct[i], z.soc_peaks_pct[i], 1e-12);
  for (std::size_t i = 0; i < 13; ++i) CF_EXPECT_CLOSE(y.singletons_kW[i], z.singletons_kW[i], 1e-12);
  CF_EXPECT_CLOSE(y.p_start_kW, z.p_start_kW, 1e-12);
  CF_EXPECT_CLOSE(y.p_stop_kW, z.p_stop_kW, 1e-12);
  CF_EXPECT_CLOSE(y.min_on_time_s, z.min_on_time_s, 1e-12);
  EXPECT_EQ(y.rules_off, z.rules_off);
  EXPECT_EQ(y.rules_on, z.rules_on);
  const TuneBox box = tune_state_box();
  ASSERT_EQ(box.lower.size(), kTuneStateParams);
  std::mt19937 rng(5);
  for (int t = 0; t < 200; ++t) {
    std::vector<double> v(kTuneStateParams);
    for (std::size_t i = 0; i < kTuneStateParams; ++i)
      v[i] = t < 50 ? (rng() % 2 ? box.upper[i] : box.lower[i])
                    : std::uniform_real_distribution<double>(box.lower[i], box.upper[i])(rng);
    const FuzzyStateSystem w = tune_state_system_of(v, z, r, m);
    EXPECT_TRUE(w.check("x").empty());
    EXPECT_GE(w.p_start_kW, 0.0);
    EXPECT_LE(w.p_start_kW, r.p_re_hi_kW);
    EXPECT_GE(w.min_on_time_s, 0.0);
    EXPECT_LE(w.min_on_time_s, r.on_time_hi_s);
  }
  FuzzyStateSystem out = z;
  out.min_on_time_s = 2 * r.on_time_hi_s;
  try {
    tune_state_params_of(out, r, m);
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("min_on_time_s"), std::string::npos) << e.what();
  }
}

TEST(Tuner, StateObjectiveUsesTheStateWeightsOnTheSameReferences) {
  ScooterModel m = small_model();
  m.config.tune.state.weight_soc_variance = 0.0;
  m.config.tune.state.soc_end_tolerance = 0.2;
  const TuneObjective obj(m, m.config.tune.training);
  const TuneTerms t = obj.terms(m.fuzzy_state, 0);
  EXPECT_EQ(t.soc_variance, 0.0);  // [tune.state] weight 0
  // The same run and references as the memoryless system: its fuel over the memoryless default's.
  FuzzyStateStrategy s(m.fuzzy_state, obj.runs()[0].profile.dt_s);
  const EmsResult r = simulate_ems_with(m, obj.runs()[0].profile, s, obj.runs()[0].soc0);
  CF_EXPECT_CLOSE(t.fuel, r.fuel_soc_corrected_g / obj.runs()[0].fuel_ref_g, 1e-15);
  const double over = std::max(0.0, std::fabs(r.soc_end - 0.65) - 0.2) / 0.2;
  CF_EXPECT_CLOSE(t.soc_end, m.config.tune.weight_soc_end * over, 1e-15);  // weight from [tune], tolerance from [tune.state]
  CF_EXPECT_CLOSE(obj(m.fuzzy_state), t.total(), 1e-15);
}

TEST(Tuner, ShortStateTuneImprovesAndIsReproducibleForAnyThreadCount) {
  const ScooterModel m = small_model();
  const TuneStateResult a = tune_fuzzy_state(m, TuneOptions{7, 1});
  EXPECT_LT(a.objective_tuned, a.objective_default);
  EXPECT_TRUE(a.tuned.check("t").empty());
  for (const auto& s : a.starts) {
    EXPECT_EQ(s.evaluations_rules, 84 * 12);  // one sweep over both tables
    EXPECT_LE(s.objective_final, s.objective_local);
  }
  const TuneObjective obj(m, m.config.tune.training);
  EXPECT_EQ(obj(a.tuned), a.objective_tuned);  // the result is the system it reports
  const TuneStateResult b = tune_fuzzy_state(m, TuneOptions{7, 2});
  EXPECT_EQ(a.objective_tuned, b.objective_tuned);
  EXPECT_EQ(a.tuned.soc_peaks_pct, b.tuned.soc_peaks_pct);
  EXPECT_EQ(a.tuned.singletons_kW, b.tuned.singletons_kW);
  EXPECT_EQ(a.tuned.rules_off, b.tuned.rules_off);
  EXPECT_EQ(a.tuned.rules_on, b.tuned.rules_on);
  EXPECT_EQ(a.tuned.p_start_kW, b.tuned.p_start_kW);
  EXPECT_EQ(a.tuned.p_stop_kW, b.tuned.p_stop_kW);
  EXPECT_EQ(a.tuned.min_on_time_s, b.tuned.min_on_time_s);
  EXPECT_NE(a.report().find("tune_state: objective"), std::string::npos) << a.report();
}

TEST(Tuner, UnknownAlgorithmIsAnError) {
  ScooterModel m = small_model();
  m.config.tune.global_algorithm = "GN_NOPE";
  EXPECT_THROW(tune_fuzzy(m, TuneOptions{1, 1}), UserError);
}

}  // namespace
}  // namespace cf
