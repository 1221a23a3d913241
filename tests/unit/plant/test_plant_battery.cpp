// The EV battery step and ledger kernels (src/plant/plant_battery.h,
// plant_ev_ledger.h): Coulomb counting at constant power, the power split,
// and the balances of a ledger built from kernel steps closing.
#include "plant_battery.h"
#include "plant_ev_ledger.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

TEST(PlantBattery, CoulombCountingAndPowerSplitAtConstantPower) {
  const double voc = 360.0, r_b = 0.1, r_c = 0.02, q_ah = 60.0, dt = 1.0;
  const plant_battery_step d = plant_battery_step_at(voc, r_b, r_c, 0.98, q_ah, 0.7, 30e3, dt);
  const double i = (voc - std::sqrt(voc * voc - 4.0 * (r_b + r_c) * 30e3)) / (2.0 * (r_b + r_c));
  EXPECT_NEAR(d.current_A, i, 1e-9);
  EXPECT_NEAR(d.soc_end, 0.7 - i * dt / (3600.0 * q_ah), 1e-15);  // no coulombic loss on discharge
  EXPECT_NEAR(d.p_chemical_W, d.p_bus_W + d.loss_internal_W + d.loss_connection_W, 1e-8);
  EXPECT_NEAR(d.terminal_V, voc - i * r_b, 1e-12);
  const plant_battery_step c = plant_battery_step_at(voc, r_b, r_c, 0.98, q_ah, 0.7, -20e3, dt);
  EXPECT_LT(c.current_A, 0.0);
  EXPECT_NEAR(c.soc_end, 0.7 - c.current_A * 0.98 * dt / (3600.0 * q_ah), 1e-15);  // eta_b on charge
  EXPECT_NEAR(c.p_stored_W, -voc * c.current_A * 0.98, 1e-9);
  const plant_battery_step l = plant_battery_step_at(voc, r_b, r_c, 0.98, q_ah, 0.7, 1e9, dt);
  EXPECT_EQ(l.power_limited, 1);
  EXPECT_NEAR(l.p_bus_W, voc * voc / (4.0 * (r_b + r_c)), 1e-6);
}

TEST(PlantEvLedger, BalancesOfKernelStepsClose) {
  // Random steps through the kernels (road, longitudinal, battery): both
  // balances close to rounding, whatever the forces.
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double m = 1600.0, dt = 0.01, n = 7.5, rw = 0.3, eta = 0.95;
  const plant_road_coeffs k = plant_road_coeffs_of(1550.0, 9.81, 0.01, 1.2, 0.3, 2.2);
  plant_ev_sums sums = {};
  double v = 15.0, soc = 0.6;
  for (int s = 0; s < 20000; ++s) {
    const bool drive = u(rng) < 0.5;
    const double tau = drive ? 200.0 * u(rng) : 0.0, tau_reg = drive ? 0.0 : 150.0 * u(rng);
    const plant_road_load road = plant_road_load_at(&k, v, plant_slope_of(0.02 * (u(rng) - 0.5)));
    const plant_longitudinal ls = plant_longitudinal_step(m, 1.0 / m, v, road, tau * n * eta / rw, 100.0 * u(rng),
                                                          tau_reg * n / (rw * eta), dt);
    const double wm = plant_motor_speed_rad_s(ls.speed_mean_mps, n, rw);
    const double td = tau * ls.moving_fraction, tr = tau_reg * ls.moving_fraction;
    const double p_dis = td * wm / 0.9, p_reg = tr * wm * 0.9;
    const plant_battery_step b = plant_battery_step_at(350.0, 0.1, 0.01, 0.97, 50.0, soc, p_dis - p_reg, dt);
    const plant_ev_step q = plant_ev_step_of(&ls, wm, td, tr, p_dis, p_reg, &b);
    plant_ev_sums_add(&sums, &q);
    v = ls.speed_end_mps;
    soc = b.soc_end;
    if (v > 40.0 || v == 0.0) v = 15.0 * u(rng) + 1.0;  // keep the car moving
  }
  // The speed resets break dE_kin, so the chain from the cells to the wheel
  // is checked without it.
  plant_ev_ledger L = plant_ev_ledger_of(&sums, dt, 0.01, 0.97);
  // E_chemical = W_traction + drivetrain loss + motor loss + I^2 R + I^2 R_conn (nothing unmet).
  EXPECT_EQ(L.flagged_steps, 0u);
  const double rhs = L.e_traction_J - L.e_brake_regen_wheel_J + L.e_drivetrain_loss_J + L.e_motor_loss_J +
                     L.e_i2r_loss_J + L.e_connection_loss_J;
  EXPECT_NEAR(L.e_chemical_J, rhs, 1e-9 * std::fabs(L.e_traction_J));
  // At the terminals: V_b I = V_oc I - I^2 R_b, so out - in = E_chemical - I^2 R_b.
  EXPECT_NEAR(L.e_battery_out_J - L.e_battery_in_J, L.e_chemical_J - L.e_i2r_loss_J, 1e-9 * std::fabs(L.e_chemical_J));
  // The balance helper: lhs = sum of terms gives 0.
  const double t[3] = {1.0, -2.0, 4.0};
  const plant_balance bal = plant_balance_of(3.0, t, 3);
  EXPECT_EQ(bal.rel_error, 0.0);
  EXPECT_EQ(bal.largest_term_J, 4.0);
  EXPECT_NEAR(plant_balance_of(3.5, t, 3).rel_error, 0.5 / 4.0, 1e-15);
  L.e_dis_J = 200.0;
  L.e_reg_J = 50.0;
  EXPECT_EQ(plant_ev_err_pct(&L), 25.0);
}

}  // namespace
