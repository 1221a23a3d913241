// The motor and the battery as the forward simulator uses them (SPEC A.4,
// A.5), over the models (models/motor.hpp, models/battery.hpp): the lookups
// here, the equations in the plant kernels (src/plant/plant_motor.h,
// plant_battery.h, plant_rint.h), shared with calforge-rt.
//
// Motor (loss maps, SPEC B.5), driving: P_dis = tau w + P_loss,drive(w, tau);
// generating: P_reg = tau w - P_loss,gen(w, tau). Battery: the inverter's DC power P_e flows through
// R_conn into the Rint pack, R_b = R_chg when charging (P_e < 0), R_dis
// otherwise; demands beyond P_max are delivered at P_max and flagged.
#pragma once

#include "models/battery.hpp"
#include "models/motor.hpp"
#include "plant_battery.h"
#include "plant_motor.h"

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
  if (!plant_motor_drives(tau_Nm, w_rad_s)) return 0.0;  // no lookup
  return plant_motor_drive_power(tau_Nm, w_rad_s, m.drive_loss_W.clamped_near(w_rad_s, tau_Nm, hint));
}
inline double drive_electrical_power(const Motor& m, double tau_Nm, double w_rad_s) {
  Lut2::Hint hint;
  return drive_electrical_power(m, tau_Nm, w_rad_s, hint);
}

// The largest inverter power (W) the pack gives at this SOC without breaking
// the discharge-current limit or the minimum terminal voltage (the drive
// controller enforces them, SPEC A.5).
double discharge_power_limit_W(const BatteryPack& pack, double soc);
// The same at V_oc (V) and R_dis (ohm) of the caller's (a pack whose
// temperature moves); the limits and R_conn are `pack`'s.
double discharge_power_limit_W(const BatteryPack& pack, double voc_V, double r_dis_ohm);
// A lower bound of discharge_power_limit_W over every SOC (from the lowest
// V_oc and the highest R_dis of the tables): below it no check is needed.
double discharge_power_floor_W(const BatteryPack& pack);

// One step's battery quantities (plant_battery_step): current_A (> 0
// discharging), voc_V, r_ohm (R_b used, without R_conn), terminal_V,
// p_bus_W (delivered), p_terminal_W, p_chemical_W, loss_internal_W,
// loss_connection_W, p_stored_W, soc_end, power_limited.
using BatteryStep = plant_battery_step;

// One step of dt_s (s) at SOC `soc` with inverter DC demand p_bus_W (W, > 0
// discharging). `soc_hint`: the SOC interval of the previous step, where the
// search starts (Axis::locate_near; the result does not depend on it).
inline BatteryStep battery_step(const BatteryPack& pack, double soc, double p_bus_W, double dt_s,
                                std::size_t& soc_hint) {
  // The pack's tables share one SOC axis (make_battery_pack): locate once and
  // interpolate each with Lut1::clamped's formula (identical results).
  const Axis::Cell c = pack.voc_V.axis().locate_near(soc, soc_hint);
  const std::vector<double>& r = p_bus_W < 0.0 ? pack.r_chg_ohm.values() : pack.r_dis_ohm.values();
  const std::size_t next = r.size() > 1 ? 1 : 0;
  return plant_battery_step_at(plant_curve_value(pack.voc_V.values().data(), next, c),
                               plant_curve_value(r.data(), next, c), pack.connection_resistance_ohm,
                               pack.coulombic_eff, pack.capacity_Ah, soc, p_bus_W, dt_s);
}
inline BatteryStep battery_step(const BatteryPack& pack, double soc, double p_bus_W, double dt_s) {
  std::size_t hint = 0;
  return battery_step(pack, soc, p_bus_W, dt_s, hint);
}

}  // namespace cf
