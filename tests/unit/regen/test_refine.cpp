// NLopt refinement: never worse than the grid, always admissible, and on the
// binding limit the closed forms predict.
#include "regen/refine.hpp"

#include <gtest/gtest.h>

#include "core/config.hpp"
#include "unit/regen/thesis_fixture.hpp"

namespace cf {
namespace {

using test::Thesis;
using test::thesis;

TEST(Refine, EveryCellFeasibleAndNeverWorseThanTheGrid) {
  const Thesis& t = thesis();
  ASSERT_EQ(t.refined().cells.size(), t.grid.optimum.size());
  for (std::size_t c = 0; c < t.refined().cells.size(); ++c) {
    const RefinedCell& r = t.refined().cells[c];
    EXPECT_EQ(r.point.violations, 0) << c;
    EXPECT_GE(r.point.objective_W, t.grid.optimum[c].objective_W) << c;
    EXPECT_FALSE(r.fell_back) << c << ": " << r.note;
  }
  EXPECT_EQ(t.refined().fallbacks, 0u);
  // The grid's 0.5 N*m step leaves up to one step of charge power on the
  // table where the current binds (~0.5 N*m * w * eta, i.e. ~0.4 kW at 8500 rpm).
  EXPECT_GT(t.refined().improvement_max_W, 50.0);
  EXPECT_LT(t.refined().improvement_max_W, 600.0);
  EXPECT_GT(t.refined().improvement_mean_W, 0.0);
}

TEST(Refine, SitsOnTheBindingLimit) {
  const Thesis& t = thesis();
  const std::size_t ns = t.problem.speed_rpm.size();
  std::size_t current_cells = 0;
  for (std::size_t c = 0; c < t.refined().cells.size(); ++c) {
    const double w = t.problem.speed_rpm[c % ns] * config::kRpmToRadPerS;
    const RefinedCell& r = t.refined().cells[c];
    switch (t.grid.binding[c]) {
      case RegenBinding::kCurrentLimit:
        // The continuous optimum is the charge-current limit torque itself.
        ++current_cells;
        EXPECT_NEAR(r.torque_Nm, t.limits.torque_Nm[c], 1e-5) << c;
        EXPECT_NEAR(r.point.current_A, t.model.pack.charge_current_max_A, 1e-5) << c;
        break;
      case RegenBinding::kTorqueLimit:
        EXPECT_NEAR(r.torque_Nm, gen_torque_max(t.model.motor, w), 1e-9) << c;
        break;
      case RegenBinding::kVoltageLimit:
        EXPECT_NEAR(r.point.terminal_V, t.model.pack.voltage_max_V, 1e-5) << c;
        break;
      default:
        break;
    }
  }
  EXPECT_GT(current_cells, 2000u);
}

TEST(Refine, PowerSlopeMatchesTheBilinearMap) {
  const Thesis& t = thesis();
  // Inside a map cell the loss is linear in tau at fixed w (bilinear loss
  // map), so P_e = tau w - (a + b tau) exactly and the slope is w - b.
  const double w = 3000 * config::kRpmToRadPerS;
  const double t0 = 150.0, t1 = 160.0;  // inside one cell of the 1.5-scaled axis (147..176.4)
  const double l0 = t.model.motor.gen_loss_W.clamped(w, t0), l1 = t.model.motor.gen_loss_W.clamped(w, t1);
  const double b = (l1 - l0) / (t1 - t0), a = l0 - b * t0;
  for (double tau : {151.0, 155.5, 159.0}) {
    PowerSlope s = gen_power_and_slope(t.model.motor, tau, w);
    CF_EXPECT_CLOSE_REL(s.p_W, tau * w - (a + b * tau), 1e-12);
    CF_EXPECT_CLOSE_REL(s.dp_dtau, w - b, 1e-7);
  }
}

}  // namespace
}  // namespace cf

namespace cf {
namespace {

TEST(RegenPhysics, CurrentRegimeRisesWithSocVoltageRegimeFallsToZero) {
  const Thesis& t = thesis();
  const std::size_t ns = t.problem.speed_rpm.size();
  const std::size_t j = 120;  // 6000 rpm
  ASSERT_EQ(t.problem.speed_rpm[j], 6000.0);
  double prev = 0;
  std::size_t k = 0;
  // Charge current binds: a higher V_oc passes more power at the same current.
  for (; t.grid.binding[k * ns + j] == RegenBinding::kCurrentLimit; ++k) {
    EXPECT_GT(t.refined().cells[k * ns + j].torque_Nm, prev) << "SOC " << t.problem.soc_pct[k];
    prev = t.refined().cells[k * ns + j].torque_Nm;
  }
  EXPECT_GE(k, 17u);  // up to 85 % at least
  // Terminal voltage binds: tau* falls steeply towards full charge ...
  ASSERT_EQ(t.grid.binding[k * ns + j], RegenBinding::kVoltageLimit);
  const double peak = prev;
  for (; k < t.problem.soc_pct.size() && t.grid.binding[k * ns + j] == RegenBinding::kVoltageLimit; ++k) {
    EXPECT_LT(t.refined().cells[k * ns + j].torque_Nm, prev) << "SOC " << t.problem.soc_pct[k];
    prev = t.refined().cells[k * ns + j].torque_Nm;
  }
  // 85 -> 95 % SOC: V_oc rises ~12 V towards the 374.4 V limit, the allowed
  // current falls from 150 A to ~66 A ((374.4 - 370.7) V / 0.056 ohm).
  EXPECT_LT(prev, 0.6 * peak);
  // ... and is zero at full charge.
  EXPECT_EQ(t.refined().cells[(t.problem.soc_pct.size() - 1) * ns + j].torque_Nm, 0.0);
  // At low speed the motor's torque limit binds whatever the SOC below 90 %.
  for (std::size_t kk = 0; kk < 18; ++kk) EXPECT_EQ(t.grid.binding[kk * ns + 20], RegenBinding::kTorqueLimit);
}

}  // namespace
}  // namespace cf
