#include "regen/regen_point.hpp"

#include <cmath>

namespace cf {

RegenBatteryState regen_battery_state(const BatteryPack& pack, double soc, double soc_max_regen) {
  RegenBatteryState b;
  b.soc = soc;
  b.voc_V = pack.voc_V.clamped(soc);
  b.r_chg_ohm = pack.r_chg_ohm.clamped(soc);
  b.r_dis_ohm = pack.r_dis_ohm.clamped(soc);
  b.r_conn_ohm = pack.connection_resistance_ohm;
  b.eta_coulomb = pack.coulombic_eff;
  b.current_max_A = pack.charge_current_max_A;
  b.voltage_max_V = pack.voltage_max_V;
  b.soc_allows_regen = soc <= soc_max_regen;
  return b;
}

RegenPoint evaluate_regen_point(const RegenBatteryState& b, double tau, double tau_max, double p_e) {
  RegenPoint p;
  p.p_elec_W = p_e;
  const bool charging = p_e >= 0.0;
  const double r_b = charging ? b.r_chg_ohm : b.r_dis_ohm;
  const double r_tot = r_b + b.r_conn_ohm;
  const double disc = b.voc_V * b.voc_V + 4.0 * r_tot * p_e;
  std::uint8_t v = 0;
  if (disc < 0.0) {
    v |= kViolPower;
  } else {
    p.current_A = 2.0 * p_e / (b.voc_V + std::sqrt(disc));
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

RegenPoint evaluate_regen_point(const Motor& motor, const BatteryPack& pack, double soc,
                                double soc_max_regen, double w, double tau) {
  const RegenBatteryState b = regen_battery_state(pack, soc, soc_max_regen);
  return evaluate_regen_point(b, tau, gen_torque_max(motor, w), gen_electrical_power(motor, tau, w));
}

}  // namespace cf
