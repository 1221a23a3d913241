// The fuzzy system: the SPEC B.5 default, the strong partition, and the proof
// that the 42-rule form and the 7 x 6 bilinear map are the same function.
#include "ems/fuzzy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/test_support.hpp"

namespace cf {
namespace {

TEST(Fuzzy, DefaultRuleTableOfSpecB5) {
  const FuzzySystem f = FuzzySystem::paper_default();
  // The SPEC B.5 table, as offsets from ZE (rows ON .. SE, columns P_m 0 .. 5 kW).
  const int table[7][6] = {{-4, -4, -4, -3, -3, -3}, {-3, -3, -3, -2, -2, -2}, {-2, -2, -2, -1, -1, -1},
                           {-1, -1, -1, 0, 0, 0},    {0, 0, 0, 1, 1, 1},        {0, 1, 1, 2, 2, 2},
                           {1, 2, 3, 4, 5, 5}};
  for (int s = 0; s < 7; ++s)
    for (int p = 0; p < 6; ++p) {
      EXPECT_EQ(FuzzySystem::default_rule(s, p), table[s][p] + 6) << s << "," << p;
      EXPECT_EQ(f.rules[static_cast<std::size_t>(s * 6 + p)], table[s][p] + 6);
      // offset k from ZE is P_ba = k kW with the default singletons
      CF_EXPECT_CLOSE(f.consequent_kW(static_cast<std::size_t>(s), static_cast<std::size_t>(p)), table[s][p], 0.0);
    }
  // What the table says the manager does: at 50 % (FO) the generator gives
  // 1 kW more than a light demand and all of a 3-5 kW one; at 66.7 % (FI) the
  // battery gives 1 kW of a heavy demand; the battery is charged at every
  // demand below 50 % and never below 66.7 %.
  for (std::size_t p = 0; p < 3; ++p) CF_EXPECT_CLOSE(f.pm_peaks_kW[p] - f.consequent_kW(3, p), f.pm_peaks_kW[p] + 1.0, 0.0);
  for (std::size_t p = 3; p < 6; ++p) CF_EXPECT_CLOSE(f.pm_peaks_kW[p] - f.consequent_kW(3, p), f.pm_peaks_kW[p], 0.0);
  for (std::size_t p = 0; p < 6; ++p) {
    for (std::size_t s = 0; s < 3; ++s) EXPECT_LT(f.consequent_kW(s, p), 0.0);
    for (std::size_t s = 4; s < 7; ++s) EXPECT_GE(f.consequent_kW(s, p), 0.0);
  }
  EXPECT_TRUE(f.check("x").empty());
}

TEST(Fuzzy, StrongPartitionMembershipsSumToOne) {
  const FuzzySystem f = FuzzySystem::paper_default();
  for (double x = -10; x <= 110; x += 0.37) {
    double s = 0;
    for (std::size_t i = 0; i < 7; ++i) {
      const double mu = strong_partition_membership(f.soc_peaks_pct.data(), 7, i, x);
      EXPECT_GE(mu, 0.0);
      EXPECT_LE(mu, 1.0);
      s += mu;
    }
    CF_EXPECT_CLOSE(s, 1.0, 1e-15);
  }
  EXPECT_EQ(strong_partition_membership(f.soc_peaks_pct.data(), 7, 0, -5.0), 1.0);  // clamped to the end set
}

void expect_forms_agree(const FuzzySystem& f) {
  const FuzzyMap map(f);
  double worst = 0;
  // A dense grid beyond both universes (inputs clamp to the end sets).
  for (int i = 0; i <= 400; ++i) {
    const double soc = -10 + 120.0 * i / 400;
    for (int j = 0; j <= 300; ++j) {
      const double pm = -1 + 7.0 * j / 300;
      worst = std::max(worst, std::fabs(f.evaluate_rules(soc, pm) - map.evaluate(soc, pm)));
    }
  }
  // And exactly at every peak pair the rule's consequent.
  for (std::size_t s = 0; s < 7; ++s)
    for (std::size_t p = 0; p < 6; ++p)
      EXPECT_EQ(f.evaluate_rules(f.soc_peaks_pct[s], f.pm_peaks_kW[p]), f.consequent_kW(s, p));
  EXPECT_LE(worst, 1e-12);
}

TEST(Fuzzy, RuleFormEqualsBilinearMapOnADenseGrid) { expect_forms_agree(FuzzySystem::paper_default()); }

TEST(Fuzzy, RuleFormEqualsMapForMovedPeaksAndSingletons) {
  // What the tuner does: non-uniform peaks, moved singletons, other rules.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.2, 1.8);
  std::uniform_int_distribution<int> r(0, 12);
  for (int trial = 0; trial < 5; ++trial) {
    FuzzySystem f = FuzzySystem::paper_default();
    double x = 0;
    for (auto& c : f.soc_peaks_pct) c = (x += 15 * u(rng));
    x = -1;
    for (auto& c : f.pm_peaks_kW) c = (x += u(rng));
    x = -8;
    for (auto& c : f.singletons_kW) c = (x += u(rng));
    for (auto& k : f.rules) k = r(rng);
    SCOPED_TRACE(trial);
    expect_forms_agree(f);
  }
}

TEST(Fuzzy, CheckNamesEveryProblem) {
  FuzzySystem f = FuzzySystem::paper_default();
  f.soc_peaks_pct[3] = f.soc_peaks_pct[2];  // not strictly increasing
  f.rules[7] = 13;                          // out of range
  f.rules[8] = -1;
  f.singletons_kW[0] = NAN;
  auto p = f.check("cfg");
  // NaN at [0] is one problem, and [1] is then not "greater than" it: a second.
  ASSERT_EQ(p.size(), 5u);
  std::string all;
  for (const auto& x : p) all += x.str() + "\n";
  EXPECT_NE(all.find("fuzzy.soc_peaks_pct[3] = 33.33333333: must be greater than the previous value"), std::string::npos) << all;
  EXPECT_NE(all.find("fuzzy.rules[1][1] = 13: must be an output index in 0 .. 12"), std::string::npos) << all;
  EXPECT_NE(all.find("fuzzy.rules[1][2] = -1"), std::string::npos) << all;
  EXPECT_THROW(FuzzyMap{f}, UserError);
}

}  // namespace
}  // namespace cf
