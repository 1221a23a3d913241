#include "core/lut.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "support/test_support.hpp"

namespace {

using cf::Axis;
using cf::Lut1;
using cf::Lut2;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Irregular, asymmetric breakpoints (a motor temperature-like axis, degC).
const std::vector<double> kIrregular = {-40.0, -25.0, -3.5, 0.0, 12.0, 20.0, 45.5, 90.0, 91.0, 150.0};

// The text of the cf::UserError thrown by f, or "" (and a failure) if none is.
std::string user_error_text(const std::function<void()>& f, std::size_t* problems = nullptr) {
  try {
    f();
  } catch (const cf::UserError& e) {
    if (problems) *problems = e.problems().size();
    return e.what();
  }
  ADD_FAILURE() << "no cf::UserError thrown";
  return "";
}

::testing::AssertionResult Mentions(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << part << "\" not in:\n" << text;
}

std::vector<double> random_points(std::mt19937_64& rng, double lo, double hi, std::size_t n) {
  std::uniform_real_distribution<double> d(lo, hi);
  std::vector<double> p(n);
  for (auto& v : p) v = d(rng);
  return p;
}

// ---- Axis construction --------------------------------------------------------

TEST(Axis, StoresBreakpoints) {
  const Axis a(kIrregular, "temp_degC");
  EXPECT_EQ(a.size(), kIrregular.size());
  EXPECT_EQ(a.values(), kIrregular);
  EXPECT_EQ(a.front(), -40.0);
  EXPECT_EQ(a.back(), 150.0);
  EXPECT_EQ(a[2], -3.5);
  EXPECT_EQ(a.what(), "temp_degC");
  EXPECT_FALSE(a.is_uniform());
  EXPECT_FALSE(a.uses_fast_path());
}

TEST(Axis, DetectsUniform) {
  EXPECT_TRUE(Axis({0.0, 50.0, 100.0, 150.0}).is_uniform());
  EXPECT_TRUE(Axis({0.0, 50.0, 100.0, 150.0}).uses_fast_path());
  EXPECT_TRUE(Axis({3.0}).is_uniform());
  EXPECT_TRUE(Axis({3.0, 7.0}).is_uniform());
  EXPECT_TRUE(Axis::range(0, 8500, 50).is_uniform());
  EXPECT_TRUE(Axis::range(0, 100, 0.1).is_uniform());  // 0.1 steps round, within 1e-12 of the span
  EXPECT_FALSE(Axis({0.0, 50.0, 100.0, 151.0}).is_uniform());
  // A perturbation of 1e-9 of the span is far beyond the 1e-12 tolerance.
  EXPECT_FALSE(Axis({0.0, 50.0, 100.0 + 150e-9, 150.0}).is_uniform());
  const Axis forced = Axis::range(0, 8500, 50).with_binary_search();
  EXPECT_TRUE(forced.is_uniform());
  EXPECT_FALSE(forced.uses_fast_path());
}

TEST(Axis, UniformFactory) {
  const Axis a = Axis::uniform(-20.0, 2.5, 9, "x");
  ASSERT_EQ(a.size(), 9u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], -20.0 + static_cast<double>(i) * 2.5);
  EXPECT_TRUE(a.is_uniform());
  EXPECT_EQ(Axis::uniform(4.0, 1.0, 1).size(), 1u);
}

TEST(Axis, RangeCountsAndEndpoints) {
  struct Case {
    double first, last, step;
    std::size_t count;
  };
  for (const Case& c : {Case{0, 8500, 50, 171}, Case{0, 255, 0.5, 511}, Case{0, 100, 5, 21},
                        Case{0, 0.3, 0.1, 4}, Case{0, 1, 0.1, 11}, Case{-1, 1, 0.25, 9},
                        Case{5, 5, 1, 1}, Case{0, 10, 3, 4}}) {
    SCOPED_TRACE(std::to_string(c.first) + ":" + std::to_string(c.step) + ":" + std::to_string(c.last));
    const Axis a = Axis::range(c.first, c.last, c.step);
    ASSERT_EQ(a.size(), c.count);
    EXPECT_EQ(a.front(), c.first);
    // Exact last breakpoint when the range lands on it; 0:3:10 stops at 9.
    const double expected_last = c.first + static_cast<double>(c.count - 1) * c.step;
    EXPECT_EQ(a.back(), std::fabs(expected_last - c.last) < 1e-9 ? c.last : expected_last);
    // Interior breakpoints are first + i*step, not accumulated sums.
    for (std::size_t i = 0; i + 1 < a.size(); ++i)
      EXPECT_EQ(a[i], c.first + static_cast<double>(i) * c.step) << "i = " << i;
    EXPECT_TRUE(a.is_uniform());
  }
  EXPECT_EQ(Axis::range(0, 8500, 50).back(), 8500.0);
  EXPECT_EQ(Axis::range(0, 255, 0.5).back(), 255.0);
  EXPECT_EQ(Axis::range(0, 0.3, 0.1).back(), 0.3);
}

// ---- Axis errors ----------------------------------------------------------------

TEST(AxisErrors, Empty) {
  const std::string t = user_error_text([] { Axis({}, "soc_pct"); });
  EXPECT_TRUE(Mentions(t, "soc_pct"));
  EXPECT_TRUE(Mentions(t, "no breakpoints"));
}

TEST(AxisErrors, NonFinite) {
  for (double bad : {kNaN, kInf, -kInf}) {
    const std::string t = user_error_text([bad] { Axis({0.0, 1.0, bad, 3.0}, "speed_rpm"); });
    EXPECT_TRUE(Mentions(t, "speed_rpm: breakpoint [2] = "));
    EXPECT_TRUE(Mentions(t, "not finite"));
  }
  EXPECT_TRUE(Mentions(user_error_text([] { Axis({kNaN}, "a"); }), "a: breakpoint [0] = nan"));
}

TEST(AxisErrors, EqualBreakpointsNameIndexAndValues) {
  const std::string t = user_error_text([] { Axis({0.0, 1.0, 2.5, 2.5, 4.0}, "torque_Nm"); });
  EXPECT_TRUE(Mentions(t, "torque_Nm: breakpoint [3] = 2.5 is not greater than [2] = 2.5: "
                          "breakpoints must be strictly increasing"));
}

TEST(AxisErrors, Decreasing) {
  const std::string t = user_error_text([] { Axis({0.0, 5.0, 4.0}, "v_kph"); });
  EXPECT_TRUE(Mentions(t, "v_kph: breakpoint [2] = 4 is not greater than [1] = 5"));
}

TEST(AxisErrors, ReportsEveryBadBreakpointAtOnce) {
  std::size_t n = 0;
  const std::string t = user_error_text([] { Axis({0.0, 0.0, kNaN, 3.0, 2.0, kInf}, "ax"); }, &n);
  EXPECT_EQ(n, 4u) << t;
  EXPECT_TRUE(Mentions(t, "breakpoint [1] = 0 is not greater than [0] = 0"));
  EXPECT_TRUE(Mentions(t, "breakpoint [2] = nan is not finite"));
  EXPECT_TRUE(Mentions(t, "breakpoint [4] = 2 is not greater than [3] = 3"));
  EXPECT_TRUE(Mentions(t, "breakpoint [5] = inf is not finite"));
}

TEST(AxisErrors, CapsTheList) {
  std::vector<double> v(100, 1.0);  // 99 repeats
  std::size_t n = 0;
  const std::string t = user_error_text([&] { Axis(v, "flat"); }, &n);
  EXPECT_EQ(n, 11u);
  EXPECT_TRUE(Mentions(t, "breakpoint [10] = 1 is not greater than [9] = 1"));
  EXPECT_FALSE(Mentions(t, "breakpoint [11]"));
  EXPECT_TRUE(Mentions(t, "flat: ... and 89 more"));
}

TEST(AxisErrors, Factories) {
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::range(0, 10, 0, "r"); }), "r: step = 0"));
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::range(0, 10, -1, "r"); }), "r: step = -1"));
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::range(10, 0, 1, "r"); }), "last must be >= first"));
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::range(kNaN, 1, 1, "r"); }), "r: first"));
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::range(0, kInf, 1, "r"); }), "r: last"));
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::range(0, 1, kNaN, "r"); }), "r: step = nan"));
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::range(0, 1e300, 1e-300, "r"); }), "more than"));
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::uniform(0, 1, 0, "u"); }), "u: count = 0"));
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::uniform(0, 0, 5, "u"); }), "u: step = 0"));
  EXPECT_TRUE(Mentions(user_error_text([] { Axis::uniform(kInf, 1, 5, "u"); }), "u: first"));
}

// ---- locate -----------------------------------------------------------------------

TEST(AxisLocate, ClampsAndSingleBreakpoint) {
  for (const Axis& a : {Axis(kIrregular), Axis::range(0, 90, 10), Axis::range(0, 90, 10).with_binary_search()}) {
    const std::size_t n = a.size();
    for (double x : {a.front() - 1.0, a.front(), -kInf, kNaN}) {
      const Axis::Cell c = a.locate_clamped(x);
      EXPECT_EQ(c.i, 0u) << x;
      EXPECT_EQ(c.t, 0.0) << x;
    }
    for (double x : {a.back(), a.back() + 1.0, kInf}) {
      const Axis::Cell c = a.locate_clamped(x);
      EXPECT_EQ(c.i, n - 2) << x;
      EXPECT_EQ(c.t, 1.0) << x;
    }
  }
  const Axis one({7.0});
  for (double x : {-1.0, 7.0, 8.0, kNaN, kInf}) {
    EXPECT_EQ(one.locate_clamped(x).i, 0u);
    EXPECT_EQ(one.locate_clamped(x).t, 0.0);
  }
}

TEST(AxisLocate, BreakpointsStartTheirInterval) {
  // On -3:0.01:7, (x_k - x_0) / step rounds below k for 53 of the breakpoints,
  // so the fast path must correct its first guess.
  for (const Axis& a : {Axis::range(0, 100, 0.1), Axis::range(-3, 7, 0.01), Axis(kIrregular)}) {
    for (std::size_t k = 0; k + 1 < a.size(); ++k) {
      const Axis::Cell c = a.locate_clamped(a[k]);
      ASSERT_EQ(c.i, k);
      ASSERT_EQ(c.t, 0.0);
      const Axis::Cell below = a.locate_clamped(std::nextafter(a[k + 1], -kInf));
      ASSERT_EQ(below.i, k);
      ASSERT_LE(below.t, 1.0);  // may round to 1
    }
  }
}

TEST(AxisLocate, FastAndBinarySearchAgreeBitForBit) {
  std::mt19937_64 rng(20240611);
  for (const Axis& fast : {Axis::range(0, 8500, 50), Axis::range(0, 100, 0.1), Axis::range(-1, 1, 0.25),
                           Axis::range(-3, 7, 0.01), Axis::uniform(1000, 0.125, 400), Axis({2.0, 3.0})}) {
    ASSERT_TRUE(fast.uses_fast_path());
    const Axis slow = fast.with_binary_search();
    std::vector<double> xs = random_points(rng, fast.front() - 1.0, fast.back() + 1.0, 20000);
    for (std::size_t k = 0; k < fast.size(); ++k) {  // on and either side of every breakpoint
      xs.push_back(fast[k]);
      xs.push_back(std::nextafter(fast[k], -kInf));
      xs.push_back(std::nextafter(fast[k], kInf));
    }
    for (double x : xs) {
      const Axis::Cell a = fast.locate_clamped(x), b = slow.locate_clamped(x);
      ASSERT_EQ(a.i, b.i) << "x = " << x;
      ASSERT_EQ(a.t, b.t) << "x = " << x;
      ASSERT_GE(a.t, 0.0);
      ASSERT_LE(a.t, 1.0);
    }
  }
}

TEST(AxisLocate, HintedAgreesBitForBitWhateverTheHint) {
  std::mt19937_64 rng(77);
  for (const Axis& a : {Axis(kIrregular), Axis::range(0, 8500, 50), Axis({2.0, 3.0}), Axis({5.0})}) {
    std::vector<double> xs = random_points(rng, a.front() - 5.0, a.back() + 5.0, 5000);
    for (std::size_t k = 0; k < a.size(); ++k) {
      xs.push_back(a[k]);
      xs.push_back(std::nextafter(a[k], -kInf));
      xs.push_back(std::nextafter(a[k], kInf));
    }
    xs.insert(xs.end(), {kNaN, kInf, -kInf});
    std::size_t walking = 0;  // the hint a simulator keeps: the previous query's interval
    for (double x : xs) {
      const Axis::Cell want = a.locate_clamped(x);
      const Axis::Cell got = a.locate_near(x, walking);
      ASSERT_EQ(got.i, want.i) << "x = " << x;
      ASSERT_EQ(got.t, want.t) << "x = " << x;
      for (std::size_t start : {std::size_t{0}, a.size() / 2, a.size(), std::size_t{1} << 40}) {  // any hint is safe
        std::size_t h = start;
        const Axis::Cell c = a.locate_near(x, h);
        ASSERT_EQ(c.i, want.i) << "x = " << x << ", hint " << start;
        ASSERT_EQ(c.t, want.t) << "x = " << x << ", hint " << start;
        ASSERT_LE(h + 2, std::max<std::size_t>(a.size(), 2)) << "the hint is left inside the axis";
      }
    }
  }
}

// ---- Lut1 --------------------------------------------------------------------------

TEST(Lut1, ReproducesLinearFunction) {
  std::mt19937_64 rng(1);
  const auto f = [](double x) { return 1.5 - 0.75 * x; };
  for (const Axis& ax : {Axis(kIrregular), Axis::range(-40, 150, 2.5), Axis::range(-40, 150, 2.5).with_binary_search()}) {
    std::vector<double> y;
    for (double x : ax.values()) y.push_back(f(x));
    const Lut1 t(ax, y, "curve");
    for (double x : random_points(rng, ax.front(), ax.back(), 5000)) CF_EXPECT_CLOSE(t.clamped(x), f(x), 1e-12);
    for (std::size_t i = 0; i < ax.size(); ++i) EXPECT_EQ(t.clamped(ax[i]), y[i]);  // exact at nodes
  }
}

TEST(Lut1, ClampsAtTheEnds) {
  const Lut1 t(Axis({0.0, 1.0, 3.0}), {3.0, 1e-8, -2.0});
  EXPECT_EQ(t.clamped(-5.0), 3.0);
  EXPECT_EQ(t.clamped(-kInf), 3.0);
  EXPECT_EQ(t.clamped(kNaN), 3.0);
  EXPECT_EQ(t.clamped(3.0), -2.0);
  EXPECT_EQ(t.clamped(1e9), -2.0);
  EXPECT_EQ(t.clamped(kInf), -2.0);
  EXPECT_EQ(t.clamped(1.0), 1e-8);
  CF_EXPECT_CLOSE(t.clamped(2.0), -1.0 + 0.5e-8, 1e-15);
}

TEST(Lut1, SingleBreakpointIsConstant) {
  const Lut1 t(Axis({4.0}), {42.0});
  for (double x : {-1e9, 3.9, 4.0, 4.1, 1e9, kNaN}) EXPECT_EQ(t.clamped(x), 42.0);
}

TEST(Lut1, Errors) {
  std::string t = user_error_text([] { Lut1(Axis({0.0, 1.0, 2.0}, "soc_pct"), {1.0, 2.0}, "ocv_V"); });
  EXPECT_TRUE(Mentions(t, "ocv_V: 2 values for 3 breakpoints of soc_pct"));
  std::size_t n = 0;
  t = user_error_text([] { Lut1(Axis({0.0, 1.0, 2.0}), {1.0, kNaN, kInf}, "ocv_V"); }, &n);
  EXPECT_EQ(n, 2u);
  EXPECT_TRUE(Mentions(t, "ocv_V: value [1] = nan is not finite"));
  EXPECT_TRUE(Mentions(t, "ocv_V: value [2] = inf is not finite"));
  EXPECT_TRUE(Mentions(user_error_text([] { Lut1(Axis(), {}, "empty_t"); }), "empty_t"));
}

// ---- Lut2 --------------------------------------------------------------------------

double bilinear_fn(double x, double y) { return 2.0 - 0.5 * x + 0.25 * y + 0.125 * x * y; }

Lut2 sample(const Axis& x, const Axis& y, double (*f)(double, double)) {
  std::vector<double> z;
  for (double xi : x.values())
    for (double yj : y.values()) z.push_back(f(xi, yj));
  return Lut2(x, y, std::move(z), "map");
}

TEST(Lut2, LayoutIsRowMajorYFastest) {
  const Lut2 t(Axis({0.0, 1.0}), Axis({0.0, 10.0, 20.0}), {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(t.at(0, 2), 3.0);
  EXPECT_EQ(t.at(1, 0), 4.0);
  EXPECT_EQ(t.clamped(1.0, 10.0), 5.0);
  EXPECT_EQ(t.clamped(0.0, 20.0), 3.0);
  EXPECT_EQ(t.x().size(), 2u);
  EXPECT_EQ(t.y().size(), 3u);
  EXPECT_EQ(t.values().size(), 6u);
}

TEST(Lut2, ReproducesBilinearFunction) {
  std::mt19937_64 rng(2);
  const Axis xu = Axis::range(-4, 6, 0.5), yu = Axis::range(-2, 8, 0.25);
  const Axis xn({-4.0, -3.7, -1.0, 0.0, 0.3, 2.0, 5.9, 6.0}), yn({-2.0, -1.5, 0.0, 4.0, 4.1, 8.0});
  struct Grid {
    Axis x, y;
  };
  for (const Grid& g : {Grid{xu, yu}, Grid{xn, yn}, Grid{xu, yn}, Grid{xu.with_binary_search(), yu.with_binary_search()}}) {
    const Lut2 t = sample(g.x, g.y, bilinear_fn);
    const auto xs = random_points(rng, g.x.front(), g.x.back(), 4000);
    const auto ys = random_points(rng, g.y.front(), g.y.back(), 4000);
    for (std::size_t k = 0; k < xs.size(); ++k)
      CF_EXPECT_CLOSE(t.clamped(xs[k], ys[k]), bilinear_fn(xs[k], ys[k]), 1e-12);
    for (std::size_t i = 0; i < g.x.size(); ++i)
      for (std::size_t j = 0; j < g.y.size(); ++j) EXPECT_EQ(t.clamped(g.x[i], g.y[j]), t.at(i, j));
  }
}

TEST(Lut2, ClampsAtEdgesAndCorners) {
  const Axis x({0.0, 1.0, 4.0}), y({-10.0, 0.0, 10.0, 30.0});
  const Lut2 t = sample(x, y, bilinear_fn);
  // Corners, from outside in both directions.
  EXPECT_EQ(t.clamped(-1.0, -100.0), t.at(0, 0));
  EXPECT_EQ(t.clamped(-kInf, 1e9), t.at(0, 3));
  EXPECT_EQ(t.clamped(9.0, -11.0), t.at(2, 0));
  EXPECT_EQ(t.clamped(kInf, kInf), t.at(2, 3));
  EXPECT_EQ(t.clamped(kNaN, kNaN), t.at(0, 0));
  // Edges: one coordinate clamped, the other interpolated.
  for (double v : {-10.0, -3.0, 0.0, 17.0, 30.0}) {
    CF_EXPECT_CLOSE(t.clamped(-5.0, v), bilinear_fn(0.0, v), 1e-12);
    CF_EXPECT_CLOSE(t.clamped(50.0, v), bilinear_fn(4.0, v), 1e-12);
  }
  for (double u : {0.0, 0.4, 2.5, 4.0}) {
    CF_EXPECT_CLOSE(t.clamped(u, -99.0), bilinear_fn(u, -10.0), 1e-12);
    CF_EXPECT_CLOSE(t.clamped(u, 31.0), bilinear_fn(u, 30.0), 1e-12);
  }
}

TEST(Lut2, UniformAndNonUniformPathsAgree) {
  std::mt19937_64 rng(3);
  // Same breakpoints twice: the fast path and the forced binary search.
  const Axis xu = Axis::range(0, 100, 5), yu = Axis::range(0, 8500, 50);
  const auto f = [](double x, double y) { return std::sin(0.05 * x) * std::cos(1e-3 * y) * 250.0; };
  std::vector<double> z;
  for (double xi : xu.values())
    for (double yj : yu.values()) z.push_back(f(xi, yj));
  const Lut2 fast(xu, yu, z), slow(xu.with_binary_search(), yu.with_binary_search(), z);
  ASSERT_TRUE(fast.x().uses_fast_path() && fast.y().uses_fast_path());
  ASSERT_FALSE(slow.x().uses_fast_path() || slow.y().uses_fast_path());

  // Same breakpoints except a perturbation in the last y interval, which makes
  // that axis non-uniform; queries stay clear of the perturbed intervals.
  std::vector<double> yp = yu.values();
  yp[yp.size() - 2] += 1e-3;
  const Axis ypert(yp);
  ASSERT_FALSE(ypert.is_uniform());
  const Lut2 pert(xu, ypert, z);

  const auto xs = random_points(rng, -10, 110, 20000);
  const auto ys = random_points(rng, -100, 8400, 20000);
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const double a = fast.clamped(xs[k], ys[k]);
    ASSERT_EQ(a, slow.clamped(xs[k], ys[k])) << xs[k] << ", " << ys[k];
    ASSERT_EQ(a, pert.clamped(xs[k], ys[k])) << xs[k] << ", " << ys[k];
  }
}

TEST(Lut2, HintedLookupsAgreeBitForBit) {
  std::mt19937_64 rng(9);
  const Axis x(kIrregular), y = Axis::range(0, 8500, 50);
  std::vector<double> z, y1;
  for (double xi : x.values())
    for (double yj : y.values()) z.push_back(std::sin(0.05 * xi) * std::cos(1e-3 * yj) * 250.0);
  for (double xi : x.values()) y1.push_back(xi * xi);
  const Lut2 t(x, y, z);
  const Lut1 c(x, y1);
  Lut2::Hint h2;
  std::size_t h1 = 3;
  // A slow random walk (as a simulator's queries) and jumps across and off the table.
  double qx = 0.0, qy = 4000.0;
  std::normal_distribution<double> step(0.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    qx += (k % 500 == 0) ? 80.0 * step(rng) : 0.5 * step(rng);
    qy += (k % 700 == 0) ? 5000.0 * step(rng) : 20.0 * step(rng);
    ASSERT_EQ(t.clamped_near(qx, qy, h2), t.clamped(qx, qy)) << qx << ", " << qy;
    ASSERT_EQ(c.clamped_near(qx, h1), c.clamped(qx)) << qx;
  }
}

TEST(Lut2, SingleBreakpointAxes) {
  const Axis one({5.0}), three({0.0, 1.0, 3.0});
  const Lut2 row(one, three, {1.0, 2.0, 4.0});  // 1 x 3: constant along x
  const Lut2 col(three, one, {1.0, 2.0, 4.0});  // 3 x 1: constant along y
  const Lut2 dot(one, one, {7.0});
  for (double other : {-1e9, 0.0, 5.0, 1e9, kNaN}) {
    EXPECT_EQ(row.clamped(other, 0.5), 1.5);
    EXPECT_EQ(row.clamped(other, 2.0), 3.0);
    EXPECT_EQ(row.clamped(other, 9.0), 4.0);
    EXPECT_EQ(col.clamped(0.5, other), 1.5);
    EXPECT_EQ(col.clamped(-1.0, other), 1.0);
    EXPECT_EQ(dot.clamped(other, other), 7.0);
  }
}

TEST(Lut2, Errors) {
  std::string t = user_error_text([] {
    Lut2(Axis({0.0, 1.0}, "speed_rpm"), Axis({0.0, 1.0, 2.0}, "torque_Nm"), std::vector<double>(5, 0.0), "loss_W");
  });
  EXPECT_TRUE(Mentions(t, "loss_W: 5 values for 2 x 3 breakpoints of speed_rpm x torque_Nm: need 6"));
  std::size_t n = 0;
  t = user_error_text([] { Lut2(Axis({0.0, 1.0}), Axis({0.0, 1.0, 2.0}), {0, 1, 2, 3, kNaN, 5}, "loss_W"); }, &n);
  EXPECT_EQ(n, 1u);
  EXPECT_TRUE(Mentions(t, "loss_W: value [1][1] = nan is not finite"));
  std::vector<double> all_bad(40, kNaN);
  t = user_error_text([&] { Lut2(Axis::range(0, 3, 1), Axis::range(0, 9, 1), all_bad, "nan_map"); }, &n);
  EXPECT_EQ(n, 11u);
  EXPECT_TRUE(Mentions(t, "nan_map: ... and 30 more"));
  EXPECT_TRUE(Mentions(user_error_text([] { Lut2(Axis(), Axis({1.0}), {}, "e2"); }), "e2"));
}

}  // namespace
