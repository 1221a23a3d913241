// The energy ledger of one EV run (SPEC A.7), built from the very step
// quantities that drive the dynamics (ev/ev_sim.cpp), so that its balances
// close by construction:
//
//   wheel:      W_traction = dE_kin + E_roll + E_aero + E_grade
//                            + E_brake,friction + E_brake,regen(wheel)
//   powertrain: E_chemical = dE_kin + E_roll + E_aero + E_grade + E_brake,friction
//                            + drivetrain loss + motor/inverter loss
//                            + I^2 R_b loss + connection loss - E_unmet
// where every work is F * V_mean * dt of the step (models/longitudinal.hpp),
// E_chemical = Int V_oc I dt is what the cells' EMF gives (net), and E_unmet
// is the electrical demand the battery could not deliver (steps beyond
// P_max, which are flagged). All energies in J; signed where stated.
#pragma once

#include <cstddef>

#include "models/powertrain.hpp"

namespace cf {

// Everything one step did (forces already averaged over the step).
struct EvStepQuantities {
  double dt_s = 0;
  double speed_mean_mps = 0;
  double drive_N = 0, friction_N = 0, regen_N = 0;
  double roll_N = 0, aero_N = 0, grade_N = 0;
  double motor_speed_mean_rad_s = 0;
  double drive_torque_Nm = 0;  // >= 0
  double regen_torque_Nm = 0;  // >= 0 (magnitude)
  double p_dis_W = 0;          // electrical into the inverter while driving
  double p_reg_W = 0;          // electrical out of the inverter while regenerating
  BatteryStep battery;         // at P_e = p_dis - p_reg
};

struct EnergyLedger {
  // At the wheels.
  double e_traction_J = 0;           // Int F_drv V dt
  double e_roll_J = 0;
  double e_aero_J = 0;
  double e_grade_J = 0;              // signed (> 0 climbing)
  double e_brake_friction_J = 0;
  double e_brake_regen_wheel_J = 0;  // Int F_brk,reg V dt
  double e_kin_start_J = 0;          // 1/2 m_eq V^2 at the start and end of the run
  double e_kin_end_J = 0;
  // Drivetrain and motor.
  double e_shaft_drive_J = 0;        // Int tau w dt while driving
  double e_shaft_regen_J = 0;        // Int tau w dt while regenerating
  double e_drivetrain_loss_J = 0;
  double e_motor_loss_J = 0;         // motor + inverter
  double e_dis_J = 0;                // E_dis = Int P_dis dt (SPEC A.7)
  double e_reg_J = 0;                // E_reg = Int P_reg dt
  // Battery.
  double e_bus_out_J = 0;            // inverter DC side, delivered, out of / into the pack
  double e_bus_in_J = 0;
  double e_battery_out_J = 0;        // at the terminals (V_b I), discharge
  double e_battery_in_J = 0;         // at the terminals, charge (>= 0)
  double e_i2r_loss_J = 0;           // I^2 R_b
  double e_connection_loss_J = 0;    // I^2 R_conn
  double e_chemical_J = 0;           // Int V_oc I dt, net (> 0: the cells gave energy)
  double e_stored_change_J = 0;      // Int -V_oc I eta dt: change of stored energy
  double e_coulombic_loss_J = 0;     // V_oc |I| (1 - eta_b) while charging
  double e_unmet_J = 0;              // demand beyond P_max, not delivered
  std::size_t flagged_steps = 0;

  void add(const EvStepQuantities& q) {
    const double dx = q.speed_mean_mps * q.dt_s;  // distance of the step
    e_traction_J += q.drive_N * dx;
    e_roll_J += q.roll_N * dx;
    e_aero_J += q.aero_N * dx;
    e_grade_J += q.grade_N * dx;
    e_brake_friction_J += q.friction_N * dx;
    const double regen_wheel = q.regen_N * dx;
    e_brake_regen_wheel_J += regen_wheel;
    const double shaft_drive = q.drive_torque_Nm * q.motor_speed_mean_rad_s * q.dt_s;
    const double shaft_regen = q.regen_torque_Nm * q.motor_speed_mean_rad_s * q.dt_s;
    e_shaft_drive_J += shaft_drive;
    e_shaft_regen_J += shaft_regen;
    e_drivetrain_loss_J += (shaft_drive - q.drive_N * dx) + (regen_wheel - shaft_regen);
    e_dis_J += q.p_dis_W * q.dt_s;
    e_reg_J += q.p_reg_W * q.dt_s;
    e_motor_loss_J += (q.p_dis_W * q.dt_s - shaft_drive) + (shaft_regen - q.p_reg_W * q.dt_s);
    const BatteryStep& b = q.battery;
    if (b.p_bus_W >= 0.0) e_bus_out_J += b.p_bus_W * q.dt_s;
    else e_bus_in_J -= b.p_bus_W * q.dt_s;
    if (b.p_terminal_W >= 0.0) e_battery_out_J += b.p_terminal_W * q.dt_s;
    else e_battery_in_J -= b.p_terminal_W * q.dt_s;
    e_i2r_loss_J += b.loss_internal_W * q.dt_s;
    e_connection_loss_J += b.loss_connection_W * q.dt_s;
    e_chemical_J += b.p_chemical_W * q.dt_s;
    e_stored_change_J += b.p_stored_W * q.dt_s;
    if (b.p_chemical_W < 0.0) e_coulombic_loss_J += (-b.p_chemical_W - b.p_stored_W) * q.dt_s;
    const double demand = q.p_dis_W - q.p_reg_W;
    if (b.power_limited) {
      e_unmet_J += (demand - b.p_bus_W) * q.dt_s;
      ++flagged_steps;
    }
  }

  double delta_kinetic_J() const { return e_kin_end_J - e_kin_start_J; }
  // ERR = E_reg / E_dis, % (thesis eq 2.21); 0 when nothing was driven.
  double err_pct() const { return e_dis_J > 0.0 ? 100.0 * e_reg_J / e_dis_J : 0.0; }

  struct Balance {
    double lhs_J = 0, rhs_J = 0;
    double largest_term_J = 0;
    double rel_error = 0;  // |lhs - rhs| / largest term
  };
  Balance wheel_balance() const;       // SPEC A.7's balance
  Balance powertrain_balance() const;  // from the cells' EMF to the road
};

}  // namespace cf
