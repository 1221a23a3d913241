// The C99 brake blending of the runtime (SPEC A.6): the split of each
// strategy (passive in both of its models: the fixed brake power ratio and
// the pedal -> friction curve), the zero-order hold, the rate limit, the clamps, return codes.
#include "cf_regen_blend.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/test_support.hpp"

namespace cf {
namespace {

// Table A.6.1 mean row, force per torque of the thesis car: 7.5 / (0.27 * 0.97).
cf_blend_params params(cf_braking_t strategy, cf_passive_model_t model = CF_PASSIVE_SHARE) {
  cf_blend_params p{};
  p.strategy = strategy;
  p.passive_model = model;
  p.passive_regen_share = 0.0575;
  p.curve_n = 5;
  const double pedal[] = {0.0, 0.25, 0.5, 0.75, 1.0};
  const double force[] = {0.0, 540.17, 1104.2, 1544.0, 2011.7};
  for (int i = 0; i < 5; ++i) {
    p.curve_pedal[i] = pedal[i];
    p.curve_force_N[i] = force[i];
  }
  p.friction_capacity_N = 10000.0;  // brake.capacity_N (SPEC A.3)
  p.sample_time_s = 0.2;
  p.torque_rate_limit_Nm = 100.0;
  p.force_per_torque = cf_regen_force_per_torque(7.5, 0.27, 0.97);
  return p;
}

cf_blend_output step(const cf_blend_params& p, cf_blend_state& s, double pedal, double cmd, double limit,
                     double dt = 0.01) {
  cf_blend_input in{pedal, cmd, limit, dt};
  cf_blend_output out;
  EXPECT_EQ(cf_blend_step(&p, &s, &in, &out), CF_BLEND_OK);
  return out;
}

TEST(CfRegenBlend, ForcePerTorqueIsTheRegenDrivetrainConvention) {
  // F = tau n / (R_w eta): the drivetrain brakes too in regeneration.
  CF_EXPECT_CLOSE_REL(cf_regen_force_per_torque(7.5, 0.27, 0.97), 7.5 / (0.27 * 0.97), 1e-15);
  EXPECT_EQ(cf_regen_force_per_torque(7.5, 0.27, 0.0), 0.0);
  EXPECT_EQ(cf_regen_force_per_torque(-1.0, 0.27, 0.9), 0.0);
  EXPECT_EQ(cf_regen_force_per_torque(7.5, 0.27, 1.5), 0.0);
}

TEST(CfRegenBlend, FrictionCurveInterpolatesAndClampsToCapacity) {
  cf_blend_params p = params(CF_BRAKING_PASSIVE);
  EXPECT_EQ(cf_blend_friction_force(&p, 0.0), 0.0);
  EXPECT_EQ(cf_blend_friction_force(&p, 0.5), 1104.2);
  CF_EXPECT_CLOSE(cf_blend_friction_force(&p, 0.625), 0.5 * (1104.2 + 1544.0), 1e-9);
  EXPECT_EQ(cf_blend_friction_force(&p, 1.0), 2011.7);
  p.friction_capacity_N = 1500.0;
  EXPECT_EQ(cf_blend_friction_force(&p, 1.0), 1500.0);
}

TEST(CfRegenBlend, ActiveIsRegenFirstWithFrictionMakingUpTheRest) {
  const cf_blend_params p = params(CF_BRAKING_ACTIVE);
  cf_blend_state s;
  cf_blend_reset(&s);
  const double k = p.force_per_torque;
  // Demand 1000 N = 35.3 N*m, table allows 255: all regen (within the 100 N*m first step).
  cf_blend_output o = step(p, s, 0.5, 1000.0, 255.0);
  EXPECT_EQ(o.sampled_now, 1);
  CF_EXPECT_CLOSE(o.regen_torque_Nm, 1000.0 / k, 1e-12);
  CF_EXPECT_CLOSE(o.regen_force_N + o.friction_force_N, 1000.0, 1e-9);
  CF_EXPECT_CLOSE(o.friction_force_N, 0.0, 1e-9);
  // Table allows 10 N*m: regen 10 N*m, friction the rest.
  cf_blend_reset(&s);
  o = step(p, s, 0.5, 1000.0, 10.0);
  EXPECT_EQ(o.regen_torque_Nm, 10.0);
  CF_EXPECT_CLOSE(o.friction_force_N, 1000.0 - 10.0 * k, 1e-9);
}

TEST(CfRegenBlend, PassiveShareAsksTheMotorForAFixedShareFrictionGivesTheRest) {
  // SPEC A.6 (thesis eq 3.3/3.4): F_reg,cmd = BPR_p F_cmd, F_mech = F_cmd - F_reg.
  const cf_blend_params p = params(CF_BRAKING_PASSIVE);
  const double k = p.force_per_torque;
  cf_blend_state s;
  for (double cmd : {100.0, 1000.0, 3000.0, 4000.0}) {
    cf_blend_reset(&s);
    const cf_blend_output o = step(p, s, cmd / 4000.0, cmd, 255.0);
    CF_EXPECT_CLOSE(o.regen_force_N, 0.0575 * cmd, 1e-9) << cmd;
    CF_EXPECT_CLOSE(o.regen_torque_Nm, 0.0575 * cmd / k, 1e-12) << cmd;
    CF_EXPECT_CLOSE(o.friction_force_N, cmd - o.regen_force_N, 1e-9) << cmd;
  }
  // The table limits the motor: friction makes up the shortfall.
  cf_blend_reset(&s);
  const cf_blend_output o = step(p, s, 1.0, 4000.0, 2.0);
  EXPECT_EQ(o.regen_torque_Nm, 2.0);
  CF_EXPECT_CLOSE(o.friction_force_N, 4000.0 - 2.0 * k, 1e-9);
  // ... up to the friction brake's capacity; the pedal curve plays no part.
  cf_blend_params q = params(CF_BRAKING_PASSIVE);
  q.friction_capacity_N = 1500.0;
  cf_blend_reset(&s);
  EXPECT_EQ(step(q, s, 1.0, 4000.0, 2.0).friction_force_N, 1500.0);
  // Share 0: all friction; share 1: the active split.
  q = params(CF_BRAKING_PASSIVE);
  q.passive_regen_share = 0.0;
  cf_blend_reset(&s);
  EXPECT_EQ(step(q, s, 0.5, 2000.0, 255.0).regen_torque_Nm, 0.0);
  q.passive_regen_share = 1.0;
  cf_blend_reset(&s);
  cf_blend_state sa;
  cf_blend_reset(&sa);
  const cf_blend_output one = step(q, s, 0.5, 2000.0, 255.0);
  const cf_blend_output act = step(params(CF_BRAKING_ACTIVE), sa, 0.5, 2000.0, 255.0);
  EXPECT_EQ(one.regen_torque_Nm, act.regen_torque_Nm);
  EXPECT_EQ(one.friction_force_N, act.friction_force_N);
}

TEST(CfRegenBlend, PassiveCurveIsFrictionFirst) {
  const cf_blend_params p = params(CF_BRAKING_PASSIVE, CF_PASSIVE_CURVE);
  cf_blend_state s;
  cf_blend_reset(&s);
  // The mean row lies above the linear demand through its full-pedal point,
  // 2011.7 * pedal: no regen at all (why the share model is the default).
  for (double pedal : {0.1, 0.25, 0.4, 0.5, 0.8, 1.0}) {
    cf_blend_reset(&s);
    const cf_blend_output o = step(p, s, pedal, 2011.7 * pedal, 255.0);
    EXPECT_EQ(o.regen_torque_Nm, 0.0) << pedal;
    EXPECT_EQ(o.friction_force_N, cf_blend_friction_force(&p, pedal));
  }
  // A demand above the friction force goes to regen, up to the table.
  cf_blend_reset(&s);
  const cf_blend_output o = step(p, s, 0.5, 1604.2, 255.0);
  EXPECT_EQ(o.friction_force_N, 1104.2);
  CF_EXPECT_CLOSE(o.regen_force_N, 500.0, 1e-9);
}

TEST(CfRegenBlend, PassiveCurveRecoversWhereTheDemandLiesAboveTheCurve) {
  // A demand of 4000 N per full pedal (driver.brake_gain_N) over the same
  // curve: the motor gets 4000 pedal - f_mech(pedal) at every pedal position.
  const cf_blend_params p = params(CF_BRAKING_PASSIVE, CF_PASSIVE_CURVE);
  cf_blend_state s;
  for (double pedal : {0.1, 0.25, 0.6, 1.0}) {
    cf_blend_reset(&s);
    const double cmd = 4000.0 * pedal;
    const cf_blend_output o = step(p, s, pedal, cmd, 255.0);
    const double f = cf_blend_friction_force(&p, pedal);
    EXPECT_GT(cmd - f, 0.0) << pedal;
    CF_EXPECT_CLOSE(o.regen_force_N, cmd - f, 1e-9) << pedal;
    EXPECT_EQ(o.friction_force_N, f) << pedal;
  }
}

TEST(CfRegenBlend, CommandIsHeldForTheSampleTimeAndRateLimited) {
  cf_blend_params p = params(CF_BRAKING_ACTIVE);
  p.friction_capacity_N = 1e5;  // friction makes up any shortfall here
  cf_blend_state s;
  cf_blend_reset(&s);
  const double k = p.force_per_torque;
  const double cmd = 250.0 * k;  // asks for 250 N*m
  // Sample 0 (t = 0): 0 -> 100 N*m (rate limit), held for 20 steps of 0.01 s.
  int samples = 0;
  for (int i = 0; i < 20; ++i) {
    const cf_blend_output o = step(p, s, 1.0, cmd, 255.0);
    samples += o.sampled_now;
    EXPECT_EQ(o.regen_torque_Nm, 100.0) << i;
    CF_EXPECT_CLOSE(o.friction_force_N, cmd - 100.0 * k, 1e-9);
  }
  EXPECT_EQ(samples, 1);
  // t = 0.2 s: 200 N*m; t = 0.4 s: |250 - 200| < 100 -> 250.
  cf_blend_output o = step(p, s, 1.0, cmd, 255.0);
  EXPECT_EQ(o.sampled_now, 1);
  EXPECT_EQ(o.regen_torque_Nm, 200.0);
  for (int i = 0; i < 19; ++i) EXPECT_EQ(step(p, s, 1.0, cmd, 255.0).sampled_now, 0);
  o = step(p, s, 1.0, cmd, 255.0);
  EXPECT_EQ(o.sampled_now, 1);
  CF_EXPECT_CLOSE(o.regen_torque_Nm, 250.0, 1e-12);
  // Down: the request falls to 40 N*m: 250 -> 150 at the next sample, but the
  // applied torque is clamped to the request at once.
  for (int i = 0; i < 19; ++i) step(p, s, 1.0, cmd, 255.0);
  o = step(p, s, 0.2, 40.0 * k, 255.0);
  EXPECT_EQ(o.sampled_now, 1);
  EXPECT_EQ(s.held_Nm, 150.0);
  CF_EXPECT_CLOSE(o.regen_torque_Nm, 40.0, 1e-12);
}

TEST(CfRegenBlend, NeverAboveTheTableEvenBetweenSamples) {
  const cf_blend_params p = params(CF_BRAKING_ACTIVE);
  cf_blend_state s;
  cf_blend_reset(&s);
  step(p, s, 1.0, 1000.0, 255.0);                      // holds 35.3 N*m
  const cf_blend_output o = step(p, s, 1.0, 1000.0, 0.0);  // table says 0 (standstill, full battery)
  EXPECT_EQ(o.sampled_now, 0);
  EXPECT_EQ(o.regen_torque_Nm, 0.0);
  CF_EXPECT_CLOSE(o.friction_force_N, 1000.0, 1e-12);
}

TEST(CfRegenBlend, StepLongerThanTheSamplePeriodSamplesEveryCall) {
  const cf_blend_params p = params(CF_BRAKING_ACTIVE);
  cf_blend_state s;
  cf_blend_reset(&s);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(step(p, s, 1.0, 2000.0, 255.0, 0.5).sampled_now, 1);
}

TEST(CfRegenBlend, BadParametersAndInputsAreRejected) {
  cf_blend_params p = params(CF_BRAKING_ACTIVE);
  EXPECT_EQ(cf_blend_check_params(&p), CF_BLEND_OK);
  EXPECT_EQ(cf_blend_check_params(nullptr), CF_BLEND_ENULL);
  cf_blend_params bad = p;
  bad.curve_pedal[2] = bad.curve_pedal[1];  // not increasing
  EXPECT_EQ(cf_blend_check_params(&bad), CF_BLEND_EBADPARAM);
  bad = p;
  bad.sample_time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cf_blend_check_params(&bad), CF_BLEND_EBADPARAM);
  bad = p;
  bad.curve_n = CF_BLEND_CURVE_MAX + 1;
  EXPECT_EQ(cf_blend_check_params(&bad), CF_BLEND_EBADPARAM);
  for (double share : {-0.01, 1.01, std::numeric_limits<double>::quiet_NaN()}) {
    bad = p;
    bad.passive_regen_share = share;
    EXPECT_EQ(cf_blend_check_params(&bad), CF_BLEND_EBADPARAM) << share;
  }
  bad = p;
  bad.passive_model = static_cast<cf_passive_model_t>(2);
  EXPECT_EQ(cf_blend_check_params(&bad), CF_BLEND_EBADPARAM);

  cf_blend_state s;
  cf_blend_reset(&s);
  cf_blend_output out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const cf_blend_input inputs[] = {{nan, 0, 0, 0.01}, {1.5, 0, 0, 0.01}, {0.5, -1, 0, 0.01},
                                   {0.5, 100, -1, 0.01}, {0.5, 100, 10, 0.0}, {0.5, 100, 10, nan}};
  for (const auto& in : inputs) {
    EXPECT_EQ(cf_blend_step(&p, &s, &in, &out), CF_BLEND_EBADINPUT);
    EXPECT_EQ(out.regen_torque_Nm, 0.0);
    EXPECT_EQ(s.sampled, 0);  // state untouched
  }
  EXPECT_EQ(cf_blend_step(&p, &s, nullptr, &out), CF_BLEND_ENULL);
}

}  // namespace
}  // namespace cf
