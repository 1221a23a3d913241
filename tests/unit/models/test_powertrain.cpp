// Motor and battery as the simulator uses them: motoring power, SOC
// integration with coulombic efficiency, P_max flagged (never NaN), the
// discharge limit.
#include "models/powertrain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ev/ev_config.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const EvModel& model() {
  static const EvModel m = load_ev_config(test::calib_dir() / "ev_thesis.toml");
  return m;
}

TEST(Powertrain, DrivingPowerIsTorqueTimesSpeedPlusTheLoss) {
  const Motor& m = model().motor;
  const double w = 300.0, tau = 100.0;
  CF_EXPECT_CLOSE_REL(drive_electrical_power(m, tau, w), tau * w + m.drive_loss_W.clamped(w, tau), 1e-15);
  CF_EXPECT_CLOSE_REL(drive_electrical_power(m, tau, w), tau * w / drive_efficiency(m, w, tau), 1e-12);
  EXPECT_EQ(drive_electrical_power(m, 0.0, w), 0.0);
  EXPECT_EQ(drive_electrical_power(m, tau, 0.0), 0.0);
  EXPECT_EQ(drive_torque_max(m, 0.0), 274.4 * 1.5);
}

TEST(Powertrain, SocIntegratesCurrentWithCoulombicEfficiencyOnCharge) {
  const BatteryPack& p = model().pack;
  const double soc = 0.7, dt = 1.0;
  const BatteryStep d = battery_step(p, soc, 20000.0, dt);
  EXPECT_GT(d.current_A, 0.0);
  CF_EXPECT_CLOSE(d.soc_end, soc - d.current_A * dt / (3600.0 * p.capacity_Ah), 1e-15);
  CF_EXPECT_CLOSE_REL(d.p_bus_W, 20000.0, 1e-12);
  // Power identities of the step: EMF = terminal + I^2 R_b; terminal = bus + I^2 R_conn.
  CF_EXPECT_CLOSE_REL(d.p_chemical_W, d.p_terminal_W + d.loss_internal_W, 1e-12);
  CF_EXPECT_CLOSE_REL(d.p_terminal_W, d.p_bus_W + d.loss_connection_W, 1e-12);
  EXPECT_EQ(d.r_ohm, p.r_dis_ohm.clamped(soc));
  const BatteryStep c = battery_step(p, soc, -20000.0, dt);
  EXPECT_LT(c.current_A, 0.0);
  EXPECT_EQ(c.r_ohm, p.r_chg_ohm.clamped(soc));
  CF_EXPECT_CLOSE(c.soc_end, soc - c.current_A * p.coulombic_eff * dt / (3600.0 * p.capacity_Ah), 1e-15);
  CF_EXPECT_CLOSE_REL(c.p_stored_W, -c.voc_V * c.current_A * p.coulombic_eff, 1e-15);
}

TEST(Powertrain, BeyondPmaxDeliversPmaxFlaggedNeverNan) {
  const BatteryPack& p = model().pack;
  const BatteryStep b = battery_step(p, 0.5, 1e9, 0.01);
  EXPECT_TRUE(b.power_limited);
  const double r = b.r_ohm + p.connection_resistance_ohm;
  CF_EXPECT_CLOSE_REL(b.p_bus_W, b.voc_V * b.voc_V / (4 * r), 1e-12);
  EXPECT_TRUE(std::isfinite(b.current_A) && std::isfinite(b.terminal_V) && std::isfinite(b.soc_end));
}

TEST(Powertrain, DischargeLimitHonoursCurrentAndVoltage) {
  const BatteryPack& p = model().pack;
  for (double soc : {0.05, 0.5, 0.95}) {
    const double lim = discharge_power_limit_W(p, soc);
    const BatteryStep b = battery_step(p, soc, lim, 0.01);
    EXPECT_FALSE(b.power_limited);
    EXPECT_LE(b.current_A, p.discharge_current_max_A * (1 + 1e-12)) << soc;
    EXPECT_GE(b.terminal_V, p.voltage_min_V * (1 - 1e-12)) << soc;
    // On one of the limits (not below both).
    const bool on_current = std::fabs(b.current_A - p.discharge_current_max_A) < 1e-6;
    const bool on_voltage = std::fabs(b.terminal_V - p.voltage_min_V) < 1e-6;
    EXPECT_TRUE(on_current || on_voltage) << soc;
    EXPECT_GE(lim, discharge_power_floor_W(p));
  }
}

}  // namespace
}  // namespace cf
