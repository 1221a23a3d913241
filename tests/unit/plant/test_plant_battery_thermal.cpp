// The pack's lumped thermal step (src/plant/plant_battery_thermal.h)
// against closed forms: adiabatic heating is linear in time, cooling without
// heat is the exponential decay to ambient whatever the step, the pack
// settles at T_a + Q / G, the heat that leaves equals a fine quadrature of
// G (T(t) - T_a) over the exact trajectory, and the fan switches at its
// threshold.
#include "plant_battery_thermal.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

plant_pack_thermal pack(double g_off, double g_on) {
  plant_pack_thermal p;
  p.heat_capacity_J_per_K = 288.8e3;  // the Li7 96s10p pack: 363 kg x 795 J/(kg K)
  p.conductance_fan_off_W_per_K = g_off;
  p.conductance_fan_on_W_per_K = g_on;
  p.fan_on_C = 35.0;
  p.ambient_C = 20.0;
  return p;
}

TEST(PlantBatteryThermal, AdiabaticHeatingIsLinearInTime) {
  const plant_pack_thermal p = pack(0.0, 0.0);
  double t = 20.0, stored = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const plant_pack_thermal_step s = plant_pack_thermal_step_at(&p, t, 500.0, 0.1);
    EXPECT_EQ(s.heat_out_J, 0.0);
    stored += s.heat_stored_J;
    t = s.temperature_end_C;
  }
  EXPECT_NEAR(t, 20.0 + 500.0 * 1000.0 / p.heat_capacity_J_per_K, 1e-10);
  EXPECT_NEAR(stored, 500.0 * 1000.0, 1e-6);
}

TEST(PlantBatteryThermal, CoolingIsTheExponentialDecayWhateverTheStep) {
  const plant_pack_thermal p = pack(40.0, 40.0);
  for (double dt : {0.01, 1.0, 100.0}) {
    SCOPED_TRACE(dt);
    double t = 30.0;
    const int n = static_cast<int>(std::lround(3600.0 / dt));
    for (int k = 0; k < n; ++k) t = plant_pack_thermal_step_at(&p, t, 0.0, dt).temperature_end_C;
    const double exact = 20.0 + 10.0 * std::exp(-40.0 * 3600.0 / p.heat_capacity_J_per_K);
    EXPECT_NEAR(t, exact, 1e-10);  // the step is the exact solution: no dt error at constant Q
  }
}

TEST(PlantBatteryThermal, SettlesAtAmbientPlusHeatOverConductance) {
  const plant_pack_thermal p = pack(40.0, 40.0);
  double t = 20.0;
  for (int k = 0; k < 2000; ++k) t = plant_pack_thermal_step_at(&p, t, 200.0, 3600.0).temperature_end_C;
  EXPECT_NEAR(t, 20.0 + 200.0 / 40.0, 1e-9);
}

TEST(PlantBatteryThermal, HeatOutIsTheIntegralOfTheConductanceFlow) {
  // Midpoint quadrature of G (T(t) - T_a) over the exact trajectory T(t) =
  // T_inf + (T0 - T_inf) exp(-G t / C): an independent path to heat_out.
  const plant_pack_thermal p = pack(55.0, 55.0);
  const double t0 = 28.0, q = 900.0, dt = 400.0, g = 55.0, c = p.heat_capacity_J_per_K;
  const plant_pack_thermal_step s = plant_pack_thermal_step_at(&p, t0, q, dt);
  const double t_inf = p.ambient_C + q / g;
  const int n = 200000;
  double out = 0.0;
  for (int k = 0; k < n; ++k) {
    const double tm = (k + 0.5) * dt / n;
    out += g * (t_inf + (t0 - t_inf) * std::exp(-g * tm / c) - p.ambient_C) * (dt / n);
  }
  EXPECT_NEAR(s.heat_out_J, out, 1e-6 * std::fabs(out));
  EXPECT_NEAR(s.temperature_end_C, t_inf + (t0 - t_inf) * std::exp(-g * dt / c), 1e-12);
  EXPECT_NEAR(q * dt, s.heat_stored_J + s.heat_out_J, 1e-9 * q * dt);
}

TEST(PlantBatteryThermal, FanRunsAtAndAboveItsThreshold) {
  const plant_pack_thermal p = pack(10.0, 400.0);
  EXPECT_EQ(plant_pack_thermal_step_at(&p, 34.999, 0.0, 1.0).fan_on, 0);
  EXPECT_EQ(plant_pack_thermal_step_at(&p, 35.0, 0.0, 1.0).fan_on, 1);
  const plant_pack_thermal_step off = plant_pack_thermal_step_at(&p, 34.999, 0.0, 1.0);
  const plant_pack_thermal_step on = plant_pack_thermal_step_at(&p, 35.0, 0.0, 1.0);
  // Without heat, what leaves is C (T - T_a)(1 - exp(-G dt / C)), with the G of the fan state.
  const double c = p.heat_capacity_J_per_K;
  EXPECT_NEAR(off.heat_out_J, c * 14.999 * -std::expm1(-10.0 / c), 1e-9);
  EXPECT_NEAR(on.heat_out_J, c * 15.0 * -std::expm1(-400.0 / c), 1e-9);
}

}  // namespace
