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

}  // namespace cf
