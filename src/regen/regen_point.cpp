#include "regen/regen_point.hpp"

#include <algorithm>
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
  // Charge current allowed by both limits, then the inverter power that
  // drives it: P_e = V_oc I + (R_chg + R_conn) I^2.
  const double i_volt = (b.voltage_max_V - b.voc_V) / b.r_chg_ohm;
  const double i_lim = std::max(0.0, std::min(b.current_max_A, i_volt));
  b.p_elec_limit_W = b.voc_V * i_lim + (b.r_chg_ohm + b.r_conn_ohm) * i_lim * i_lim;
  return b;
}

RegenPoint evaluate_regen_point(const Motor& motor, const BatteryPack& pack, double soc,
                                double soc_max_regen, double w, double tau) {
  const RegenBatteryState b = regen_battery_state(pack, soc, soc_max_regen);
  return evaluate_regen_point(b, tau, gen_torque_max(motor, w), gen_electrical_power(motor, tau, w));
}

}  // namespace cf
