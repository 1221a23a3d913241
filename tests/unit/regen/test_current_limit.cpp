// The charge-current torque limit: the bracketed root satisfies the current
// equation, agrees with the thesis's 1 N*m stepping, and bounds tau*.
#include "regen/current_limit.hpp"

#include <gtest/gtest.h>

#include "core/config.hpp"
#include "ev/ev_config.hpp"
#include "support/test_support.hpp"
#include "unit/regen/thesis_fixture.hpp"

namespace cf {
namespace {

using test::Thesis;
using test::thesis;

TEST(CurrentLimit, RootSatisfiesTheCurrentEquationAndAgreesWithStepping) {
  const Thesis& t = thesis();
  const RegenProblem& pb = t.problem;
  std::size_t roots = 0;
  for (std::size_t k = 0; k < pb.soc_pct.size(); ++k) {
    const RegenBatteryState b = regen_battery_state(t.model.pack, pb.soc_pct[k] / 100, pb.soc_max_regen);
    for (std::size_t j = 0; j < pb.speed_rpm.size(); ++j) {
      const double w = pb.speed_rpm[j] * config::kRpmToRadPerS;
      const std::size_t c = k * pb.speed_rpm.size() + j;
      const double tau = t.limits.torque_Nm[c];
      const CurrentLimit step = current_limit_torque_stepping(t.model.motor, b, w);
      EXPECT_NEAR(step.torque_Nm, tau, 1.0) << "SOC " << pb.soc_pct[k] << " rpm " << pb.speed_rpm[j];
      // The 1 N*m stepping cannot see a root within a step of the motor's
      // limit; elsewhere both name the same binding constraint.
      if (std::fabs(tau - gen_torque_max(t.model.motor, w)) > 1.0)
        EXPECT_EQ(step.binding, t.limits.binding[c]) << "SOC " << pb.soc_pct[k] << " rpm " << pb.speed_rpm[j];
      if (t.limits.binding[c] == CurrentLimitBinding::kChargeCurrent) {
        ++roots;
        // Current at the limit torque, from the inverter power through R_conn and R_chg.
        const RegenPoint p = evaluate_regen_point(b, tau, 1e9, gen_electrical_power(t.model.motor, tau, w));
        EXPECT_NEAR(p.current_A, b.current_max_A, 1e-6) << "SOC " << pb.soc_pct[k] << " rpm " << pb.speed_rpm[j];
        EXPECT_LE(p.current_A, b.current_max_A + 1e-9);
      } else {
        EXPECT_DOUBLE_EQ(tau, gen_torque_max(t.model.motor, w));
      }
    }
  }
  EXPECT_GT(roots, 2000u);  // the current binds over most of the map
}

TEST(CurrentLimit, BoundsTheOptimalTorque) {
  const Thesis& t = thesis();
  const RegenSweep s = sweep_regen_grid(t.problem);
  for (std::size_t c = 0; c < s.torque_Nm.size(); ++c) {
    const double w = t.problem.speed_rpm[c % s.n_speed] * config::kRpmToRadPerS;
    EXPECT_LE(s.torque_Nm[c], std::min(gen_torque_max(t.model.motor, w), t.limits.torque_Nm[c]) + 1e-6) << c;
    // On the grid, tau* sits within one torque step below the current limit where the current binds.
    if (s.binding[c] == RegenBinding::kCurrentLimit) EXPECT_GT(s.torque_Nm[c], t.limits.torque_Nm[c] - 0.5) << c;
  }
}

TEST(CurrentLimit, RisesWithSocAndFallsWithSpeed) {
  const Thesis& t = thesis();
  const std::size_t ns = t.problem.speed_rpm.size();
  for (std::size_t j = 60; j < ns; j += 10) {  // 3000 rpm and above: the current binds
    for (std::size_t k = 1; k < t.problem.soc_pct.size(); ++k)
      EXPECT_GT(t.limits.torque_Nm[k * ns + j], t.limits.torque_Nm[(k - 1) * ns + j])
          << "higher V_oc passes more power at the same current; rpm " << t.problem.speed_rpm[j];
  }
  for (std::size_t j = 61; j < ns; ++j) EXPECT_LT(t.limits.nominal_torque_Nm[j], t.limits.nominal_torque_Nm[j - 1]);
  // At 8500 rpm and 70 % the charge power ~ 150 A * 370 V: tau ~ P / (w eta).
  const double w = 8500 * config::kRpmToRadPerS;
  EXPECT_NEAR(t.limits.nominal_torque_Nm[ns - 1], 150 * 370 / (w * 0.93), 4.0);
}

TEST(CurrentLimit, ZeroSpeedAndUnreachableLimit) {
  const Thesis& t = thesis();
  RegenBatteryState b = regen_battery_state(t.model.pack, 0.7, 0.95);
  CurrentLimit z = current_limit_torque(t.model.motor, b, 0.0);
  EXPECT_EQ(z.binding, CurrentLimitBinding::kZeroSpeed);
  EXPECT_DOUBLE_EQ(z.torque_Nm, 255.0);
  b.current_max_A = 1e6;  // unreachable: the motor's torque limit binds
  CurrentLimit u = current_limit_torque(t.model.motor, b, 500.0);
  EXPECT_EQ(u.binding, CurrentLimitBinding::kMotorTorque);
  EXPECT_DOUBLE_EQ(u.torque_Nm, gen_torque_max(t.model.motor, 500.0));
}

}  // namespace
}  // namespace cf
