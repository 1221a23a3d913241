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

// The running sums a run accumulates, one per step quantity, in power units
// (every step has the same dt, so the ledger is these sums times dt, formed
// once in ledger()): a step adds a handful of products, and the sums live in
// registers when the simulator keeps them in a local. The battery sums are
// split by the sign of the current: with V_oc > 0 the chemical, terminal and
// bus powers all share that sign (V_b > V_oc / 2 > 0 on discharge, the Rint
// solution keeps I <= V_oc / 2(R_b + R_conn)), so one split serves them all.
struct EvLedgerSums {
  double distance_mps = 0;  // Sum V_mean
  double traction_W = 0, roll_W = 0, aero_W = 0, grade_W = 0, friction_W = 0, regen_wheel_W = 0;  // Sum F V_mean
  double shaft_drive_W = 0, shaft_regen_W = 0;  // Sum tau w_mean
  double dis_W = 0, reg_W = 0;                  // Sum P_dis, Sum P_reg
  // Battery; "out" while discharging (I >= 0), "in" while charging (I < 0).
  double bus_out_W = 0, bus_in_W = 0;    // delivered inverter DC power (signed)
  double chem_out_W = 0, chem_in_W = 0;  // V_oc I (signed)
  double i2r_W = 0, i2r_in_W = 0;        // I^2 R_b, all steps and charging steps
  double i2_A2 = 0;                      // I^2 (the connection loss is R_conn Sum I^2)
  double unmet_W = 0;                    // demand beyond P_max
  std::size_t flagged_steps = 0;

  void add(const EvStepQuantities& q) {
    const double vm = q.speed_mean_mps;
    distance_mps += vm;
    traction_W += q.drive_N * vm;
    roll_W += q.roll_N * vm;
    aero_W += q.aero_N * vm;
    grade_W += q.grade_N * vm;
    friction_W += q.friction_N * vm;
    regen_wheel_W += q.regen_N * vm;
    shaft_drive_W += q.drive_torque_Nm * q.motor_speed_mean_rad_s;
    shaft_regen_W += q.regen_torque_Nm * q.motor_speed_mean_rad_s;
    dis_W += q.p_dis_W;
    reg_W += q.p_reg_W;
    const BatteryStep& b = q.battery;
    const double i2 = b.current_A * b.current_A;
    const double i2r = i2 * b.r_ohm;
    i2_A2 += i2;
    i2r_W += i2r;
    if (b.current_A >= 0.0) {
      bus_out_W += b.p_bus_W;
      chem_out_W += b.p_chemical_W;
    } else {
      bus_in_W += b.p_bus_W;
      chem_in_W += b.p_chemical_W;
      i2r_in_W += i2r;
    }
    if (b.power_limited) {
      unmet_W += (q.p_dis_W - q.p_reg_W) - b.p_bus_W;
      ++flagged_steps;
    }
  }

  // The ledger of steps of dt_s (s) with these sums. e_kin_start/end are the
  // caller's; R_conn (ohm) and the coulombic efficiency are the pack's.
  EnergyLedger ledger(double dt_s, double connection_resistance_ohm, double coulombic_eff) const;
};

}  // namespace cf
