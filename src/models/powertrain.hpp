// The motor and the battery as the forward simulator uses them (SPEC A.4,
// A.5): pure functions over the existing models (models/motor.hpp,
// models/battery.hpp).
//
// Motor, driving: tau = min(tau_cmd, tau_max(w), battery limit);
//   P_dis = tau w / eta_drive(w, tau)         (thesis eq 3.11)
// Motor, generating: P_reg = tau w eta_gen(w, tau)   (thesis eq 3.10)
// Battery: the inverter's DC power P_e flows through the connection
// resistance R_conn into the Rint pack (as in the regen objective, SPEC A.10):
//   I = rint_solve(V_oc, R_b + R_conn, P_e),  V_b = V_oc - I R_b,
//   dSOC/dt = -I eta_b / (3600 Q)   (eta_b on charge only, SPEC A.5)
// with R_b = R_chg when charging (P_e < 0), R_dis otherwise. Demands beyond
// P_max = V_oc^2 / 4(R_b + R_conn) are delivered at P_max and flagged.
#pragma once

#include "models/battery.hpp"
#include "models/motor.hpp"

namespace cf {

// Motoring torque limit at speed w (rad/s), >= 0 (clamped at the map's edges).
// `hint`: the map interval of a previous call, where the search starts
// (Axis::locate_near); the result does not depend on it.
inline double drive_torque_max(const Motor& m, double w_rad_s, std::size_t& hint) {
  return m.drive_torque_max_Nm.clamped_near(w_rad_s, hint);
}
inline double drive_torque_max(const Motor& m, double w_rad_s) {
  std::size_t hint = 0;
  return drive_torque_max(m, w_rad_s, hint);
}

// Electrical power into the inverter (W, >= 0) while driving with torque tau
// (N*m, >= 0) at speed w (rad/s); `hint` as for drive_torque_max.
inline double drive_electrical_power(const Motor& m, double tau_Nm, double w_rad_s, Lut2::Hint& hint) {
  if (tau_Nm <= 0.0 || w_rad_s <= 0.0) return 0.0;
  return tau_Nm * w_rad_s / m.drive_efficiency.clamped_near(w_rad_s, tau_Nm, hint);
}
inline double drive_electrical_power(const Motor& m, double tau_Nm, double w_rad_s) {
  Lut2::Hint hint;
  return drive_electrical_power(m, tau_Nm, w_rad_s, hint);
}

// The largest inverter power (W) the pack gives at this SOC without breaking
// the discharge-current limit or the minimum terminal voltage (the drive
// controller enforces them, SPEC A.5).
double discharge_power_limit_W(const BatteryPack& pack, double soc);
// A lower bound of discharge_power_limit_W over every SOC (from the lowest
// V_oc and the highest R_dis of the tables): below it no check is needed.
double discharge_power_floor_W(const BatteryPack& pack);

struct BatteryStep {
  double current_A = 0;     // > 0 discharging
  double voc_V = 0;
  double r_ohm = 0;         // R_b used (R_chg or R_dis), without R_conn
  double terminal_V = 0;    // V_b = V_oc - I R_b
  double p_bus_W = 0;       // delivered at the inverter's DC side (= demand unless limited)
  double p_terminal_W = 0;  // V_b I
  double p_chemical_W = 0;  // V_oc I: power drawn from the cell's EMF
  double loss_internal_W = 0;    // I^2 R_b
  double loss_connection_W = 0;  // I^2 R_conn
  double p_stored_W = 0;    // -V_oc I eta (charge) or -V_oc I (discharge): change of stored energy
  double soc_end = 0;
  bool power_limited = false;
};

// One step of dt_s (s) at SOC `soc` with inverter DC demand p_bus_W (W, > 0
// discharging). `soc_hint`: the SOC interval of the previous step, where the
// search starts (Axis::locate_near; the result does not depend on it).
inline BatteryStep battery_step(const BatteryPack& pack, double soc, double p_bus_W, double dt_s,
                                std::size_t& soc_hint) {
  BatteryStep b;
  // The pack's tables share one SOC axis (make_battery_pack): locate once and
  // interpolate each with Lut1::clamped's formula (identical results).
  const Axis::Cell c = pack.voc_V.axis().locate_near(soc, soc_hint);
  const std::vector<double>& voc = pack.voc_V.values();
  const std::vector<double>& r = p_bus_W < 0.0 ? pack.r_chg_ohm.values() : pack.r_dis_ohm.values();
  const std::size_t i1 = voc.size() > 1 ? c.i + 1 : c.i;
  b.voc_V = (1.0 - c.t) * voc[c.i] + c.t * voc[i1];
  b.r_ohm = (1.0 - c.t) * r[c.i] + c.t * r[i1];
  const RintSolution s = rint_solve(b.voc_V, b.r_ohm + pack.connection_resistance_ohm, p_bus_W);
  b.current_A = s.current_A;
  b.power_limited = s.power_limited;
  b.p_bus_W = s.power_W;
  b.terminal_V = b.voc_V - s.current_A * b.r_ohm;
  b.p_terminal_W = b.terminal_V * s.current_A;
  b.p_chemical_W = b.voc_V * s.current_A;
  b.loss_internal_W = s.current_A * s.current_A * b.r_ohm;
  b.loss_connection_W = s.current_A * s.current_A * pack.connection_resistance_ohm;
  const double eta = s.current_A < 0.0 ? pack.coulombic_eff : 1.0;
  b.p_stored_W = -b.p_chemical_W * eta;
  // dt / 3600 Q is loop-invariant: written so that the compiler hoists it.
  b.soc_end = soc - s.current_A * eta * (dt_s / (3600.0 * pack.capacity_Ah));
  return b;
}
inline BatteryStep battery_step(const BatteryPack& pack, double soc, double p_bus_W, double dt_s) {
  std::size_t hint = 0;
  return battery_step(pack, soc, p_bus_W, dt_s, hint);
}

}  // namespace cf
