// The hinted curve and map lookups of src/plant/plant_interp.h against the
// searched ones and the toolchain's Lut1 / Lut2 (core/lut.hpp):
// the same doubles, bit for bit, whatever the hint, for queries inside,
// outside and on the breakpoints, and NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/lut.hpp"
#include "plant_interp.h"

namespace {

// Same bits (NaN equals NaN).
::testing::AssertionResult same(double a, double b) {
  if ((std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b;
}

std::vector<double> queries(const std::vector<double>& axis, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(axis.front() - 1.0, axis.back() + 1.0);
  std::vector<double> q(axis);  // the breakpoints themselves
  q.push_back(std::numeric_limits<double>::quiet_NaN());
  q.push_back(-std::numeric_limits<double>::infinity());
  q.push_back(std::numeric_limits<double>::infinity());
  for (int i = 0; i < 400; ++i) q.push_back(u(rng));
  return q;
}

TEST(RtInterp, HintedCurveLookupsAreTheSearchedAndTheToolchainsBitForBit) {
  std::mt19937 rng(7);
  const std::vector<double> x{0.0, 0.1, 0.35, 0.5, 0.9, 1.0}, v{3.0, -1.0, 2.5, 2.5, 7.0, 0.25};
  const plant_curve c{{x.data(), x.size()}, v.data()};
  const cf::Lut1 lut(cf::Axis(x), v);
  std::uniform_int_distribution<std::size_t> any_hint(0, x.size() - 2);
  size_t h_keep = 0;
  for (double q : queries(x, rng)) {
    SCOPED_TRACE(q);
    size_t h_rand = any_hint(rng);
    const double ref = plant_curve_at(&c, q);
    EXPECT_TRUE(same(ref, lut.clamped(q)));
    EXPECT_TRUE(same(plant_curve_at_hint(&c, q, &h_keep), ref));   // the hint a run leaves
    EXPECT_TRUE(same(plant_curve_at_hint(&c, q, &h_rand), ref));   // any valid hint
    size_t wild = 1000;                 // the general form takes any hint at all
    EXPECT_TRUE(same(plant_curve_at_hint(&c, q, &wild), ref));
  }
}

TEST(RtInterp, OnePointCurveIsConstantThroughTheGeneralForm) {
  const std::vector<double> x{0.0}, v{53.0};
  const plant_curve c{{x.data(), 1}, v.data()};
  for (double q : {-1.0, 0.0, 0.5, 2.0}) {
    size_t h = 0;
    EXPECT_EQ(plant_curve_at_hint(&c, q, &h), 53.0);
    EXPECT_EQ(plant_curve_at(&c, q), 53.0);
  }
}

TEST(RtInterp, HintedMapLookupsAreTheSearchedAndTheToolchainsBitForBit) {
  std::mt19937 rng(11);
  const std::vector<double> x{0.0, 100.0, 250.0, 400.0}, y{0.0, 5.0, 10.0, 30.0, 31.0};
  std::vector<double> z;
  std::uniform_real_distribution<double> val(0.3, 0.97);
  for (std::size_t i = 0; i < x.size() * y.size(); ++i) z.push_back(val(rng));  // asymmetric, all distinct
  const plant_map m{{x.data(), x.size()}, {y.data(), y.size()}, z.data()};
  const cf::Lut2 lut(cf::Axis(x), cf::Axis(y), z);
  const auto qx = queries(x, rng), qy = queries(y, rng);
  size_t hx = 0, hy = 0;
  for (std::size_t k = 0; k < qx.size() && k < qy.size(); ++k) {
    SCOPED_TRACE(::testing::Message() << qx[k] << ", " << qy[k]);
    const double ref = plant_map_at(&m, qx[k], qy[k]);
    EXPECT_TRUE(same(ref, lut.clamped(qx[k], qy[k])));
    EXPECT_TRUE(same(plant_map_at_hint(&m, qx[k], qy[k], &hx, &hy), ref));
  }
}

}  // namespace
