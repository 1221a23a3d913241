// The thesis car's pack as [battery] gives it (calib/ev_thesis.toml): Li7
// cells 96s10p at 25 C, for the battery model tests.
#pragma once

#include "models/battery.hpp"
#include "support/test_support.hpp"

namespace cf::test {

inline BatteryParams thesis_pack_params() {
  BatteryParams p;
  p.cells = calib_dir() / "components/battery_li7_saft6ah.toml";
  p.cells_series = 96;
  p.cells_parallel = 10;
  p.temperature_C = 25;
  p.charge_current_max_A = 150;
  p.discharge_current_max_A = 400;
  p.cell_voltage_max_V = 3.9;
  p.cell_voltage_min_V = 2.0;
  p.connection_resistance_ohm = 0.02;
  return p;
}

}  // namespace cf::test
