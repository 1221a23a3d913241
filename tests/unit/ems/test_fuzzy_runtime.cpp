// The C99 runtime's fuzzy map (src/runtime/cf_fuzzy_map.[ch]): bind checks
// with their codes and messages, clamping, NaN propagation, and that the
// C++ FuzzyMap is that code.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "cf_fuzzy_map.h"
#include "ems/fuzzy.hpp"

namespace cf {
namespace {

struct Raw {
  std::array<double, 7> soc{};
  std::array<double, 6> pm{};
  std::array<double, 42> z{};
};
Raw raw_default() {
  const FuzzySystem f = FuzzySystem::paper_default();
  Raw r;
  r.soc = f.soc_peaks_pct;
  r.pm = f.pm_peaks_kW;
  for (std::size_t s = 0; s < 7; ++s)
    for (std::size_t p = 0; p < 6; ++p) r.z[s * 6 + p] = f.consequent_kW(s, p);
  return r;
}

TEST(FuzzyRuntime, BindRejectsBadInputWithItsCode) {
  cf_fuzzy_map m{};
  Raw r = raw_default();
  EXPECT_EQ(cf_fuzzy_map_bind(&m, r.soc.data(), r.pm.data(), r.z.data()), CF_OK);
  EXPECT_EQ(cf_fuzzy_map_bind(nullptr, r.soc.data(), r.pm.data(), r.z.data()), CF_ERR_NULL);
  EXPECT_EQ(cf_fuzzy_map_bind(&m, r.soc.data(), nullptr, r.z.data()), CF_ERR_NULL);
  Raw a = r;
  a.soc[4] = a.soc[3];
  EXPECT_EQ(cf_fuzzy_map_bind(&m, a.soc.data(), a.pm.data(), a.z.data()), CF_ERR_AXIS_ORDER);
  a = r;
  a.soc[0] = INFINITY;
  EXPECT_EQ(cf_fuzzy_map_bind(&m, a.soc.data(), a.pm.data(), a.z.data()), CF_ERR_AXIS_NONFINITE);
  a = r;
  a.pm[5] = 3.5;  // below pm[4] = 4
  EXPECT_EQ(cf_fuzzy_map_bind(&m, a.soc.data(), a.pm.data(), a.z.data()), CF_ERR_AXIS_ORDER);
  a = r;
  a.pm[2] = NAN;
  EXPECT_EQ(cf_fuzzy_map_bind(&m, a.soc.data(), a.pm.data(), a.z.data()), CF_ERR_AXIS_NONFINITE);
  a = r;
  a.z[17] = NAN;
  EXPECT_EQ(cf_fuzzy_map_bind(&m, a.soc.data(), a.pm.data(), a.z.data()), CF_ERR_VALUE_NONFINITE);
  // The runtime's one message function names them; the codes are the shared ones.
  EXPECT_NE(std::string(cf_strerror(CF_ERR_AXIS_ORDER)).find("strictly increasing"), std::string::npos);
  EXPECT_NE(std::string(cf_strerror(CF_ERR_VALUE_NONFINITE)).find("value is NaN or infinite"), std::string::npos);
  EXPECT_NE(std::string(cf_strerror(42)).find("unknown"), std::string::npos);
}

TEST(FuzzyRuntime, FailedBindLeavesTheMapUnchanged) {
  cf_fuzzy_map m{};
  Raw r = raw_default();
  ASSERT_EQ(cf_fuzzy_map_bind(&m, r.soc.data(), r.pm.data(), r.z.data()), CF_OK);
  const double before = cf_fuzzy_map_eval(&m, 40.0, 2.5);
  Raw bad = r;
  for (double& z : bad.z) z = 100.0;
  bad.pm[1] = -5;  // out of order: rejected after nothing was copied
  EXPECT_EQ(cf_fuzzy_map_bind(&m, bad.soc.data(), bad.pm.data(), bad.z.data()), CF_ERR_AXIS_ORDER);
  EXPECT_EQ(cf_fuzzy_map_eval(&m, 40.0, 2.5), before);
}

TEST(FuzzyRuntime, ClampsAtTheEndPeaksAndPropagatesNaN) {
  cf_fuzzy_map m{};
  Raw r = raw_default();
  ASSERT_EQ(cf_fuzzy_map_bind(&m, r.soc.data(), r.pm.data(), r.z.data()), CF_OK);
  EXPECT_EQ(cf_fuzzy_map_eval(&m, -20.0, -3.0), r.z[0]);
  EXPECT_EQ(cf_fuzzy_map_eval(&m, 150.0, 9.0), r.z[41]);
  EXPECT_EQ(cf_fuzzy_map_eval(&m, 50.0, 3.0), r.z[3 * 6 + 3]);
  // Midway between four grid values: their mean (bilinear).
  const double soc = 0.5 * (r.soc[2] + r.soc[3]), pm = 1.5;
  EXPECT_NEAR(cf_fuzzy_map_eval(&m, soc, pm), 0.25 * (r.z[13] + r.z[14] + r.z[19] + r.z[20]), 1e-15);
  EXPECT_TRUE(std::isnan(cf_fuzzy_map_eval(&m, NAN, 1.0)));
  EXPECT_TRUE(std::isnan(cf_fuzzy_map_eval(&m, 50.0, NAN)));
}

TEST(FuzzyRuntime, FuzzyMapIsTheRuntimeCode) {
  const FuzzySystem f = FuzzySystem::paper_default();
  const FuzzyMap map(f);
  cf_fuzzy_map m{};
  Raw r = raw_default();
  ASSERT_EQ(cf_fuzzy_map_bind(&m, r.soc.data(), r.pm.data(), r.z.data()), CF_OK);
  for (double soc = -5; soc <= 105; soc += 1.3)
    for (double pm = -1; pm <= 6; pm += 0.17) EXPECT_EQ(map.evaluate(soc, pm), cf_fuzzy_map_eval(&m, soc, pm));
}

}  // namespace
}  // namespace cf
