// The charge-current torque limit (SPEC A.10, thesis eqs 3.15-3.16 with the
// dimensionally sound power balance): the generating torque at speed w whose
// battery charge current is exactly I_b,max,
//   tau * w - P_loss,gen(w, tau) = I_b,max * V_inv,
//   V_inv = V_b + I_b,max * R_conn,  V_b = V_oc(SOC) + I_b,max * R_chg(SOC),
// implicit in tau because the loss depends on tau.
//
// Solved as a bracketed root problem (Boost.Math TOMS 748): the bracket is
// the first interval of the map's torque breakpoints (and tau_gen,max) where
// P_e(tau) reaches the target, so the result is the FIRST torque at which the
// current reaches the limit (a limit must be safe: above it the current is
// too high, even if a loss-heavy corner of a map dipped below again).
// Where P_e stays below the target up to tau_gen,max(w), or at standstill,
// the limit is tau_gen,max(w) and the motor's torque limit is what binds.
#pragma once

#include <vector>

#include "models/motor.hpp"
#include "regen/grid_sweep.hpp"
#include "regen/regen_point.hpp"

namespace cf {

enum class CurrentLimitBinding : unsigned char {
  kChargeCurrent = 0,  // a root: the current reaches I_b,max at this torque
  kMotorTorque = 1,    // no root up to tau_gen,max(w): the motor's limit
  kZeroSpeed = 2,      // w = 0: no power at any torque; the motor's limit
};

struct CurrentLimit {
  double torque_Nm = 0;
  CurrentLimitBinding binding = CurrentLimitBinding::kMotorTorque;
  int iterations = 0;  // root-finder function evaluations (or stepping steps)
};

// Inverter power at which the charge current equals I_b,max (W).
double charge_power_at_current_limit(const RegenBatteryState& b);

// Bracketed solution to `tol_Nm` (default 1e-9 N*m, well inside the 1e-6
// N*m the issue asks, so the current equation holds to 1e-6 A everywhere).
CurrentLimit current_limit_torque(const Motor& motor, const RegenBatteryState& b, double w_rad_s,
                                  double tol_Nm = 1e-9);

// The thesis's method, kept as the reference it is compared with: guess a
// torque, step the guess up by `step_Nm` until the torque the power balance
// gives at the guess's efficiency is within `tol_Nm` of the guess; the
// result is that computed torque.
CurrentLimit current_limit_torque_stepping(const Motor& motor, const RegenBatteryState& b, double w_rad_s,
                                           double step_Nm = 1.0, double tol_Nm = 1.0);

// tau_lim over the problem's (SOC, speed) grid (row-major, speed fastest)
// and the 1-D curve at the nominal SOC.
struct CurrentLimitTables {
  std::vector<double> torque_Nm;
  std::vector<CurrentLimitBinding> binding;
  std::vector<double> nominal_torque_Nm;  // over speed at problem.soc_nominal
  std::vector<CurrentLimitBinding> nominal_binding;
};
CurrentLimitTables current_limit_tables(const RegenProblem& problem);

}  // namespace cf
