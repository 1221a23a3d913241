// The scooter's demand-profile loop (src/plant/plant_scooter_profile.h), the
// one both calforge ems and calforge-rt run: a cruise against its closed form
// (distance, rolling and aero work, wheel power), an accelerate-and-stop whose
// wheel work closes against the closed-form parts, the faults in the order
// both programs report them (a too-fast sample anywhere before an envelope
// step), the capped envelope's shortfall, the run's one grade against the
// same grade in every sample (bit for bit), and a sink that stops the loop.
#include "plant_scooter_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

const plant_scooter_body kBody{200.0, 17.6, 0.023, 9.81};
const plant_scooter_drivetrain kDrive{9.1667, 0.855, 0.1976};
const plant_scooter_motor kMotor{16.5, 5000.0, 8000.0 * M_PI / 30.0, 5000.0 / 16.5};

struct ProfileRun {
  std::vector<double> t, v, g;
  std::vector<plant_scooter_profile_step> steps;
  plant_scooter_profile_totals tot{};
  plant_scooter_profile_fault fault{};
  int rc = -1;
};

int collect(void* ctx, std::size_t k, const plant_scooter_profile_step* s) {
  auto* steps = static_cast<std::vector<plant_scooter_profile_step>*>(ctx);
  EXPECT_EQ(k, steps->size());
  steps->push_back(*s);
  return 0;
}

// Runs the loop over (t, v, g) at dt, the ideal drive (no loss maps read).
void run(ProfileRun& r, double dt, int cap = 0, int constant_grade = 0, double grade_rad = 0.0,
         int (*sink)(void*, std::size_t, const plant_scooter_profile_step*) = collect) {
  const plant_cycle c{r.t.data(), r.v.data(), r.g.data(), r.t.size()};
  plant_resampler rs;
  double count = 0;
  ASSERT_EQ(plant_resampler_init(&rs, &c, 1, dt, &count), 0);
  plant_scooter_losses losses{nullptr, nullptr, 1, 1, 0, 0, 0};
  plant_scooter_profile_in in{};
  in.body = &kBody;
  in.drive = &kDrive;
  in.motor = &kMotor;
  in.losses = &losses;
  in.cap_envelope = cap;
  in.constant_grade = constant_grade;
  in.wheel_work_parts = 1;
  in.grade_rad = grade_rad;
  in.step = sink;
  in.ctx = &r.steps;
  r.rc = plant_scooter_profile_run(&in, &rs, dt, &r.tot, &r.fault);
}

TEST(PlantScooterProfile, CruiseIsTheClosedForm) {
  ProfileRun r;
  const double V = 10.0, T = 60.0, vk = 36.0;
  r.t = {0.0, T};
  r.v = {V, V};
  r.g = {0.0, 0.0};
  run(r, 0.5);
  ASSERT_EQ(r.rc, PLANT_PROFILE_OK);
  ASSERT_EQ(r.steps.size(), 120u);
  EXPECT_EQ(r.tot.steps, 120u);
  EXPECT_NEAR(r.tot.distance_m, V * T, 1e-9);
  EXPECT_NEAR(r.tot.rolling_J, 17.6 * V * T, 1e-6);
  EXPECT_NEAR(r.tot.aero_J, 0.023 * vk * vk * V * T, 1e-6);
  EXPECT_EQ(r.tot.grade_J, 0.0);
  EXPECT_EQ(r.tot.kinetic_J, 0.0);
  for (const auto& s : r.steps) {
    EXPECT_NEAR(s.need.wheel_W, (17.6 + 0.023 * vk * vk) * V, 1e-9);
    EXPECT_EQ(s.envelope_shortfall_W, 0.0);
    // the ideal drive: the motor gives the shaft power, wheel / eta_t
    EXPECT_NEAR(s.demand.motor_W, s.need.wheel_W / kDrive.efficiency, 1e-9);
  }
}

TEST(PlantScooterProfile, WheelWorkClosesAgainstItsClosedFormParts) {
  ProfileRun r;  // 0 -> 12 m/s in 20 s, 30 s at speed, stop in 15 s, on a 4 % grade
  r.t = {0.0, 20.0, 50.0, 65.0};
  r.v = {0.0, 12.0, 12.0, 0.0};
  const double a = std::atan(0.04);
  r.g = {a, a, a, a};
  run(r, 0.25);
  ASSERT_EQ(r.rc, PLANT_PROFILE_OK);
  double wheel_J = 0.0;
  for (const auto& s : r.steps) wheel_J += s.need.wheel_W * 0.25;
  EXPECT_EQ(r.tot.kinetic_J, 0.0);  // at rest at both ends
  const double parts = r.tot.kinetic_J + r.tot.grade_J + r.tot.rolling_J + r.tot.aero_J;
  EXPECT_NEAR(wheel_J, parts, 1e-9 * std::fabs(parts));
  EXPECT_NEAR(r.tot.grade_J, 200.0 * 9.81 * std::sin(a) * r.tot.distance_m, 1e-6);
  EXPECT_NEAR(r.tot.distance_m, 0.5 * 12 * 20 + 12 * 30 + 0.5 * 12 * 15, 1e-9);
}

TEST(PlantScooterProfile, TooFastAnywhereIsReportedBeforeAnEnvelopeStep) {
  const double vmax = plant_scooter_road_speed_mps(&kDrive, kMotor.speed_max_rad_s);
  ProfileRun r;  // a 15 % climb at 15 m/s the motor cannot give, then too fast at t = 40 s
  r.t = {0.0, 10.0, 30.0, 40.0};
  r.v = {15.0, 15.0, 15.0, vmax * 1.01};
  const double a = std::atan(0.15);
  r.g = {a, a, a, a};
  run(r, 1.0);
  ASSERT_EQ(r.rc, PLANT_PROFILE_TOO_FAST);
  EXPECT_EQ(r.fault.t0_s, 40.0);
  EXPECT_EQ(r.fault.speed_mps, vmax * 1.01);
  EXPECT_EQ(r.fault.top_speed_mps, vmax);
  EXPECT_TRUE(r.steps.empty());  // the climb failed at its first step

  ProfileRun e = r;  // the same climb within the top speed: the envelope step
  e.steps.clear();
  e.v.back() = 15.0;
  run(e, 1.0);
  ASSERT_EQ(e.rc, PLANT_PROFILE_ENVELOPE);
  EXPECT_EQ(e.fault.t0_s, 0.0);
  EXPECT_EQ(e.fault.t1_s, 1.0);
  EXPECT_EQ(e.fault.alpha_rad, a);
  EXPECT_GT(e.fault.need.tau_Nm, e.fault.need.tau_max_Nm);
}

TEST(PlantScooterProfile, CappedStepsGiveTheEnvelopeAndCountTheShortfall) {
  ProfileRun r;
  r.t = {0.0, 20.0};
  r.v = {15.0, 15.0};
  const double a = std::atan(0.15);
  r.g = {a, a};
  run(r, 1.0, /*cap=*/1);
  ASSERT_EQ(r.rc, PLANT_PROFILE_OK);
  ASSERT_EQ(r.steps.size(), 20u);
  EXPECT_EQ(r.tot.envelope_capped_steps, 20u);
  double shortfall_J = 0.0;
  for (const auto& s : r.steps) {
    const double w = s.need.motor_speed_rad_s;
    EXPECT_NEAR(s.envelope_shortfall_W, s.need.wheel_W - s.need.tau_max_Nm * w * kDrive.efficiency, 1e-9);
    EXPECT_GT(s.envelope_shortfall_W, 0.0);
    EXPECT_NEAR(s.demand.motor_W, s.need.tau_max_Nm * w, 1e-9);  // the ideal drive at the envelope
    shortfall_J += s.envelope_shortfall_W;
  }
  EXPECT_NEAR(r.tot.envelope_shortfall_J, shortfall_J, 1e-9 * shortfall_J);
  EXPECT_NEAR(r.tot.envelope_torque_excess_max, r.steps[0].need.tau_Nm / r.steps[0].need.tau_max_Nm - 1, 1e-12);
  EXPECT_EQ(r.tot.envelope_worst_time_s, 0.0);
}

TEST(PlantScooterProfile, TheRunsOneGradeIsTheSamplesGradeBitForBit) {
  const double a = std::atan(0.05);
  ProfileRun per_sample, constant;
  per_sample.t = constant.t = {0.0, 7.0, 19.0, 33.0};
  per_sample.v = constant.v = {0.0, 8.3, 6.1, 0.0};
  per_sample.g = {a, a, a, a};
  constant.g = {0.3, -0.2, 0.1, 0.0};  // ignored
  run(per_sample, 0.1);
  run(constant, 0.1, 0, /*constant_grade=*/1, a);
  ASSERT_EQ(per_sample.rc, PLANT_PROFILE_OK);
  ASSERT_EQ(constant.rc, PLANT_PROFILE_OK);
  ASSERT_EQ(per_sample.steps.size(), constant.steps.size());
  for (std::size_t k = 0; k < per_sample.steps.size(); ++k) {
    EXPECT_EQ(per_sample.steps[k].need.wheel_W, constant.steps[k].need.wheel_W) << k;
    EXPECT_EQ(per_sample.steps[k].demand.motor_W, constant.steps[k].demand.motor_W) << k;
  }
  EXPECT_EQ(per_sample.tot.grade_J, constant.tot.grade_J);
}

TEST(PlantScooterProfile, ASinkThatStopsEndsTheRun) {
  ProfileRun r;
  r.t = {0.0, 10.0};
  r.v = {5.0, 5.0};
  r.g = {0.0, 0.0};
  run(r, 1.0, 0, 0, 0.0, [](void*, std::size_t k, const plant_scooter_profile_step*) { return k == 3 ? 1 : 0; });
  EXPECT_EQ(r.rc, PLANT_PROFILE_SINK);
  EXPECT_EQ(r.tot.steps, 3u);
}

}  // namespace
