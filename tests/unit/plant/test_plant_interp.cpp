// The plant kernels' search and lerp (src/plant/plant_interp.h): the clamping
// rule, exactness at the breakpoints, and every search (binary, uniform
// guess, hinted walk) giving the same cell bit for bit.
#include "plant_interp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

const std::vector<double> kIrregular = {-40.0, -25.0, -3.5, 0.0, 12.0, 20.0, 45.5, 90.0, 91.0, 150.0};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(PlantInterp, ClampsBelowAboveAndNaN) {
  const double* x = kIrregular.data();
  const std::size_t n = kIrregular.size();
  for (double v : {-1e300, -40.0, std::numeric_limits<double>::quiet_NaN()}) {
    const plant_cell c = plant_locate(x, n, v);
    EXPECT_EQ(c.i, 0u) << v;
    EXPECT_EQ(c.t, 0.0) << v;
  }
  for (double v : {150.0, 1e300, std::numeric_limits<double>::infinity()}) {
    const plant_cell c = plant_locate(x, n, v);
    EXPECT_EQ(c.i, n - 2) << v;
    EXPECT_EQ(c.t, 1.0) << v;
  }
  const double one[1] = {3.0};
  for (double v : {-1.0, 3.0, 7.0}) {
    const plant_cell c = plant_locate(one, 1, v);
    EXPECT_EQ(c.i, 0u);
    EXPECT_EQ(c.t, 0.0);
  }
}

TEST(PlantInterp, LerpIsExactAtEveryBreakpoint) {
  // y values chosen so that a one-weight form y0 + t (y1 - y0) would not be
  // exact at t = 1 (0.1 + (0.3 - 0.1) != 0.3 in binary).
  const std::vector<double> y = {0.1, 0.3, 0.7, 1e-17, -2.5, 1e10, 3.3, 0.1, 0.2, 0.3};
  const double* x = kIrregular.data();
  const std::size_t n = kIrregular.size();
  for (std::size_t k = 0; k < n; ++k) {
    const plant_cell c = plant_locate(x, n, x[k]);
    EXPECT_EQ(plant_curve_value(y.data(), 1, c), y[k]) << "breakpoint " << k;
  }
  // Half way is the mean, to rounding.
  const plant_cell mid = plant_locate(x, n, 0.5 * (x[3] + x[4]));
  EXPECT_EQ(mid.i, 3u);
  EXPECT_DOUBLE_EQ(plant_curve_value(y.data(), 1, mid), 0.5 * (y[3] + y[4]));
}

TEST(PlantInterp, BilinearReproducesABilinearFunctionAndCorners) {
  const std::vector<double> xs = {0.0, 1.0, 3.0}, ys = {-1.0, 0.5, 2.0, 4.0};
  auto f = [](double a, double b) { return 2.0 + 3.0 * a - 0.5 * b + 0.25 * a * b; };
  std::vector<double> z;
  for (double a : xs)
    for (double b : ys) z.push_back(f(a, b));
  for (std::size_t i = 0; i < xs.size(); ++i)
    for (std::size_t j = 0; j < ys.size(); ++j)
      EXPECT_EQ(plant_map_value(z.data(), ys.size(), ys.size(), 1, plant_locate(xs.data(), 3, xs[i]),
                                plant_locate(ys.data(), 4, ys[j])),
                z[i * ys.size() + j]);
  for (double a : {0.3, 1.7, 2.9})
    for (double b : {-0.9, 1.1, 3.99})
      EXPECT_NEAR(plant_map_value(z.data(), ys.size(), ys.size(), 1, plant_locate(xs.data(), 3, a),
                                  plant_locate(ys.data(), 4, b)),
                  f(a, b), 1e-12);
}

TEST(PlantInterp, EverySearchFindsTheSameCellBitForBit) {
  // A uniform axis whose steps are only nearly equal (0.1 is not binary):
  // the arithmetic guess must be corrected by the walk.
  std::vector<double> u;
  for (int i = 0; i <= 50; ++i) u.push_back(0.1 * i);
  const double inv_step = 50.0 / (u.back() - u.front());
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> d(-0.5, 5.5);
  std::size_t hint = 0, far_hint = 0;
  for (int q = 0; q < 20000; ++q) {
    const double v = q % 7 == 0 ? u[static_cast<std::size_t>(q) % u.size()] : d(rng);  // breakpoints too
    const plant_cell a = plant_locate(u.data(), u.size(), v);
    const plant_cell b = plant_locate_near(u.data(), u.size(), v, &hint);
    far_hint = static_cast<std::size_t>(q) * 7919u;  // any value is safe
    const plant_cell c = plant_locate_near(u.data(), u.size(), v, &far_hint);
    plant_cell g;
    if (!plant_locate_edge(u.data(), u.size(), v, &g)) {
      g.i = plant_guess_inside(u.data(), u.size(), v, inv_step);
      g.t = plant_fraction(u.data(), g.i, v);
      EXPECT_TRUE(u[g.i] <= v && v < u[g.i + 1]) << v;
    }
    for (const plant_cell& o : {b, c, g}) {
      ASSERT_EQ(o.i, a.i) << v;
      ASSERT_TRUE(same_bits(o.t, a.t)) << v;
    }
  }
}

TEST(PlantInterp, HintIsLeftAtTheQuerysInterval) {
  const double* x = kIrregular.data();
  std::size_t hint = 0;
  (void)plant_locate_near(x, kIrregular.size(), 46.0, &hint);
  EXPECT_EQ(hint, 6u);
  EXPECT_TRUE(plant_interval_holds(x, kIrregular.size(), hint, 50.0));
  EXPECT_FALSE(plant_interval_holds(x, kIrregular.size(), hint, 90.0));
  EXPECT_FALSE(plant_interval_holds(x, kIrregular.size(), 9, 150.0));  // never past the last interval
  EXPECT_FALSE(plant_interval_holds(x, kIrregular.size(), 0, std::numeric_limits<double>::quiet_NaN()));
}

}  // namespace
