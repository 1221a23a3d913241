#include "ev/energy_ledger.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace cf {

namespace {
EnergyLedger::Balance balance(double lhs, std::initializer_list<double> rhs_terms) {
  EnergyLedger::Balance b;
  b.lhs_J = lhs;
  b.largest_term_J = std::fabs(lhs);
  for (double t : rhs_terms) {
    b.rhs_J += t;
    b.largest_term_J = std::max(b.largest_term_J, std::fabs(t));
  }
  b.rel_error = b.largest_term_J > 0.0 ? std::fabs(b.lhs_J - b.rhs_J) / b.largest_term_J : 0.0;
  return b;
}
}  // namespace

EnergyLedger::Balance EnergyLedger::wheel_balance() const {
  return balance(e_traction_J, {delta_kinetic_J(), e_roll_J, e_aero_J, e_grade_J, e_brake_friction_J,
                                e_brake_regen_wheel_J});
}

EnergyLedger::Balance EnergyLedger::powertrain_balance() const {
  return balance(e_chemical_J + e_unmet_J,
                 {delta_kinetic_J(), e_roll_J, e_aero_J, e_grade_J, e_brake_friction_J, e_drivetrain_loss_J,
                  e_motor_loss_J, e_i2r_loss_J, e_connection_loss_J});
}

EnergyLedger EvLedgerSums::ledger(double dt, double r_conn, double eta_c) const {
  EnergyLedger L;
  L.e_traction_J = traction_W * dt;
  L.e_roll_J = roll_W * dt;
  L.e_aero_J = aero_W * dt;
  L.e_grade_J = grade_W * dt;
  L.e_brake_friction_J = friction_W * dt;
  L.e_brake_regen_wheel_J = regen_wheel_W * dt;
  L.e_shaft_drive_J = shaft_drive_W * dt;
  L.e_shaft_regen_J = shaft_regen_W * dt;
  L.e_drivetrain_loss_J = (shaft_drive_W - traction_W + regen_wheel_W - shaft_regen_W) * dt;
  L.e_dis_J = dis_W * dt;
  L.e_reg_J = reg_W * dt;
  L.e_motor_loss_J = (dis_W - shaft_drive_W + shaft_regen_W - reg_W) * dt;
  L.e_bus_out_J = bus_out_W * dt;
  L.e_bus_in_J = -bus_in_W * dt;
  // Terminal power V_b I = V_oc I - I^2 R_b.
  L.e_battery_out_J = (chem_out_W - (i2r_W - i2r_in_W)) * dt;
  L.e_battery_in_J = -(chem_in_W - i2r_in_W) * dt;
  L.e_i2r_loss_J = i2r_W * dt;
  L.e_connection_loss_J = r_conn * i2_A2 * dt;
  L.e_chemical_J = (chem_out_W + chem_in_W) * dt;
  // Stored energy changes by -V_oc I, times eta_c on charge (SPEC A.5).
  L.e_stored_change_J = -(chem_out_W + eta_c * chem_in_W) * dt;
  L.e_coulombic_loss_J = -(1.0 - eta_c) * chem_in_W * dt;
  L.e_unmet_J = unmet_W * dt;
  L.flagged_steps = flagged_steps;
  return L;
}

}  // namespace cf
