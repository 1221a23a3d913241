// The scooter's battery (SPEC B.1, B.5; paper eqs 11-12): Rint with V_oc = 53 V
// and R = 0.12 ohm by default, or V_oc(SOC) = N_s x a LiFePO4 cell curve;
// capacity Q (Ah); dSOC/dt = -I / (3600 Q). Charge and discharge current
// limits and an SOC range from the config; the power limits below keep every
// step inside all of them, so the battery never leaves [soc_min, soc_max] and
// never exceeds a current limit.
//
// Signs: I > 0 and P > 0 discharge. SOC is a fraction.
#pragma once

#include <filesystem>
#include <string>

#include "components/ocv_curve.hpp"
#include "core/config.hpp"
#include "core/lut.hpp"
#include "models/battery.hpp"
#include "plant_scooter_bus.h"

namespace cf {

// [battery] of a scooter config.
struct ScooterBatteryParams {
  std::string voc_model = "constant";  // "constant" (voc_V) or "curve" (N_s x ocv_curve)
  double voc_V = 0;                    // constant V_oc (paper 53 V)
  std::filesystem::path ocv_curve;     // cell OCV component (used when voc_model = "curve")
  int cells_series = 16;               // N_s for the curve
  double resistance_ohm = 0;           // R_b (paper 0.12 ohm), charge and discharge
  double capacity_Ah = 0;              // Q_b (paper 31.5 Ah)
  double charge_current_max_A = 0;     // SPEC B.5 default 60 A
  double discharge_current_max_A = 0;  // SPEC B.5 default 150 A
  double soc_min = 0;                  // fraction; the battery is never discharged below it
  double soc_max = 1;                  // fraction; never charged above it
};
const config::Schema<ScooterBatteryParams>& scooter_battery_schema();

struct ScooterBattery {
  Lut1 voc_V;  // over SOC fraction; one breakpoint when constant
  bool voc_constant = true;
  double voc_const_V = 0;
  double r_ohm = 0;
  double capacity_As = 0;  // coulombs: 3600 Q
  double charge_current_max_A = 0;
  double discharge_current_max_A = 0;
  double soc_min = 0, soc_max = 1;

  double voc(double soc) const { return voc_constant ? voc_const_V : voc_V.clamped(soc); }
};

// The battery as the plant kernels take it (plant/plant_scooter_bus.h).
inline plant_scooter_battery battery_kernel(const ScooterBattery& b) {
  return plant_scooter_battery{b.r_ohm, b.capacity_As, b.charge_current_max_A, b.discharge_current_max_A, b.soc_min,
                               b.soc_max};
}

// `curve` is used only when p.voc_model == "curve". Throws UserError (where =
// `where`) if soc_min >= soc_max.
ScooterBattery make_scooter_battery(const ScooterBatteryParams& p, const OcvCurveData* curve,
                                    const std::string& where);

// Largest discharge power at the terminals (W, >= 0) over a step of dt (s)
// from `soc`: the current is limited by discharge_current_max, by the charge
// left above soc_min, and by the Rint maximum power voc^2 / 4R.
double battery_discharge_power_max_W(const ScooterBattery& b, double soc, double dt_s);
// Largest charge power into the terminals (W, >= 0, a magnitude): limited by
// charge_current_max and by the room left below soc_max. P = voc I + R I^2.
double battery_charge_power_max_W(const ScooterBattery& b, double soc, double dt_s);

// Chemical energy (J) released going from soc_a down to soc_b: 3600 Q x the
// integral of V_oc over SOC, exact for the piecewise-linear curve. Negative
// when soc_b > soc_a (energy stored).
double battery_energy_between_J(const ScooterBattery& b, double soc_a, double soc_b);

}  // namespace cf
