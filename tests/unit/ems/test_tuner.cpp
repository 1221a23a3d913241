// The fuzzy tuner: the ordered parametrisation (every point of the box is a
// valid strong-partition system), the objective's references, and a short
// tune that improves the objective, is bit-reproducible for a seed and does
// not depend on the thread count.
#include "ems/tuner.hpp"

#include <gtest/gtest.h>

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
  return m;
}

TEST(Tuner, ParametersRoundTripAndTheBoxHoldsOnlyValidSystems) {
  const FuzzySystem f = FuzzySystem::paper_default();
  const std::vector<double> x = tune_params_of(f);
  ASSERT_EQ(x.size(), kTuneParams);
  const FuzzySystem g = tune_system_of(x, f);
  for (std::size_t i = 0; i < 7; ++i) CF_EXPECT_CLOSE(g.soc_peaks_pct[i], f.soc_peaks_pct[i], 1e-12);
  for (std::size_t i = 0; i < 13; ++i) CF_EXPECT_CLOSE(g.singletons_kW[i], f.singletons_kW[i], 1e-12);
  EXPECT_EQ(g.rules, f.rules);
  const TuneBox box = tune_box();
  for (std::size_t i = 0; i < kTuneParams; ++i) {
    EXPECT_GE(x[i], box.lower[i]) << i;
    EXPECT_LE(x[i], box.upper[i]) << i;
    if (i != 0 && i != kFuzzySocSets && i != kFuzzySocSets + kFuzzyPmSets) EXPECT_GT(box.lower[i], 0) << i;
  }
  std::mt19937 rng(3);
  for (int t = 0; t < 200; ++t) {
    std::vector<double> y(kTuneParams);
    for (std::size_t i = 0; i < kTuneParams; ++i)
      y[i] = std::uniform_real_distribution<double>(box.lower[i], box.upper[i])(rng);
    EXPECT_TRUE(tune_system_of(y, f).check("x").empty());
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
  const TuneResult a = tune_fuzzy(m, TuneOptions{7, 1, false});
  EXPECT_LT(a.objective_tuned, a.objective_default);
  EXPECT_TRUE(a.tuned.check("t").empty());
  EXPECT_FALSE(a.time_cap_hit);
  EXPECT_EQ(a.starts.size(), 2u);
  EXPECT_EQ(a.evaluations, a.starts[0].evaluations_global + a.starts[0].evaluations_local +
                               a.starts[1].evaluations_global + a.starts[1].evaluations_local);
  EXPECT_LE(a.starts[0].evaluations_global, 60);
  const TuneResult b = tune_fuzzy(m, TuneOptions{7, 2, false});
  EXPECT_EQ(a.objective_tuned, b.objective_tuned);  // bit for bit
  EXPECT_EQ(a.tuned.soc_peaks_pct, b.tuned.soc_peaks_pct);
  EXPECT_EQ(a.tuned.singletons_kW, b.tuned.singletons_kW);
  EXPECT_EQ(a.tuned.pm_peaks_kW, b.tuned.pm_peaks_kW);
  const TuneResult c = tune_fuzzy(m, TuneOptions{8, 2, false});
  EXPECT_NE(c.starts[1].objective_start, a.starts[1].objective_start);  // another seed, another start
}

TEST(Tuner, UnknownAlgorithmIsAnError) {
  ScooterModel m = small_model();
  m.config.tune.global_algorithm = "GN_NOPE";
  EXPECT_THROW(tune_fuzzy(m, TuneOptions{1, 1, false}), UserError);
}

}  // namespace
}  // namespace cf
