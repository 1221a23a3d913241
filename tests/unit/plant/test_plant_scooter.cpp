// The scooter's plant kernels (src/plant/plant_scooter*.h, plant_genset.h)
// against closed forms: the road load, the envelope, the generator's start,
// lag and rate limit, and the bus balance with its unmet / regen-cut /
// curtailed accounting (every step's powers add up, the Rint current gives
// the battery power back, SOC is coulomb counting).
#include <gtest/gtest.h>

#include <cmath>

#include "plant_genset.h"
#include "plant_scooter.h"
#include "plant_scooter_bus.h"

namespace {

const plant_scooter_body kBody{200.0, 17.6, 0.023, 9.81};
const plant_scooter_motor kMotor{16.5, 5000.0, 8000.0 * M_PI / 30.0, 5000.0 / 16.5};
const plant_genset kGen{2000.0, 6000.0, 1000.0, 1.0, 1.0, 0.9};
const plant_scooter_battery kBat{0.12, 3600.0 * 31.5, 60.0, 150.0, 0.2, 0.9};

TEST(PlantScooter, WheelForceIsThePapersRoadLoadAndOnlyGradeAndInertiaAtRest) {
  const double a = std::atan(0.05), s = std::sin(a), c = std::cos(a);
  EXPECT_DOUBLE_EQ(plant_scooter_wheel_force_N(&kBody, 0.0, 0.5, s, c), 200.0 * 0.5 + 200.0 * 9.81 * s);
  const double v = 10.0, vk = 36.0;
  EXPECT_NEAR(plant_scooter_wheel_force_N(&kBody, v, 0.0, s, c), 17.6 * c + 0.023 * vk * vk + 200.0 * 9.81 * s, 1e-12);
}

TEST(PlantScooter, EnvelopeIsTorqueThenPowerThenZero) {
  EXPECT_EQ(plant_scooter_envelope_Nm(&kMotor, 100.0), 16.5);
  EXPECT_DOUBLE_EQ(plant_scooter_envelope_Nm(&kMotor, 500.0), 5000.0 / 500.0);
  EXPECT_EQ(plant_scooter_envelope_Nm(&kMotor, 8001.0 * M_PI / 30.0), 0.0);
  EXPECT_EQ(plant_scooter_regen_torque_Nm(&kMotor, 100.0, 30.0), 16.5);
  EXPECT_EQ(plant_scooter_regen_torque_Nm(&kMotor, 100.0, 3.0), 3.0);
}

TEST(PlantScooter, TractionAndBrakingSplitsCloseTheWheelPower) {
  const plant_scooter_drivetrain d{9.1667, 0.855, 0.1976};
  const double F = 150.0, w = plant_scooter_motor_speed_rad_s(&d, 8.0);
  const double tau = plant_scooter_drive_torque_Nm(&d, F);
  // The kernels take the loss (W) looked up in the loss map (SPEC B.5); a
  // loss of tau w (1/0.8 - 1) is an efficiency of 0.8.
  const plant_scooter_demand t = plant_scooter_traction(tau, w, tau * w * (1 / 0.8 - 1), F * 8.0);
  EXPECT_NEAR(t.transmission_loss_W + F * 8.0, tau * w, 1e-9);          // shaft = wheel + loss
  EXPECT_NEAR(t.motor_W, tau * w / 0.8, 1e-9);
  EXPECT_NEAR(t.motor_W - t.motor_drive_loss_W, tau * w, 1e-9);
  EXPECT_NEAR(t.transmission_loss_W, tau * w * (1 - 0.855), 1e-9);      // one efficiency
  const double tb = plant_scooter_brake_torque_Nm(&d, -F);
  const plant_scooter_demand b = plant_scooter_braking(-F * 8.0, tb, w, 1, 5.0, 5.0 * w * 0.3);  // eta_gen 0.7
  EXPECT_NEAR(b.shaft_brake_W + b.transmission_loss_W, F * 8.0, 1e-9);
  EXPECT_NEAR(b.shaft_brake_W, F * 8.0 * 0.855, 1e-9);
  EXPECT_NEAR(b.motor_W, -5.0 * w * 0.7, 1e-12);
  const plant_scooter_demand n = plant_scooter_braking(-F * 8.0, tb, w, 1, 5.0, 5.0 * w * 1.1);  // loss > shaft: regen costs
  EXPECT_EQ(n.motor_W, 0.0);
  EXPECT_EQ(n.regen_mech_W, 0.0);
}

TEST(PlantGenset, StartRateLimitLagAndRequest) {
  const double lag = plant_genset_lag_factor(kGen.time_constant_s, 1.0);
  EXPECT_DOUBLE_EQ(lag, 1.0 - std::exp(-1.0));
  plant_genset_state s{0, 0.0};
  s = plant_genset_step(&kGen, s, 1, 5000.0, 1.0, lag);
  EXPECT_EQ(s.on, 1);
  EXPECT_EQ(s.power_W, 2000.0);  // a start gives power_min
  s = plant_genset_step(&kGen, s, 1, 5000.0, 1.0, lag);
  EXPECT_EQ(s.power_W, 3000.0);  // lag would move 1896 W: the rate limit allows 1000
  s = plant_genset_step(&kGen, s, 1, 3100.0, 1.0, lag);
  EXPECT_DOUBLE_EQ(s.power_W, 3000.0 + 100.0 * lag);
  EXPECT_EQ(plant_genset_step(&kGen, s, 0, 0.0, 1.0, lag).on, 0);
  EXPECT_EQ(plant_genset_ideal_step(&kGen, 1, 9000.0).power_W, 6000.0);
  EXPECT_EQ(plant_genset_request(1999.0, 2000.0, 6000.0).on, 0);
  EXPECT_EQ(plant_genset_request(7000.0, 2000.0, 6000.0).power_W, 6000.0);
}

// Every step: P_ba + (P_re - curtailed) + regen used = drive - unmet, the Rint
// current gives P_ba back, and SOC falls by I dt / (3600 Q).
TEST(PlantScooterBus, BalanceRintAndCoulombCountingOnEveryKindOfStep) {
  const double dt = 1.0;
  struct Case {
    double soc, motor_W, regen_mech_W, gen_W;
  } cases[] = {
      {0.6, 3000.0, 0.0, 0.0},       // battery alone
      {0.6, 20000.0, 0.0, 2000.0},   // beyond the discharge limit: unmet
      {0.6, -9000.0, 11000.0, 0.0},  // regeneration beyond the charge limit: cut
      {0.9, -500.0, 700.0, 2000.0},  // at SOC max with the generator on: cut and curtailed
      {0.2, 100.0, 0.0, 0.0},        // at SOC min: unmet
  };
  for (const Case& c : cases) {
    plant_scooter_run r;
    plant_scooter_run_init(&r, &kGen, &kBat, dt, 0.3, 0.8, 1, c.soc);
    plant_scooter_run_genset(&r, c.gen_W > 0, c.gen_W);
    const plant_scooter_demand d{c.motor_W, c.regen_mech_W, 0.0, 0.0, 0.0};
    plant_scooter_bus b;
    plant_scooter_run_bus(&r, d, 0.0, 53.0, 0.0, &b);
    SCOPED_TRACE(c.motor_W);
    EXPECT_NEAR(b.battery_W + (b.genset_W - b.curtailed_W) + b.regen_used_W, b.drive_W - b.unmet_W, 1e-9);
    EXPECT_NEAR(53.0 * b.current_A - 0.12 * b.current_A * b.current_A, b.battery_W, 1e-9 * (1 + std::fabs(b.battery_W)));
    EXPECT_NEAR(b.soc, std::min(0.9, std::max(0.2, c.soc - b.current_A * dt / kBat.capacity_As)), 1e-15);
    EXPECT_GE(b.unmet_W, 0.0);
    EXPECT_GE(b.regen_cut_W, 0.0);
    EXPECT_GE(b.curtailed_W, 0.0);
    EXPECT_LE(b.current_A, kBat.discharge_current_max_A * (1 + 1e-12));
    EXPECT_GE(b.current_A, -kBat.charge_current_max_A * (1 + 1e-12));
  }
}

TEST(PlantScooterBus, CancellationFreeCurrentAtTinyPower) {
  // 1 mW from 53 V behind 0.12 ohm: I = (P / V)(1 + x + 2 x^2 + ...), x = R P / V^2.
  // The (V - sqrt D) / 2R form keeps only ~9 digits of it; the kernel all of them.
  const double V = 53.0, R = 0.12, P = 1e-3, x = R * P / (V * V);
  const double exact = P / V * (1.0 + x + 2.0 * x * x);
  const double i = plant_scooter_rint_current(V, R, P);
  EXPECT_NEAR(i, exact, exact * 1e-14);
  const double cancelling = (V - std::sqrt(V * V - 4.0 * R * P)) / (2.0 * R);
  EXPECT_GT(std::fabs(cancelling - exact), exact * 1e-12);
}

}  // namespace
