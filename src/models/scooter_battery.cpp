#include "models/scooter_battery.hpp"

#include <algorithm>
#include <cmath>

#include "core/format.hpp"

namespace cf {

const config::Schema<ScooterBatteryParams>& scooter_battery_schema() {
  static const config::Schema<ScooterBatteryParams> s = [] {
    config::Schema<ScooterBatteryParams> d;
    d.text("voc_model", &ScooterBatteryParams::voc_model,
           {.default_value = "constant", .choices = {"constant", "curve"},
            .doc = "constant V_oc, or cells_series x the ocv_curve cell curve"})
        .real("voc_V", &ScooterBatteryParams::voc_V,
              {.min = 0.0, .max = 1000.0, .min_exclusive = true, .doc = "constant open-circuit voltage, V"})
        .path("ocv_curve", &ScooterBatteryParams::ocv_curve,
              {.default_value = "components/battery_lfp_ocv_apr18650m1b.toml",
               .doc = "cell OCV curve component (voc_model = \"curve\")"})
        .integer("cells_series", &ScooterBatteryParams::cells_series,
                 {.default_value = 16, .min = 1, .max = 1000, .doc = "cells in series for the OCV curve"})
        .real("resistance_ohm", &ScooterBatteryParams::resistance_ohm,
              {.min = 0.0, .max = 10.0, .min_exclusive = true, .doc = "internal resistance R_b, ohm"})
        .real("capacity_Ah", &ScooterBatteryParams::capacity_Ah,
              {.min = 0.0, .max = 10000.0, .min_exclusive = true, .doc = "capacity Q_b, Ah"})
        .real("charge_current_max_A", &ScooterBatteryParams::charge_current_max_A,
              {.min = 0.0, .max = 10000.0, .min_exclusive = true, .doc = "charge-current limit, A"})
        .real("discharge_current_max_A", &ScooterBatteryParams::discharge_current_max_A,
              {.min = 0.0, .max = 10000.0, .min_exclusive = true, .doc = "discharge-current limit, A"})
        .real("soc_min_pct", &ScooterBatteryParams::soc_min,
              {.scale = config::kPctToFraction, .default_value = 0.0, .min = 0.0, .max = 100.0,
               .doc = "never discharged below, %"})
        .real("soc_max_pct", &ScooterBatteryParams::soc_max,
              {.scale = config::kPctToFraction, .default_value = 100.0, .min = 0.0, .max = 100.0,
               .doc = "never charged above, %"});
    return d;
  }();
  return s;
}

ScooterBattery make_scooter_battery(const ScooterBatteryParams& p, const OcvCurveData* curve,
                                    const std::string& where) {
  if (!(p.soc_max > p.soc_min))
    throw UserError(where, "battery.soc_max_pct = " + num(p.soc_max * 100) +
                               ": must be greater than battery.soc_min_pct = " + num(p.soc_min * 100));
  ScooterBattery b;
  b.r_ohm = p.resistance_ohm;
  b.capacity_As = 3600.0 * p.capacity_Ah;
  b.charge_current_max_A = p.charge_current_max_A;
  b.discharge_current_max_A = p.discharge_current_max_A;
  b.soc_min = p.soc_min;
  b.soc_max = p.soc_max;
  if (p.voc_model == "curve") {
    if (curve == nullptr) throw std::logic_error("make_scooter_battery: voc_model = curve without a curve");
    std::vector<double> v;
    for (double c : curve->ocv_cell_V) v.push_back(c * p.cells_series);
    const std::string w = curve->file.generic_string();
    b.voc_V = Lut1(Axis(curve->soc, w + ": resampled.soc"), v, w + ": pack OCV");
    b.voc_constant = false;
  } else {
    b.voc_const_V = p.voc_V;
    b.voc_V = Lut1(Axis({0.0}, "soc"), {p.voc_V}, "constant V_oc");
    b.voc_constant = true;
  }
  return b;
}

double battery_discharge_power_max_W(const ScooterBattery& b, double soc, double dt) {
  const plant_scooter_battery k = battery_kernel(b);
  return plant_scooter_limits(&k, soc, b.voc(soc), b.capacity_As / dt, 0.5 / b.r_ohm).discharge_W;
}

double battery_charge_power_max_W(const ScooterBattery& b, double soc, double dt) {
  const plant_scooter_battery k = battery_kernel(b);
  return plant_scooter_limits(&k, soc, b.voc(soc), b.capacity_As / dt, 0.5 / b.r_ohm).charge_W;
}

double battery_energy_between_J(const ScooterBattery& b, double soc_a, double soc_b) {
  // Constant V_oc: voc_V is the one-point curve of voc_const_V.
  const auto& x = b.voc_V.axis().values();
  return plant_scooter_energy_between_J(b.capacity_As, x.data(), b.voc_V.values().data(), x.size(), soc_a, soc_b);
}

}  // namespace cf
