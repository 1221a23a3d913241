// Regen tables over battery temperature (issue 21 items 1 and 5): the 3-D
// set's plane at each temperature is the 2-D build at that temperature bit
// for bit; one temperature is today's 2-D set; a cold pack's charge-current
// limit lies at or below the warm one wherever its charge resistance is
// higher; the temperatures are checked; the plane between two breakpoints
// is the linear blend.
#include "regen/regen_temperature.hpp"

#include <gtest/gtest.h>

#include "components/battery_cells.hpp"
#include "regen/current_limit.hpp"
#include "pipeline/regen_build.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

// ev_thesis on a coarse grid (fast), the grid method, at `temps`.
EvModel coarse(const std::vector<double>& temps) {
  EvModel m = load_ev_config(test::calib_dir() / "ev_thesis.toml");
  m.config.regen.soc_step_pct = 10;
  m.config.regen.speed_step_rpm = 500;
  m.config.regen.torque_step_Nm = 1;
  m.config.regen.temperature_C = temps;
  return m;
}

RegenBuild build(const EvModel& m) {
  RegenBuildOptions o;
  o.method = "grid";
  o.threads = 2;
  return build_regen(m, o);
}

// The same model with the battery at temperature t (its pack from the cell data).
EvModel at_temperature(double t) {
  EvModel m = coarse({t});
  m.config.battery.temperature_C = t;
  m.pack = make_battery_pack(load_cell_table(m.config.battery.cells), m.config.battery, "t");
  return m;
}

TEST(RegenTemperature, EachPlaneOfThe3dSetIsThe2dBuildAtThatTemperatureBitForBit) {
  const RegenBuild b3 = build(coarse({0.0, 25.0, 41.0}));
  EXPECT_EQ(table_set_temperatures(b3.tables), (std::vector<double>{0.0, 25.0, 41.0}));
  const Table& tau3 = b3.tables.table("regen_torque_opt_Nm");
  ASSERT_EQ(tau3.axes.size(), 3u);
  EXPECT_EQ(tau3.axes[0].name, kBatteryTemperatureAxis);
  EXPECT_NO_THROW(b3.tables.validate());
  for (double t : {0.0, 25.0, 41.0}) {
    SCOPED_TRACE(t);
    const RegenBuild b2 = build(at_temperature(t));
    const TableSet plane = regen_tables_at_temperature(b3.tables, t, "t");
    for (const Table& t2 : b2.tables.tables) {
      const Table* p = plane.find(t2.name);
      ASSERT_NE(p, nullptr) << t2.name;
      EXPECT_EQ(p->values, t2.values) << t2.name;  // bit for bit
      ASSERT_EQ(p->axes.size(), t2.axes.size()) << t2.name;
    }
  }
  // Between two breakpoints the plane is the linear blend of its neighbours.
  const TableSet mid = regen_tables_at_temperature(b3.tables, 12.5, "t");
  const TableSet at0 = regen_tables_at_temperature(b3.tables, 0.0, "t");
  const TableSet at25 = regen_tables_at_temperature(b3.tables, 25.0, "t");
  const Table& lo = at0.table("regen_torque_opt_Nm");
  const Table& hi = at25.table("regen_torque_opt_Nm");
  const Table& m = mid.table("regen_torque_opt_Nm");
  for (std::size_t k = 0; k < m.values.size(); ++k)
    CF_EXPECT_CLOSE(m.values[k], 0.5 * lo.values[k] + 0.5 * hi.values[k], 1e-12);
  EXPECT_THROW(regen_tables_at_temperature(b3.tables, 45.0, "t"), UserError);  // no silent clamp
}

TEST(RegenTemperature, OneTemperatureIsTodaysTwoDimensionalSet) {
  const RegenBuild a = build(coarse({25.0}));
  EvModel m = coarse({});
  m.config.regen.temperature_C = {25.0};
  EXPECT_TRUE(table_set_temperatures(a.tables).empty());
  EXPECT_EQ(a.tables.table("regen_torque_opt_Nm").axes.size(), 2u);
  EXPECT_EQ(a.planes.size(), 1u);
  EXPECT_EQ(a.tables.content_sha256(), build(m).tables.content_sha256());
}

// The charge-current limit over temperature, as the physics has it (the
// issue expected a cold limit at or below the warm one wherever R_chg is
// higher cold; the model says the opposite, and why). The limit is the
// torque whose charge current is I_b,max: the inverter then takes
// P = I_max (V_oc + I_max R_chg + I_max R_conn), MORE power where the cold
// cells' resistance (and so the terminal voltage at that current) is higher.
// So wherever the cold pack's power at the current limit is above the warm
// one's and both planes are bound by the current, the cold limit torque is
// at or above the warm one. The shipped Li7 data at 0 C against 25 C has an
// R_chg 1.7-3.6 x higher and a V_oc 0-10 % higher, so that holds at every
// SOC that regenerates. A cold pack takes less charge only through a
// voltage limit, or a charge-current limit that falls with temperature;
// this data has no such limit.
TEST(RegenTemperature, ChargeCurrentLimitFollowsThePowerAtTheCurrentLimit) {
  const RegenBuild b = build(coarse({0.0, 25.0}));
  const Table& lim = b.tables.table("current_limit_torque_Nm");
  const Table& code = b.tables.table("current_limit_binding");
  ASSERT_EQ(lim.axes.size(), 3u);
  const auto& soc = lim.axes[1].breakpoints;
  const std::size_t ns = soc.size(), nw = lim.axes[2].breakpoints.size();
  const RegenProblem& cold = b.planes[0].problem;
  const RegenProblem& warm = b.planes[1].problem;
  int compared = 0, higher = 0;
  for (std::size_t i = 0; i < ns; ++i) {
    const double s = soc[i] / 100.0;
    const RegenBatteryState c = regen_battery_state(cold.pack, s, cold.soc_max_regen);
    const RegenBatteryState w = regen_battery_state(warm.pack, s, warm.soc_max_regen);
    if (!(charge_power_at_current_limit(c) > charge_power_at_current_limit(w))) continue;
    for (std::size_t j = 0; j < nw; ++j) {
      if (code.at(0, i, j) != 0 || code.at(1, i, j) != 0) continue;  // both: the charge current binds
      EXPECT_GE(lim.at(0, i, j), lim.at(1, i, j) - 1e-9) << "SOC " << soc[i] << " %, speed #" << j;
      ++compared;
      higher += lim.at(0, i, j) > lim.at(1, i, j) + 1e-6;
    }
  }
  EXPECT_GT(compared, 0);
  EXPECT_GT(higher, 0);
}

TEST(RegenTemperature, TemperaturesAreChecked) {
  const std::vector<double> data = {0.0, 25.0, 41.0};
  RegenGridParams p;
  EXPECT_EQ(regen_temperatures(p, data, 25.0, "c"), data);  // absent: the data's
  p.temperature_C = {10.0};
  EXPECT_THROW(regen_temperatures(p, data, 25.0, "c"), UserError);  // one value must be the battery's
  p.temperature_C = {0.0, 20.0};
  EXPECT_THROW(regen_temperatures(p, data, 25.0, "c"), UserError);  // battery outside: would clamp
  p.temperature_C = {-10.0, 25.0};
  EXPECT_THROW(regen_temperatures(p, data, 25.0, "c"), UserError);  // outside the cell data
  p.temperature_C = {0.0, 25.0, 41.0};
  EXPECT_EQ(regen_temperatures(p, data, 25.0, "c"), data);
}

}  // namespace
}  // namespace cf
