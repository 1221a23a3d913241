// One point of the regen objective (SPEC A.10, thesis eqs 2.13, 2.17, 2.18):
//   J(tau, w, SOC) = P_reg(tau, w, SOC) + alpha,
//   alpha = 0 if admissible, -1e9 otherwise.
//
// Power path: the motor braking with torque tau at speed w delivers
// P_e = tau * w - P_loss,gen(w, tau) (the loss map) to the inverter's DC side; the charge
// current I (> 0 charging, as a magnitude here) flows through the
// connection resistance R_conn into the Rint battery:
//   V_inv = V_oc + I (R_chg + R_conn),  P_e = V_inv * I
//   => I = 2 P_e / (V_oc + sqrt(V_oc^2 + 4 (R_chg + R_conn) P_e))
//   V_b = V_oc + I R_chg              (terminal voltage)
//   P_terminal = V_b I,  P_stored = V_oc I eta_b,
//   P_reg = V_b I eta_b               (thesis eq 2.17, the objective's term).
// P_e < 0 (a loss-mirrored map at tiny torque) discharges through R_dis.
//
// Admissible: tau <= tau_gen,max(w) (+1e-9 N*m); I <= I_chg,max; V_b <= V_max; and
// SOC <= SOC_max,regen unless tau == 0. Not regenerating (tau = 0) is always
// admissible, so every cell's optimum is a real, safe torque: with no
// admissible regen the table says 0, never an inadmissible point.
#pragma once

#include <cmath>
#include <cstdint>

#include "models/battery.hpp"
#include "models/motor.hpp"
#include "plant_rint.h"

namespace cf {

inline constexpr double kRegenPenalty = -1e9;  // alpha of SPEC A.10
// A torque within this of the generating limit counts as on it: the limit is
// interpolated from a table, and a flat stretch must not lose a grid step to
// one ulp of rounding.
inline constexpr double kRegenTorqueTolerance_Nm = 1e-9;

// Which admissibility conditions a point breaks (bit mask).
enum RegenViolation : std::uint8_t {
  kViolTorque = 1,   // above the motor's generating-torque limit
  kViolCurrent = 2,  // charge current above I_chg,max
  kViolVoltage = 4,  // terminal voltage above V_max
  kViolSoc = 8,      // SOC above SOC_max,regen (and tau > 0)
  kViolPower = 16,   // no real solution of the battery equation (P_e too negative)
};

// The battery at one SOC, as the regen objective sees it (all lookups done).
struct RegenBatteryState {
  double soc = 0;          // fraction
  double voc_V = 0;
  double r_chg_ohm = 0;
  double r_dis_ohm = 0;
  double r_conn_ohm = 0;
  double eta_coulomb = 1;
  double current_max_A = 0;  // charge-current limit (magnitude)
  double voltage_max_V = 0;
  bool soc_allows_regen = true;
  // Inverter power at which the current or the voltage limit is reached
  // (closed form): every P_e above it is inadmissible. The production sweep
  // uses it only as a conservative filter; admissibility itself is always
  // decided by evaluate_regen_point.
  double p_elec_limit_W = 0;
};
RegenBatteryState regen_battery_state(const BatteryPack& pack, double soc, double soc_max_regen);

struct RegenPoint {
  double p_elec_W = 0;      // P_e, inverter DC side
  double current_A = 0;     // charge current, > 0 charging
  double terminal_V = 0;
  double p_terminal_W = 0;  // V_b I
  double p_stored_W = 0;    // V_oc I eta_b
  double p_reg_W = 0;       // V_b I eta_b (eq 2.17)
  double objective_W = 0;   // J = P_reg + alpha
  std::uint8_t violations = 0;
};

// The point's objective from the already-looked-up quantities. Both sweep
// paths (reference and production) call exactly this, so they agree bit
// for bit. Inline so that a caller that needs only the objective pays only
// for it.
inline RegenPoint evaluate_regen_point(const RegenBatteryState& b, double tau, double tau_max, double p_e) {
  RegenPoint p;
  p.p_elec_W = p_e;
  const bool charging = p_e >= 0.0;
  const double r_b = charging ? b.r_chg_ohm : b.r_dis_ohm;
  const double r_tot = r_b + b.r_conn_ohm;
  // The Rint kernel (plant_rint.h) at discharge power -P_e, as a charge
  // magnitude; beyond P_max (a strong discharge) the point is inadmissible.
  const double disc = plant_rint_discriminant(b.voc_V, r_tot, -p_e);
  std::uint8_t v = 0;
  if (disc < 0.0) {
    v |= kViolPower;
  } else {
    p.current_A = -plant_rint_current_d(b.voc_V, -p_e, disc);
  }
  p.terminal_V = b.voc_V + p.current_A * r_b;
  p.p_terminal_W = p.terminal_V * p.current_A;
  const double eta = charging ? b.eta_coulomb : 1.0;
  p.p_stored_W = b.voc_V * p.current_A * eta;
  p.p_reg_W = p.p_terminal_W * eta;
  if (tau > tau_max + kRegenTorqueTolerance_Nm) v |= kViolTorque;
  if (p.current_A > b.current_max_A) v |= kViolCurrent;
  // The charge-voltage limit concerns charging: at I <= 0 nothing is pushed in.
  if (p.current_A > 0.0 && p.terminal_V > b.voltage_max_V) v |= kViolVoltage;
  if (!b.soc_allows_regen && tau > 0.0) v |= kViolSoc;
  p.violations = v;
  p.objective_W = p.p_reg_W + (v != 0 ? kRegenPenalty : 0.0);
  return p;
}

// Literal form: every lookup at the point (the reference path of the sweep).
RegenPoint evaluate_regen_point(const Motor& motor, const BatteryPack& pack, double soc,
                                double soc_max_regen, double w_rad_s, double tau_Nm);

}  // namespace cf
