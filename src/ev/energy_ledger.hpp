// The energy ledger of one EV run (SPEC A.7; the sums and the balances are
// the plant kernels' src/plant/plant_ev_ledger.h), built from the very step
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
#include "plant_ev_ledger.h"

namespace cf {

// Everything one step did (plant_ev_step: forces already averaged over the
// step; the fields and their units are documented there).
struct EvStepQuantities : plant_ev_step {
  EvStepQuantities() : plant_ev_step{} {}
};

// The ledger's energies (plant_ev_ledger, all in J) and its balances.
struct EnergyLedger : plant_ev_ledger {
  EnergyLedger() : plant_ev_ledger{} {}
  explicit EnergyLedger(const plant_ev_ledger& l) : plant_ev_ledger(l) {}

  double delta_kinetic_J() const { return e_kin_end_J - e_kin_start_J; }
  // ERR = E_reg / E_dis, % (thesis eq 2.21); 0 when nothing was driven.
  double err_pct() const { return plant_ev_err_pct(this); }

  // lhs_J, rhs_J, largest_term_J, rel_error = |lhs - rhs| / largest term.
  using Balance = plant_balance;
  Balance wheel_balance() const { return plant_ev_wheel_balance(this); }  // SPEC A.7's balance
  Balance powertrain_balance() const { return plant_ev_powertrain_balance(this); }  // from the cells' EMF to the road
};

// The running sums a run accumulates (plant_ev_sums: one per step quantity,
// in power units; the ledger is these sums times dt, formed once in
// ledger()). A step adds a handful of products, and the sums live in
// registers when the simulator keeps them in a local.
struct EvLedgerSums : plant_ev_sums {
  EvLedgerSums() : plant_ev_sums{} {}
  void add(const EvStepQuantities& q) { plant_ev_sums_add(this, &q); }

  // The ledger of steps of dt_s (s) with these sums. e_kin_start/end are the
  // caller's; R_conn (ohm) and the coulombic efficiency are the pack's.
  EnergyLedger ledger(double dt_s, double connection_resistance_ohm, double coulombic_eff) const {
    return EnergyLedger(plant_ev_ledger_of(this, dt_s, connection_resistance_ohm, coulombic_eff));
  }
};

}  // namespace cf
