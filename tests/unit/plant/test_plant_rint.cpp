// The Rint battery kernel (src/plant/plant_rint.h, SPEC A.5) against closed
// forms: the quadratic's root at constant power, the derivatives against
// finite differences, the P_max branch, and the charge-magnitude identity
// the regen optimisers rely on.
#include "plant_rint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A 96s pack: V_oc = 350 V, R = 0.12 ohm (P_max = 350^2 / 0.48 = 255.2 kW).
constexpr double kVoc = 350.0, kR = 0.12;

TEST(PlantRint, ConstantPowerCurrentIsTheQuadraticsSmallRoot) {
  for (double p : {-80e3, -1e3, -1.0, 0.0, 1e-6, 1.0, 1e3, 50e3, 200e3, 255e3}) {
    const plant_rint_solution s = plant_rint_solve(kVoc, kR, p);
    ASSERT_EQ(s.power_limited, 0) << p;
    EXPECT_EQ(s.power_W, p);
    // The root of R I^2 - V I + P = 0 nearer 0 (the textbook form, fine away from P ~ 0).
    const double textbook = (kVoc - std::sqrt(kVoc * kVoc - 4.0 * kR * p)) / (2.0 * kR);
    EXPECT_NEAR(s.current_A, textbook, 1e-9 * std::fabs(textbook) + 1e-12) << p;
    // The power balance it solves: V_oc I - R I^2 = P.
    EXPECT_NEAR(kVoc * s.current_A - kR * s.current_A * s.current_A, p, 1e-12 * std::fabs(p) + 1e-12) << p;
    EXPECT_EQ(s.current_A > 0.0, p > 0.0);  // one sign convention: P > 0 discharges, I > 0 discharges
  }
}

TEST(PlantRint, NoCancellationAtSmallPower) {
  // I ~ P / V_oc for P << P_max; the (V - sqrt D)/2R form loses every digit here.
  const double p = 1e-9;
  const plant_rint_solution s = plant_rint_solve(kVoc, kR, p);
  EXPECT_NEAR(s.current_A, p / kVoc, 1e-15 * p / kVoc);
  EXPECT_EQ(plant_rint_solve(kVoc, 0.0, 700.0).current_A, 2.0);  // R = 0: I = P / V_oc exactly
}

TEST(PlantRint, BeyondPmaxDeliversPmaxAndFlags) {
  const double p_max = kVoc * kVoc / (4.0 * kR);
  const plant_rint_solution at = plant_rint_solve(kVoc, kR, p_max);
  EXPECT_EQ(at.power_limited, 0);
  EXPECT_NEAR(at.current_A, kVoc / (2.0 * kR), 1e-9);
  for (double p : {p_max * 1.000001, 2.0 * p_max, 1e300}) {
    const plant_rint_solution s = plant_rint_solve(kVoc, kR, p);
    EXPECT_EQ(s.power_limited, 1) << p;
    EXPECT_EQ(s.current_A, kVoc / (2.0 * kR));
    EXPECT_EQ(s.power_W, kVoc * kVoc / (4.0 * kR));
    EXPECT_TRUE(std::isfinite(s.current_A));
  }
  EXPECT_EQ(plant_rint_di_dp(plant_rint_discriminant(kVoc, kR, 2.0 * p_max)), 0.0);
}

TEST(PlantRint, DerivativesMatchFiniteDifferences) {
  for (double p : {-60e3, -5e3, 0.0, 5e3, 100e3, 240e3}) {
    // Central differences: error ~ h^2 I'''/6 (large near P_max), rounding ~ eps I / h.
    const double h1 = 1e-5 * (std::fabs(p) + 1e3), h = 1e-3 * (std::fabs(p) + 1e3);
    auto i_of = [](double q) { return plant_rint_solve(kVoc, kR, q).current_A; };
    const double d = plant_rint_discriminant(kVoc, kR, p);
    const double fd1 = (i_of(p + h1) - i_of(p - h1)) / (2.0 * h1);
    const double fd2 = (i_of(p + h) - 2.0 * i_of(p) + i_of(p - h)) / (h * h);
    EXPECT_NEAR(plant_rint_di_dp(d), fd1, 1e-6 * fd1) << p;
    EXPECT_NEAR(plant_rint_d2i_dp2(kR, d), fd2, 1e-3 * std::fabs(fd2)) << p;
    EXPECT_GT(plant_rint_d2i_dp2(kR, d), 0.0);  // I(P) is convex: losses grow faster than power
  }
}

TEST(PlantRint, ChargeMagnitudeFormIsTheSameDoubles) {
  // A charging optimiser solves I_c = 2 P_c / (V + sqrt(V^2 + 4 R P_c)); the
  // kernel at P = -P_c gives exactly -I_c.
  for (double pc : {0.1, 3.7e3, 12345.678, 80e3}) {
    const double direct = 2.0 * pc / (kVoc + std::sqrt(kVoc * kVoc + 4.0 * kR * pc));
    const double d = plant_rint_discriminant(kVoc, kR, -pc);
    EXPECT_TRUE(same_bits(-plant_rint_current_d(kVoc, -pc, d), direct)) << pc;
    EXPECT_TRUE(same_bits(d, kVoc * kVoc + 4.0 * kR * pc));
  }
}

TEST(PlantRint, DischargePowerLimitBindsOnCurrentVoltageOrPmax) {
  // Current-bound: I_max = 300 A, V_min far below: P = V I - I^2 R.
  EXPECT_DOUBLE_EQ(plant_rint_discharge_power_limit(kVoc, kR, 0.0, 100.0, 300.0), kVoc * 300.0 - 300.0 * 300.0 * kR);
  // Voltage-bound: V_oc - I R_b >= 320 V -> I = 250 A (< 300 A).
  const double i_v = (kVoc - 320.0) / kR;
  EXPECT_DOUBLE_EQ(plant_rint_discharge_power_limit(kVoc, kR, 0.01, 320.0, 300.0),
                   kVoc * i_v - i_v * i_v * (kR + 0.01));
  // Peak-bound: limits beyond V_oc / 2R give P_max.
  EXPECT_DOUBLE_EQ(plant_rint_discharge_power_limit(kVoc, kR, 0.0, 0.0, 1e9), kVoc * kVoc / (4.0 * kR));
  // Nothing available at V_oc below V_min.
  EXPECT_EQ(plant_rint_discharge_power_limit(300.0, kR, 0.0, 320.0, 300.0), 0.0);
}

}  // namespace
