// The C runtime must evaluate a table the way the C++ toolchain does, to
// float precision (the tables are float32): the same clamping, layout and
// intervals. The runtime linked here is the simulators' build (cf_real =
// double, runtime/cf_real.h); tests/runtime_checks builds the float one.
#include "cf_lut.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/lut.hpp"
#include "support/test_support.hpp"

namespace {

// calforge links the runtime built for the simulators: every runtime header
// it includes must see the same cf_real as the library (the structs' layout
// depends on it), and the tuner needs double.
TEST(CfReal, TheSimulatorsRuntimeIsDouble) {
  EXPECT_EQ(sizeof(cf_real), sizeof(double));
  EXPECT_EQ(CF_REAL_MAX, std::numeric_limits<double>::max());
  // The one lerp: exact at both ends, however far apart the ends are.
  for (const cf_real a : {-1e300, -3.5, 0.0, 1e-300, 7.25})
    for (const cf_real b : {-2.0, 0.1, 1e300}) {
      EXPECT_EQ(cf_lerp(a, b, 0.0), a);
      EXPECT_EQ(cf_lerp(a, b, 1.0), b);
    }
  EXPECT_EQ(cf_lerp(2.0, 4.0, 0.25), 2.5);
}

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr float kInff = std::numeric_limits<float>::infinity();

// A table as the generated header holds it (float) and as calforge holds it
// (double, built from the very same float values).
struct Table2 {
  std::vector<float> x, y, z;
  cf::Lut2 lut;
  double scale = 0.0;  // max |z|

  Table2(std::vector<float> xs, std::vector<float> ys, std::vector<float> zs)
      : x(std::move(xs)), y(std::move(ys)), z(std::move(zs)),
        lut(cf::Axis(std::vector<double>(x.begin(), x.end()), "x"),
            cf::Axis(std::vector<double>(y.begin(), y.end()), "y"),
            std::vector<double>(z.begin(), z.end()), "z") {
    for (float v : z) scale = std::max(scale, static_cast<double>(std::fabs(v)));
  }
  float c(float xq, float yq) const { return cf_lut2(x.data(), x.size(), y.data(), y.size(), z.data(), xq, yq); }
};

// Float precision: 1e-6 relative, plus a floor of 1e-6 of the table's largest
// value for results that are small next to the values they come from.
::testing::AssertionResult AgreesToFloat(float c, double cpp, double scale) {
  return ::cf::test::IsClose(static_cast<double>(c), cpp, 1e-6 * scale + 1e-30, 1e-6);
}

// Asymmetric, non-uniform 3 x 5: no symmetry that could hide a transposed index.
Table2 small_table() {
  return Table2({-10.0f, 2.5f, 40.0f}, {0.0f, 300.0f, 1250.0f, 4000.0f, 8500.0f},
                {12.0f, -3.5f, 80.25f, 140.0f, 9.0f,  //
                 -60.0f, 0.125f, 33.0f, -250.0f, 77.0f,  //
                 5.0f, 410.0f, -1.0f, 66.6f, 300.0f});
}

// Uniform 21 x 171 (0:5:100 %, 0:50:8500 rpm), a smooth loss-map-like surface.
Table2 large_table() {
  std::vector<float> x, y, z;
  for (int i = 0; i <= 20; ++i) x.push_back(5.0f * static_cast<float>(i));
  for (int j = 0; j <= 170; ++j) y.push_back(50.0f * static_cast<float>(j));
  for (float xi : x)
    for (float yj : y)
      z.push_back(static_cast<float>(1500.0 * std::sin(0.04 * xi + 0.3) * std::cos(4e-4 * yj) + 0.02 * xi * yj));
  return Table2(std::move(x), std::move(y), std::move(z));
}

void expect_agrees_at_random_points(const Table2& t, unsigned seed) {
  std::mt19937_64 rng(seed);
  const float x0 = t.x.front(), x1 = t.x.back(), y0 = t.y.front(), y1 = t.y.back();
  const float mx = 0.25f * (x1 - x0), my = 0.25f * (y1 - y0);
  std::uniform_real_distribution<float> dx(x0 - mx, x1 + mx), dy(y0 - my, y1 + my);
  int outside = 0;
  for (int k = 0; k < 20000; ++k) {
    const float xq = dx(rng), yq = dy(rng);
    outside += (xq < x0 || xq > x1 || yq < y0 || yq > y1);
    ASSERT_TRUE(AgreesToFloat(t.c(xq, yq), t.lut.clamped(xq, yq), t.scale)) << "at (" << xq << ", " << yq << ")";
  }
  EXPECT_GT(outside, 5000);  // about 5/9 of the points lie outside
}

TEST(CfLut2, AgreesWithLut2OnNonUniformTable) { expect_agrees_at_random_points(small_table(), 11); }

TEST(CfLut2, AgreesWithLut2OnUniformTable) { expect_agrees_at_random_points(large_table(), 12); }

TEST(CfLut2, ExactAtNodesAndClampedEdges) {
  for (const Table2& t : {small_table(), large_table()}) {
    const std::size_t nx = t.x.size(), ny = t.y.size();
    for (std::size_t i = 0; i < nx; ++i)
      for (std::size_t j = 0; j < ny; ++j) ASSERT_EQ(t.c(t.x[i], t.y[j]), t.z[i * ny + j]) << i << ", " << j;
    const float lo = -1e30f, hi = 1e30f;
    EXPECT_EQ(t.c(lo, lo), t.z[0]);
    EXPECT_EQ(t.c(lo, hi), t.z[ny - 1]);
    EXPECT_EQ(t.c(hi, lo), t.z[(nx - 1) * ny]);
    EXPECT_EQ(t.c(hi, hi), t.z[nx * ny - 1]);
    EXPECT_EQ(t.c(-kInff, kInff), t.z[ny - 1]);
    EXPECT_EQ(t.c(kNaNf, kNaNf), t.z[0]);
    for (std::size_t j = 0; j < ny; ++j) {  // x clamped on either side, y on a node
      EXPECT_EQ(t.c(t.x[0] - 1.0f, t.y[j]), t.z[j]);
      EXPECT_EQ(t.c(t.x[nx - 1] + 1.0f, t.y[j]), t.z[(nx - 1) * ny + j]);
    }
  }
}

TEST(CfLut1, AgreesWithLut1) {
  const std::vector<float> x = {-40.0f, -5.0f, 0.0f, 0.5f, 25.0f, 100.0f};
  const std::vector<float> y = {1.0f, -7.5f, 300.0f, 299.0f, 0.0f, 42.0f};
  const cf::Lut1 lut(cf::Axis(std::vector<double>(x.begin(), x.end())), std::vector<double>(y.begin(), y.end()));
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<float> d(-80.0f, 140.0f);
  for (int k = 0; k < 20000; ++k) {
    const float xq = d(rng);
    ASSERT_TRUE(AgreesToFloat(cf_lut1(x.data(), x.size(), y.data(), xq), lut.clamped(xq), 300.0)) << xq;
  }
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(cf_lut1(x.data(), x.size(), y.data(), x[i]), y[i]);
  EXPECT_EQ(cf_lut1(x.data(), x.size(), y.data(), -1e30f), y.front());
  EXPECT_EQ(cf_lut1(x.data(), x.size(), y.data(), 1e30f), y.back());
  EXPECT_EQ(cf_lut1(x.data(), x.size(), y.data(), kNaNf), y.front());
}

TEST(CfLutLocate, MatchesAxisLocate) {
  const Table2 t = small_table();
  const cf::Axis ax(std::vector<double>(t.y.begin(), t.y.end()));
  for (float q : {-1.0f, 0.0f, 150.0f, 300.0f, 301.0f, 4000.0f, 8499.0f, 8500.0f, 9000.0f, kNaNf}) {
    cf_real f = -1.0;
    const std::size_t i = cf_lut_locate(t.y.data(), t.y.size(), q, &f);
    const cf::Axis::Cell c = ax.locate_clamped(q);
    EXPECT_EQ(i, c.i) << q;
    CF_EXPECT_CLOSE(f, c.t, 1e-6);
    EXPECT_GE(f, 0.0f);
    EXPECT_LE(f, 1.0f);
  }
}

TEST(CfLut, SingleBreakpointAxes) {
  const float one[] = {3.0f};
  const float yv[] = {9.0f};
  for (float q : {-1e30f, 2.9f, 3.0f, 3.1f, 1e30f, kNaNf}) EXPECT_EQ(cf_lut1(one, 1, yv, q), 9.0f);

  // 1 x 4 and 4 x 1 against the C++ tables, and 1 x 1.
  const Table2 row({3.0f}, {0.0f, 1.0f, 5.0f, 6.0f}, {2.0f, -4.0f, 8.0f, 1.0f});
  const Table2 col({0.0f, 1.0f, 5.0f, 6.0f}, {3.0f}, {2.0f, -4.0f, 8.0f, 1.0f});
  const Table2 dot({3.0f}, {3.0f}, {-5.0f});
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<float> d(-3.0f, 9.0f);
  for (int k = 0; k < 2000; ++k) {
    const float a = d(rng), b = d(rng);
    ASSERT_TRUE(AgreesToFloat(row.c(a, b), row.lut.clamped(a, b), row.scale)) << a << ", " << b;
    ASSERT_TRUE(AgreesToFloat(col.c(a, b), col.lut.clamped(a, b), col.scale)) << a << ", " << b;
    ASSERT_EQ(dot.c(a, b), -5.0f);
    ASSERT_EQ(row.c(a, 5.0f), 8.0f);  // on a y node, whatever x is
    ASSERT_EQ(col.c(5.0f, b), 8.0f);
  }
}

}  // namespace
