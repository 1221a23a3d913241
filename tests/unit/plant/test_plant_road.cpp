// The road-load, longitudinal-step and driver kernels (src/plant/plant_road.h,
// plant_driver.h) against closed forms: a constant-force step, a stop inside
// a step, the works summing to the change of kinetic energy, the driver's
// clamp, anti-windup and reset at a standing reference.
#include "plant_driver.h"
#include "plant_road.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(PlantRoad, RoadLoadIsTheTextbookForces) {
  // 1500 kg, g 9.81, c_rr 0.01, rho 1.2, C_d 0.3, A 2.2.
  const plant_road_coeffs k = plant_road_coeffs_of(1500.0, 9.81, 0.01, 1.2, 0.3, 2.2);
  const double theta = std::atan(0.05);  // 5 % grade
  const plant_road_load r = plant_road_load_at(&k, 20.0, plant_slope_of(theta));
  EXPECT_NEAR(r.roll_N, 0.01 * 1500.0 * 9.81 * std::cos(theta), 1e-12);
  EXPECT_NEAR(r.aero_N, 0.5 * 1.2 * 0.3 * 2.2 * 400.0, 1e-12);
  EXPECT_NEAR(r.grade_N, 1500.0 * 9.81 * std::sin(theta), 1e-9);
  const plant_road_load stand = plant_road_load_at(&k, 0.0, plant_slope_of(0.0));
  EXPECT_EQ(stand.roll_N, 0.0);  // no rolling resistance at standstill
  EXPECT_EQ(stand.grade_N, 0.0);
  EXPECT_EQ(plant_slope_of(0.0).cos_g, 1.0);  // exactly, without libm
}

TEST(PlantRoad, ConstantForceStepAndWorksSumToKineticEnergy) {
  const double m = 1600.0, v = 10.0, dt = 0.1, f = 800.0;
  const plant_road_load none = {0.0, 0.0, 0.0};
  const plant_longitudinal s = plant_longitudinal_step(m, 1.0 / m, v, none, f, 0.0, 0.0, dt);
  EXPECT_NEAR(s.speed_end_mps, v + f * dt / m, 1e-14);
  EXPECT_EQ(s.moving_fraction, 1.0);
  EXPECT_NEAR(s.distance_m, 0.5 * (v + s.speed_end_mps) * dt, 1e-15);
  // Work F V_mean dt = 1/2 m (V_end^2 - V^2): the ledger closes by construction.
  const plant_road_load road = {150.0, 60.0, -40.0};
  const plant_longitudinal t = plant_longitudinal_step(m, 1.0 / m, v, road, 2000.0, 300.0, 400.0, dt);
  const double work = (t.drive_N - t.friction_N - t.regen_N - t.road.roll_N - t.road.aero_N - t.road.grade_N) *
                      t.speed_mean_mps * dt;
  EXPECT_NEAR(work, 0.5 * m * (t.speed_end_mps * t.speed_end_mps - v * v), 1e-9);
}

TEST(PlantRoad, StopInsideTheStepScalesEveryForce) {
  // 0.05 m/s braked by 2000 N for 0.1 s: stops at s = m V / (dt F) = 0.4 of the step.
  const double m = 1600.0, v = 0.05, dt = 0.1;
  const plant_road_load road = {0.0, 0.0, 0.0};
  const plant_longitudinal s = plant_longitudinal_step(m, 1.0 / m, v, road, 0.0, 1500.0, 500.0, dt);
  EXPECT_EQ(s.speed_end_mps, 0.0);
  EXPECT_NEAR(s.moving_fraction, m * v / (dt * 2000.0), 1e-15);
  EXPECT_NEAR(s.friction_N, 1500.0 * s.moving_fraction, 1e-12);
  // The brakes' work is the kinetic energy: (F_f + F_r) V_mean dt = 1/2 m V^2.
  EXPECT_NEAR((s.friction_N + s.regen_N) * s.speed_mean_mps * dt, 0.5 * m * v * v, 1e-12);
}

TEST(PlantRoad, KinematicsInvert) {
  const double w = plant_motor_speed_rad_s(20.0, 7.5, 0.3);
  EXPECT_DOUBLE_EQ(w, 20.0 * 7.5 / 0.3);
  EXPECT_DOUBLE_EQ(plant_vehicle_speed_mps(w, 7.5, 0.3), 20.0);
  EXPECT_DOUBLE_EQ(plant_drive_force_per_torque(7.5, 0.95, 0.3), 7.5 * 0.95 / 0.3);
  EXPECT_EQ(plant_equivalent_mass_kg(1500.0, 50.0), 1550.0);  // m_v + m_rot (SPEC A.2)
}

TEST(PlantDriver, ProportionalClampAntiWindupAndStandingReset) {
  const plant_driver_params p = {0.5, 0.1, 0};
  // Pure P inside the band: u = K_p dV + K_i dV dt.
  plant_driver_out o = plant_driver_step(&p, 0.0, 10.0, 10.0, 9.0, 0.0, 1e4, 2e3, 0.1);
  EXPECT_NEAR(o.u, 0.5 * 1.0 + 0.1 * 0.1, 1e-15);
  EXPECT_NEAR(o.integral_m, 0.1, 1e-15);
  // Saturated in the direction of the error: the integral holds.
  o = plant_driver_step(&p, 2.0, 30.0, 30.0, 10.0, 0.0, 1e4, 2e3, 0.1);
  EXPECT_EQ(o.u, 1.0);
  EXPECT_EQ(o.accelerator, 1.0);
  EXPECT_EQ(o.integral_m, 2.0);
  // Braking side.
  o = plant_driver_step(&p, 0.0, 5.0, 5.0, 8.0, 0.0, 1e4, 2e3, 0.1);
  EXPECT_EQ(o.accelerator, 0.0);
  EXPECT_NEAR(o.brake_pedal, 1.0, 1e-15);  // 0.5 * 3 - ... clamps at 1
  // Standing reference: integral reset, never accelerates.
  o = plant_driver_step(&p, 5.0, 0.0, 0.0, 0.0, 0.0, 1e4, 2e3, 0.1);
  EXPECT_EQ(o.integral_m, 0.0);
  EXPECT_EQ(o.accelerator, 0.0);
  // Feed-forward: F_ff / F_full on either side.
  const plant_driver_params ff = {0.0, 0.0, 1};
  EXPECT_NEAR(plant_driver_step(&ff, 0.0, 10.0, 10.1, 10.0, 2500.0, 1e4, 2e3, 0.1).u, 0.25, 1e-15);
  EXPECT_NEAR(plant_driver_step(&ff, 0.0, 10.0, 9.9, 10.0, -500.0, 1e4, 2e3, 0.1).u, -0.25, 1e-15);
}

}  // namespace
