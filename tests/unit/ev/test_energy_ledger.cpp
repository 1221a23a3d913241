// EvLedgerSums (ev/energy_ledger.hpp): the ledger formed once from per-step
// power sums equals the ledger accumulated step by step in joules, with every
// energy formed from its own step quantity (the definitions of SPEC A.7),
// over random steps that drive, brake, charge, discharge and hit P_max.
#include "ev/energy_ledger.hpp"

#include <gtest/gtest.h>

#include <random>

#include "support/test_support.hpp"

namespace cf {
namespace {

TEST(EvLedgerSums, EqualsTheStepByStepLedger) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double dt = 0.01, r_conn = 0.02, eta_c = 0.97;
  EvLedgerSums sums;
  EnergyLedger want;  // accumulated in J, one energy per step quantity
  for (int k = 0; k < 20000; ++k) {
    EvStepQuantities q;
    q.speed_mean_mps = 30.0 * u(rng);
    const bool driving = u(rng) < 0.6;
    q.drive_N = driving ? 3000.0 * u(rng) : 0.0;
    q.friction_N = driving ? 0.0 : 2000.0 * u(rng);
    q.regen_N = driving ? 0.0 : 3000.0 * u(rng);
    q.roll_N = 150.0;
    q.aero_N = 0.4 * q.speed_mean_mps * q.speed_mean_mps;
    q.grade_N = 500.0 * (u(rng) - 0.5);
    q.motor_speed_mean_rad_s = q.speed_mean_mps * 7.5 / 0.27;
    q.drive_torque_Nm = q.drive_N * 0.27 / (7.5 * 0.95);
    q.regen_torque_Nm = q.regen_N * 0.27 * 0.95 / 7.5;
    q.p_dis_W = q.drive_torque_Nm * q.motor_speed_mean_rad_s / 0.9;
    q.p_reg_W = q.regen_torque_Nm * q.motor_speed_mean_rad_s * 0.9;
    const double voc = 300.0 + 50.0 * u(rng), r_b = 0.1 + 0.05 * u(rng);
    const double demand = q.p_dis_W - q.p_reg_W;
    const bool limited = demand > 0.0 && u(rng) < 0.01;  // a few steps beyond P_max
    // The battery step of the kernel (its own tests: tests/unit/plant); SOC is not the ledger's.
    q.battery = plant_battery_step_at(voc, r_b, r_conn, eta_c, 50.0, 0.5, limited ? 1e9 : demand, dt);
    const BatteryStep& b = q.battery;
    if (limited) q.p_dis_W = demand + q.p_reg_W + 1e5;  // the demand the battery could not meet
    sums.add(q);

    const double dx = q.speed_mean_mps * dt;
    want.e_traction_J += q.drive_N * dx;
    want.e_roll_J += q.roll_N * dx;
    want.e_aero_J += q.aero_N * dx;
    want.e_grade_J += q.grade_N * dx;
    want.e_brake_friction_J += q.friction_N * dx;
    want.e_brake_regen_wheel_J += q.regen_N * dx;
    const double shaft_d = q.drive_torque_Nm * q.motor_speed_mean_rad_s * dt;
    const double shaft_r = q.regen_torque_Nm * q.motor_speed_mean_rad_s * dt;
    want.e_shaft_drive_J += shaft_d;
    want.e_shaft_regen_J += shaft_r;
    want.e_drivetrain_loss_J += (shaft_d - q.drive_N * dx) + (q.regen_N * dx - shaft_r);
    want.e_dis_J += q.p_dis_W * dt;
    want.e_reg_J += q.p_reg_W * dt;
    want.e_motor_loss_J += (q.p_dis_W * dt - shaft_d) + (shaft_r - q.p_reg_W * dt);
    (b.p_bus_W >= 0.0 ? want.e_bus_out_J : want.e_bus_in_J) += std::fabs(b.p_bus_W) * dt;
    (b.p_terminal_W >= 0.0 ? want.e_battery_out_J : want.e_battery_in_J) += std::fabs(b.p_terminal_W) * dt;
    want.e_i2r_loss_J += b.loss_internal_W * dt;
    want.e_connection_loss_J += b.loss_connection_W * dt;
    want.e_chemical_J += b.p_chemical_W * dt;
    want.e_stored_change_J += b.p_stored_W * dt;
    if (b.p_chemical_W < 0.0) want.e_coulombic_loss_J += (-b.p_chemical_W - b.p_stored_W) * dt;
    if (b.power_limited) {
      want.e_unmet_J += (q.p_dis_W - q.p_reg_W - b.p_bus_W) * dt;
      ++want.flagged_steps;
    }
  }
  const EnergyLedger got = sums.ledger(dt, r_conn, eta_c);
  ASSERT_GT(want.flagged_steps, 50u);
  ASSERT_GT(want.e_battery_in_J, 1e5);
  ASSERT_GT(want.e_coulombic_loss_J, 1e3);
  EXPECT_EQ(got.flagged_steps, want.flagged_steps);
  const double scale = want.e_dis_J;  // derived losses are differences of sums of this size
  for (auto [g, w, name] :
       {std::tuple{got.e_traction_J, want.e_traction_J, "traction"}, {got.e_roll_J, want.e_roll_J, "roll"},
        {got.e_aero_J, want.e_aero_J, "aero"}, {got.e_grade_J, want.e_grade_J, "grade"},
        {got.e_brake_friction_J, want.e_brake_friction_J, "friction"},
        {got.e_brake_regen_wheel_J, want.e_brake_regen_wheel_J, "regen wheel"},
        {got.e_shaft_drive_J, want.e_shaft_drive_J, "shaft drive"}, {got.e_shaft_regen_J, want.e_shaft_regen_J, "shaft regen"},
        {got.e_drivetrain_loss_J, want.e_drivetrain_loss_J, "drivetrain loss"}, {got.e_dis_J, want.e_dis_J, "E_dis"},
        {got.e_reg_J, want.e_reg_J, "E_reg"}, {got.e_motor_loss_J, want.e_motor_loss_J, "motor loss"},
        {got.e_bus_out_J, want.e_bus_out_J, "bus out"}, {got.e_bus_in_J, want.e_bus_in_J, "bus in"},
        {got.e_battery_out_J, want.e_battery_out_J, "battery out"}, {got.e_battery_in_J, want.e_battery_in_J, "battery in"},
        {got.e_i2r_loss_J, want.e_i2r_loss_J, "I2R"}, {got.e_connection_loss_J, want.e_connection_loss_J, "connection"},
        {got.e_chemical_J, want.e_chemical_J, "chemical"}, {got.e_stored_change_J, want.e_stored_change_J, "stored"},
        {got.e_coulombic_loss_J, want.e_coulombic_loss_J, "coulombic"}, {got.e_unmet_J, want.e_unmet_J, "unmet"}}) {
    EXPECT_NEAR(g, w, 1e-11 * scale) << name;
    EXPECT_NE(w, 0.0) << name << ": the test exercises every entry";
  }
}

}  // namespace
}  // namespace cf
