// Longitudinal dynamics and the driver: closed-form forces, the step's exact
// work balance, standstill without reversing, PI anti-windup, feed-forward.
#include "models/longitudinal.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "models/driver.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

VehicleParams thesis_car() {
  VehicleParams v;
  v.mass_kg = 1400;
  v.rotating_mass_kg = 38.1;  // 4 wheels of 9.525 kg, given as m_rot
  v.frontal_area_m2 = 3;
  v.drag_coefficient = 0.4;
  v.wheel_radius_m = 0.27;
  v.rolling_resistance = 0.0233;
  v.air_density_kg_m3 = 1.01;
  return v;
}
DrivetrainParams thesis_drivetrain() { return {7.5, 0.97}; }

TEST(Longitudinal, RoadLoadHasTheClosedForms) {
  const VehicleParams v = thesis_car();
  const RoadLoad r = road_load(v, 20.0, 0.0);
  CF_EXPECT_CLOSE_REL(r.roll_N, 0.0233 * 1400 * 9.81, 1e-15);
  CF_EXPECT_CLOSE_REL(r.aero_N, 0.5 * 1.01 * 0.4 * 3 * 400, 1e-15);
  EXPECT_EQ(r.grade_N, 0.0);
  const double theta = std::atan(0.05);
  const RoadLoad g = road_load(v, 20.0, theta);
  CF_EXPECT_CLOSE_REL(g.grade_N, 1400 * 9.81 * std::sin(theta), 1e-15);
  CF_EXPECT_CLOSE_REL(g.roll_N, 0.0233 * 1400 * 9.81 * std::cos(theta), 1e-15);
  // Standstill: no rolling force, no aero.
  const RoadLoad s = road_load(v, 0.0, 0.0);
  EXPECT_EQ(s.roll_N, 0.0);
  EXPECT_EQ(s.aero_N, 0.0);
}

TEST(Longitudinal, DrivetrainConversions) {
  const VehicleParams v = thesis_car();
  const DrivetrainParams d = thesis_drivetrain();
  CF_EXPECT_CLOSE_REL(drive_force_per_torque(v, d), 7.5 * 0.97 / 0.27, 1e-15);
  CF_EXPECT_CLOSE_REL(regen_force_per_torque(v, d), 7.5 / (0.27 * 0.97), 1e-15);
  CF_EXPECT_CLOSE_REL(motor_speed_rad_s(v, d, 10.0), 10.0 / 0.27 * 7.5, 1e-15);
  // Regen: shaft power = eta * wheel power.
  const double tau = 100, speed = 15;
  const double wheel = tau * regen_force_per_torque(v, d) * speed;
  CF_EXPECT_CLOSE_REL(tau * motor_speed_rad_s(v, d, speed), 0.97 * wheel, 1e-14);
}

TEST(Longitudinal, StepWorkEqualsKineticEnergyChange) {
  const VehicleParams v = thesis_car();
  const double m = equivalent_mass_kg(v);
  CF_EXPECT_CLOSE(m, 1438.1, 1e-12);
  const LongitudinalStep s = longitudinal_step(v, m, 1.0 / m, 20.0, 0.02, {1500.0, 200.0, 300.0, 0.01});
  const double work = (s.drive_N - s.friction_N - s.regen_N - s.road.roll_N - s.road.aero_N - s.road.grade_N) *
                      s.speed_mean_mps * 0.01;
  // Exact up to rounding of the kinetic energies themselves (1/2 m V^2 = 288 kJ).
  CF_EXPECT_CLOSE(work, 0.5 * m * (s.speed_end_mps * s.speed_end_mps - 400.0), 1e-12 * 0.5 * m * 400.0);
  CF_EXPECT_CLOSE(s.speed_end_mps, 20.0 + 0.01 * (1500.0 - 500.0 - s.road.roll_N - s.road.aero_N - s.road.grade_N) / m,
                  1e-15);
  EXPECT_EQ(s.moving_fraction, 1.0);
}

TEST(Longitudinal, StopsInsideTheStepAndNeverReverses) {
  const VehicleParams v = thesis_car();
  const double m = equivalent_mass_kg(v);
  // 0.05 m/s with 2000 N of braking: would reach -0.09 m/s in 0.1 s.
  const LongitudinalStep s = longitudinal_step(v, m, 1.0 / m, 0.05, 0.0, {0.0, 1500.0, 500.0, 0.1});
  EXPECT_EQ(s.speed_end_mps, 0.0);
  EXPECT_GT(s.moving_fraction, 0.0);
  EXPECT_LT(s.moving_fraction, 1.0);
  // The scaled forces remove exactly the kinetic energy.
  const double work = (s.friction_N + s.regen_N + s.road.roll_N + s.road.aero_N) * s.speed_mean_mps * 0.1;
  CF_EXPECT_CLOSE_REL(work, 0.5 * m * 0.05 * 0.05, 1e-12);
  // Standing still, braked: nothing happens, no work.
  const LongitudinalStep z = longitudinal_step(v, m, 1.0 / m, 0.0, 0.0, {0.0, 2000.0, 300.0, 0.01});
  EXPECT_EQ(z.speed_end_mps, 0.0);
  EXPECT_EQ(z.friction_N, 0.0);
  EXPECT_EQ(z.regen_N, 0.0);
  // Uphill at standstill without drive: held, does not roll back.
  const LongitudinalStep h = longitudinal_step(v, m, 1.0 / m, 0.0, 0.1, {0.0, 0.0, 0.0, 0.01});
  EXPECT_EQ(h.speed_end_mps, 0.0);
}

TEST(Driver, FeedForwardAloneGivesTheNeededPedal) {
  DriverParams p{0.0, 0.0, true};
  DriverInput in{10.0, 10.1, 10.0, 3000.0, 10000.0, 2000.0, 0.01};
  DriverOutput o = driver_step(p, {}, in);
  CF_EXPECT_CLOSE(o.accelerator, 0.3, 1e-15);
  in.feed_forward_N = -1000.0;
  o = driver_step(p, {}, in);
  CF_EXPECT_CLOSE(o.brake_pedal, 0.5, 1e-15);
  EXPECT_EQ(o.accelerator, 0.0);
  p.feed_forward = false;  // the thesis's pure PI: no gains, no pedal
  o = driver_step(p, {}, in);
  EXPECT_EQ(o.u, 0.0);
}

TEST(Driver, PiWithAntiWindup) {
  const DriverParams p{0.5, 0.1, false};
  DriverState s;
  // Small error: P + I, integral grows by err * dt.
  DriverOutput o = driver_step(p, s, {10.0, 10.0, 9.0, 0, 10000, 2000, 0.1});
  CF_EXPECT_CLOSE(o.next.integral_m, 0.1, 1e-15);
  CF_EXPECT_CLOSE(o.u, 0.5 * 1.0 + 0.1 * 0.1, 1e-15);
  // Large error: saturated at +1, the integral does not wind up.
  s = o.next;
  for (int i = 0; i < 100; ++i) {
    o = driver_step(p, s, {30.0, 30.0, 10.0, 0, 10000, 2000, 0.1});
    s = o.next;
  }
  EXPECT_EQ(o.u, 1.0);
  CF_EXPECT_CLOSE(s.integral_m, 0.1, 1e-15);
  // Standing reference: accelerator released, integral reset.
  o = driver_step(p, s, {0.0, 0.0, 0.0, 0, 10000, 2000, 0.1});
  EXPECT_EQ(o.accelerator, 0.0);
  EXPECT_EQ(o.next.integral_m, 0.0);
}

}  // namespace
}  // namespace cf
