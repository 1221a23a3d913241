// One regen point: the power path closes (P_e = V_b I + I^2 R_conn,
// V_b I = V_oc I + I^2 R_chg) and the admissibility rules.
#include "regen/regen_point.hpp"

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace cf {
namespace {

RegenBatteryState state() {
  RegenBatteryState b;
  b.soc = 0.7;
  b.voc_V = 350.0;
  b.r_chg_ohm = 0.05;
  b.r_dis_ohm = 0.06;
  b.r_conn_ohm = 0.02;
  b.eta_coulomb = 0.99;
  b.current_max_A = 150;
  b.voltage_max_V = 374.4;
  return b;
}

TEST(RegenPoint, PowerBalanceCloses) {
  const RegenBatteryState b = state();
  for (double pe : {1.0, 1000.0, 20000.0, 52000.0}) {
    RegenPoint p = evaluate_regen_point(b, 100.0, 200.0, pe);
    const double I = p.current_A;
    // Inverter output = terminal power + connection loss.
    CF_EXPECT_CLOSE_REL(p.p_terminal_W + I * I * b.r_conn_ohm, pe, 1e-13);
    // Terminal power = V_oc I + I^2 R_chg; stored = V_oc I eta_b; eq 2.17 term.
    CF_EXPECT_CLOSE_REL(p.p_terminal_W, b.voc_V * I + I * I * b.r_chg_ohm, 1e-13);
    CF_EXPECT_CLOSE_REL(p.p_stored_W, b.voc_V * I * 0.99, 1e-14);
    CF_EXPECT_CLOSE_REL(p.p_reg_W, p.p_terminal_W * 0.99, 1e-14);
    EXPECT_EQ(p.violations, 0);
    EXPECT_EQ(p.objective_W, p.p_reg_W);
  }
}

TEST(RegenPoint, AdmissibilityRules) {
  RegenBatteryState b = state();
  EXPECT_EQ(evaluate_regen_point(b, 201.0, 200.0, 1000).violations, kViolTorque);
  // 150 A at 350 V is ~52.5 kW plus losses: 60 kW breaks the current limit.
  RegenPoint p = evaluate_regen_point(b, 100.0, 200.0, 60000);
  EXPECT_TRUE(p.violations & kViolCurrent);
  EXPECT_EQ(p.objective_W, p.p_reg_W + kRegenPenalty);
  // Near full charge the terminal voltage binds first.
  b.voc_V = 370.0;
  p = evaluate_regen_point(b, 100.0, 200.0, 40000);  // ~107 A: V_b ~ 375 V > 374.4
  EXPECT_EQ(p.violations, kViolVoltage) << p.terminal_V;
  // Above SOC_max,regen any torque is inadmissible, but tau = 0 never is.
  b = state();
  b.soc_allows_regen = false;
  EXPECT_EQ(evaluate_regen_point(b, 1.0, 200.0, 100).violations, kViolSoc);
  RegenPoint zero = evaluate_regen_point(b, 0.0, 200.0, 0.0);
  EXPECT_EQ(zero.violations, 0);
  EXPECT_EQ(zero.objective_W, 0.0);
  // Open-circuit voltage above the limit: tau = 0 draws no current, still admissible.
  b = state();
  b.voc_V = 380.0;
  EXPECT_EQ(evaluate_regen_point(b, 0.0, 200.0, 0.0).violations, 0);
}

TEST(RegenPoint, NegativeInverterPowerDischargesThroughRdis) {
  RegenPoint p = evaluate_regen_point(state(), 1.0, 200.0, -500.0);
  EXPECT_LT(p.current_A, 0.0);
  CF_EXPECT_CLOSE_REL(p.p_terminal_W + p.current_A * p.current_A * 0.02, -500.0, 1e-13);
  CF_EXPECT_CLOSE_REL(p.p_terminal_W, 350.0 * p.current_A + p.current_A * p.current_A * 0.06, 1e-13);
  EXPECT_LT(p.objective_W, 0.0);  // never better than not regenerating
}

}  // namespace
}  // namespace cf
