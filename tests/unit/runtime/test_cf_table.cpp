// The runtime's bound tables (cf_table.h): binding rejects every malformed
// input with its own code, a bound lookup equals the raw cf_lut1/cf_lut2 bit
// for bit, and an unbound struct never reads anything.
#include "cf_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cf_lut.h"
#include "cf_regen_blend.h"

namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr float kInff = std::numeric_limits<float>::infinity();

const std::vector<float> kX = {-10.0f, 2.5f, 40.0f};
const std::vector<float> kY = {0.0f, 300.0f, 1250.0f, 4000.0f, 8500.0f};
const std::vector<float> kZ = {12.0f, -3.5f, 80.25f, 140.0f, 9.0f, -60.0f, 0.125f, 33.0f,
                               -250.0f, 77.0f, 5.0f, 410.0f, -1.0f, 66.6f, 300.0f};

TEST(CfTable, BindsAValidMapAndLooksUpLikeTheRawLut) {
  cf_table2 t;
  ASSERT_EQ(cf_table2_bind(&t, kX.data(), kX.size(), kY.data(), kY.size(), kZ.data(), kZ.size()), CF_OK);
  EXPECT_EQ(cf_table2_check(&t), CF_OK);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> qx(-30.0f, 60.0f), qy(-1000.0f, 9000.0f);
  for (int k = 0; k < 2000; ++k) {
    const float a = qx(rng), b = qy(rng);
    const cf_real raw = cf_lut2(kX.data(), kX.size(), kY.data(), kY.size(), kZ.data(), a, b);
    EXPECT_EQ(cf_table2_lookup(&t, a, b), raw) << a << ", " << b;
  }
  // Breakpoints hit stored values exactly; outside clamps to the edge.
  EXPECT_EQ(cf_table2_lookup(&t, 2.5f, 1250.0f), 33.0f);
  EXPECT_EQ(cf_table2_lookup(&t, 1e30f, -1e30f), 5.0f);
  EXPECT_EQ(cf_table2_lookup(&t, kNaNf, kNaNf), 12.0f);  // NaN clamps to the first point
  EXPECT_EQ(cf_table2_lookup(&t, kInff, kInff), 300.0f);
}

TEST(CfTable, BindsACurveIncludingASinglePoint) {
  cf_table1 t;
  ASSERT_EQ(cf_table1_bind(&t, kY.data(), kY.size(), kZ.data(), kY.size()), CF_OK);
  EXPECT_EQ(cf_table1_lookup(&t, 150.0f), 0.5f * 12.0f + 0.5f * -3.5f);
  EXPECT_EQ(cf_table1_lookup(&t, -5.0f), 12.0f);
  const float one_x = 3.0f, one_v = 42.0f;
  ASSERT_EQ(cf_table1_bind(&t, &one_x, 1, &one_v, 1), CF_OK);
  EXPECT_EQ(cf_table1_lookup(&t, -1e9f), 42.0f);
  EXPECT_EQ(cf_table1_lookup(&t, 1e9f), 42.0f);
}

TEST(CfTable, RejectsEachMalformedInputWithItsCodeAndLeavesTheTableUnbound) {
  cf_table2 t;
  auto bind = [&](const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z) {
    return cf_table2_bind(&t, x.data(), x.size(), y.data(), y.size(), z.data(), z.size());
  };
  std::vector<float> z_short(kZ.begin(), kZ.end() - 1);
  EXPECT_EQ(bind(kX, kY, z_short), CF_ERR_SIZE);
  EXPECT_EQ(cf_table2_check(&t), CF_ERR_UNBOUND);
  EXPECT_EQ(cf_table2_lookup(&t, 1.0f, 1.0f), 0.0f);
  std::vector<float> x_bad = kX;
  x_bad[1] = -10.0f;  // repeated breakpoint
  EXPECT_EQ(bind(x_bad, kY, kZ), CF_ERR_AXIS_ORDER);
  x_bad[1] = -20.0f;  // decreasing
  EXPECT_EQ(bind(x_bad, kY, kZ), CF_ERR_AXIS_ORDER);
  x_bad[1] = kNaNf;
  EXPECT_EQ(bind(x_bad, kY, kZ), CF_ERR_AXIS_NONFINITE);
  std::vector<float> y_bad = kY;
  y_bad.back() = kInff;
  EXPECT_EQ(bind(kX, y_bad, kZ), CF_ERR_AXIS_NONFINITE);
  std::vector<float> z_bad = kZ;
  z_bad[7] = kNaNf;
  EXPECT_EQ(bind(kX, kY, z_bad), CF_ERR_VALUE_NONFINITE);
  z_bad[7] = -kInff;
  EXPECT_EQ(bind(kX, kY, z_bad), CF_ERR_VALUE_NONFINITE);
  EXPECT_EQ(cf_table2_bind(&t, kX.data(), 0, kY.data(), kY.size(), kZ.data(), 0), CF_ERR_EMPTY);
  EXPECT_EQ(cf_table2_bind(&t, nullptr, 3, kY.data(), kY.size(), kZ.data(), kZ.size()), CF_ERR_NULL);
  EXPECT_EQ(cf_table2_bind(&t, kX.data(), 3, kY.data(), kY.size(), nullptr, kZ.size()), CF_ERR_NULL);
  EXPECT_EQ(cf_table2_bind(nullptr, kX.data(), 3, kY.data(), kY.size(), kZ.data(), kZ.size()), CF_ERR_NULL);
  EXPECT_EQ(cf_table2_check(&t), CF_ERR_UNBOUND);
  // Sizes whose product would overflow size_t are refused before any multiplication matters.
  const std::size_t huge = std::numeric_limits<std::size_t>::max() / 2;
  EXPECT_EQ(cf_table2_bind(&t, kX.data(), huge, kY.data(), huge, kZ.data(), 1), CF_ERR_SIZE);
  cf_table1 c;
  EXPECT_EQ(cf_table1_bind(&c, kX.data(), kX.size(), kZ.data(), kX.size() + 1), CF_ERR_SIZE);
  EXPECT_EQ(cf_table1_lookup(&c, 0.0f), 0.0f);
}

TEST(CfTable, AnUninitialisedOrNullStructIsNeverRead) {
  cf_table2 t;
  std::memset(&t, 0xA5, sizeof t);  // garbage pointers: a lookup must not follow them
  EXPECT_EQ(cf_table2_check(&t), CF_ERR_UNBOUND);
  EXPECT_EQ(cf_table2_lookup(&t, 1.0f, 2.0f), 0.0f);
  EXPECT_EQ(cf_table2_lookup(nullptr, 1.0f, 2.0f), 0.0f);
  EXPECT_EQ(cf_table1_lookup(nullptr, 1.0f), 0.0f);
  EXPECT_EQ(cf_table1_check(nullptr), CF_ERR_NULL);
}

TEST(CfTable, AxisCheckNamesTheOffendingBreakpoint) {
  const std::vector<float> x = {0.0f, 1.0f, 2.0f, 2.0f, 3.0f};
  std::size_t bad = 99;
  EXPECT_EQ(cf_axis_check(x.data(), x.size(), &bad), CF_ERR_AXIS_ORDER);
  EXPECT_EQ(bad, 3u);
  EXPECT_EQ(cf_axis_check(x.data(), 3, &bad), CF_OK);
  std::vector<float> big(CF_TABLE_AXIS_MAX + 1u);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<float>(i);
  EXPECT_EQ(cf_axis_check(big.data(), big.size(), nullptr), CF_ERR_SIZE);
}

TEST(CfTable, RawLookupsGuardNullAndEmpty) {
  EXPECT_EQ(cf_lut1(nullptr, 3, kZ.data(), 1.0f), 0.0f);
  EXPECT_EQ(cf_lut1(kX.data(), 0, kZ.data(), 1.0f), 0.0f);
  EXPECT_EQ(cf_lut2(kX.data(), 3, kY.data(), 0, kZ.data(), 1.0f, 1.0f), 0.0f);
  cf_real f = -1.0;
  EXPECT_EQ(cf_lut_locate(nullptr, 5, 1.0f, &f), 0u);
  EXPECT_EQ(f, 0.0f);
  EXPECT_EQ(cf_lut_locate(kY.data(), kY.size(), 400.0f, nullptr), 1u);
}

// The 3-D table (issue 21: regen tables over battery temperature x SOC x
// speed): on every node plane of the first axis it is the 2-D table of that
// plane bit for bit; inside it equals a trilinear interpolation computed by
// hand; it clamps at every edge, equals the raw cf_lut3, and binding refuses
// what cf_table2 refuses plus a value count that is not nx * ny * nz.
const std::vector<float> kT = {0.0f, 25.0f, 41.0f};  // temperature, first axis

std::vector<float> cube() {
  std::vector<float> w(kT.size() * kX.size() * kY.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = kZ[i % kZ.size()] * (1.0f + 0.25f * static_cast<float>(i / kZ.size()));
  return w;
}

TEST(CfTable3, EqualsTheBilinearTableOnEveryNodePlaneAndTheHandTrilinearInside) {
  const std::vector<float> w = cube();
  cf_table3 t;
  ASSERT_EQ(cf_table3_bind(&t, kT.data(), kT.size(), kX.data(), kX.size(), kY.data(), kY.size(), w.data(), w.size()),
            CF_OK);
  EXPECT_EQ(cf_table3_check(&t), CF_OK);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> qx(-30.0f, 60.0f), qy(-1000.0f, 9000.0f), qt(-20.0f, 60.0f);
  const std::size_t plane = kX.size() * kY.size();
  for (std::size_t k = 0; k < kT.size(); ++k) {
    cf_table2 p;
    ASSERT_EQ(cf_table2_bind(&p, kX.data(), kX.size(), kY.data(), kY.size(), &w[k * plane], plane), CF_OK);
    for (int n = 0; n < 500; ++n) {
      const float a = qx(rng), b = qy(rng);
      EXPECT_EQ(cf_table3_lookup(&t, kT[k], a, b), cf_table2_lookup(&p, a, b)) << k << ": " << a << ", " << b;
    }
  }
  // Interior point by hand: T = 10 (0.4 of 0 .. 25), x = 21.25 (0.5 of 2.5 .. 40), y = 650 (0.368 of 300 .. 1250).
  const float ft = 10.0f / 25.0f, fx = (21.25f - 2.5f) / 37.5f, fy = (650.0f - 300.0f) / 950.0f;
  auto at = [&](std::size_t it, std::size_t ix, std::size_t iy) { return w[(it * kX.size() + ix) * kY.size() + iy]; };
  auto bil = [&](std::size_t it) {
    const float lo = (1 - fy) * at(it, 1, 1) + fy * at(it, 1, 2), hi = (1 - fy) * at(it, 2, 1) + fy * at(it, 2, 2);
    return (1 - fx) * lo + fx * hi;
  };
  const double hand = (1 - ft) * static_cast<double>(bil(0)) + ft * static_cast<double>(bil(1));
  EXPECT_NEAR(cf_table3_lookup(&t, 10.0f, 21.25f, 650.0f), hand, 1e-5 * std::fabs(hand) + 1e-6);
  // Clamped at every edge; the raw lookup agrees bit for bit.
  EXPECT_EQ(cf_table3_lookup(&t, -40.0f, -99.0f, -5000.0f), at(0, 0, 0));
  EXPECT_EQ(cf_table3_lookup(&t, 99.0f, 99.0f, 99999.0f), at(2, 2, 4));
  for (int n = 0; n < 2000; ++n) {
    const float c = qt(rng), a = qx(rng), b = qy(rng);
    EXPECT_EQ(cf_table3_lookup(&t, c, a, b),
              cf_lut3(kT.data(), kT.size(), kX.data(), kX.size(), kY.data(), kY.size(), w.data(), c, a, b));
  }
}

TEST(CfTable3, RejectsEachMalformedInputAndAnUnboundTableIsNeverRead) {
  const std::vector<float> w = cube();
  cf_table3 t;
  auto bind = [&](const std::vector<float>& a, const std::vector<float>& v) {
    return cf_table3_bind(&t, a.data(), a.size(), kX.data(), kX.size(), kY.data(), kY.size(), v.data(), v.size());
  };
  std::vector<float> w_short(w.begin(), w.end() - 1);
  EXPECT_EQ(bind(kT, w_short), CF_ERR_SIZE);
  EXPECT_EQ(cf_table3_check(&t), CF_ERR_UNBOUND);
  EXPECT_EQ(cf_table3_lookup(&t, 1.0f, 1.0f, 1.0f), 0.0f);
  std::vector<float> t_bad = kT;
  t_bad[2] = 25.0f;
  EXPECT_EQ(bind(t_bad, w), CF_ERR_AXIS_ORDER);
  t_bad[2] = kNaNf;
  EXPECT_EQ(bind(t_bad, w), CF_ERR_AXIS_NONFINITE);
  std::vector<float> w_bad = w;
  w_bad[20] = kInff;
  EXPECT_EQ(bind(kT, w_bad), CF_ERR_VALUE_NONFINITE);
  EXPECT_EQ(cf_table3_bind(&t, kT.data(), 3, kX.data(), 3, kY.data(), 5, nullptr, w.size()), CF_ERR_NULL);
  EXPECT_EQ(cf_table3_bind(nullptr, kT.data(), 3, kX.data(), 3, kY.data(), 5, w.data(), w.size()), CF_ERR_NULL);
  const std::size_t huge = std::numeric_limits<std::size_t>::max() / 4;
  EXPECT_EQ(cf_table3_bind(&t, kT.data(), huge, kX.data(), huge, kY.data(), huge, w.data(), 1), CF_ERR_SIZE);
  std::memset(&t, 0xA5, sizeof t);
  EXPECT_EQ(cf_table3_check(&t), CF_ERR_UNBOUND);
  EXPECT_EQ(cf_table3_lookup(&t, 1.0f, 2.0f, 3.0f), 0.0f);
  EXPECT_EQ(cf_table3_lookup(nullptr, 1.0f, 2.0f, 3.0f), 0.0f);
  EXPECT_EQ(cf_lut3(kT.data(), 3, kX.data(), 3, kY.data(), 0, w.data(), 1.0f, 1.0f, 1.0f), 0.0f);
}

TEST(CfStatus, EveryCodeHasItsOwnMessage) {
  std::vector<std::string> seen;
  for (int c = CF_ERR_UNBOUND; c <= CF_OK; ++c) {
    const std::string m = cf_strerror(c);
    EXPECT_FALSE(m.empty());
    for (const auto& s : seen) EXPECT_NE(m, s) << c;
    seen.push_back(m);
  }
  EXPECT_STREQ(cf_strerror(12345), "unknown runtime error code");
  EXPECT_EQ(CF_BLEND_EBADPARAM, CF_ERR_BADPARAM);  // the blend codes are the shared codes
}

TEST(CfBlend, FrictionForceOfAMalformedStructReadsNothing) {
  cf_blend_params p{};
  EXPECT_EQ(cf_blend_friction_force(nullptr, 0.5), 0.0);
  p.curve_n = CF_BLEND_CURVE_MAX + 1;
  EXPECT_EQ(cf_blend_friction_force(&p, 0.5), 0.0);
  p.curve_n = 0;
  EXPECT_EQ(cf_blend_friction_force(&p, 0.5), 0.0);
}

}  // namespace
