// The pack's thermal model from the Li7 data (models/battery_thermal.hpp):
// heat capacity and conductances from the module data by hand, the error
// without [thermal], and the pack at a temperature between the data's
// columns equal to make_battery_pack there.
#include "models/battery_thermal.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.hpp"
#include "unit/models/thesis_pack.hpp"

namespace cf {
namespace {

const std::filesystem::path kLi7 = test::calib_dir() / "components" / "battery_li7_saft6ah.toml";

TEST(BatteryThermal, HeatCapacityAndConductancesFromTheModuleData) {
  const CellTableData cells = load_cell_table(kLi7);
  ASSERT_TRUE(cells.thermal.has_value());
  BatteryThermalParams th;
  th.ambient_C = 10.0;
  const PackThermal p = make_pack_thermal(cells, test::thesis_pack_params(), th, "t");
  // 960 cells = 320 modules of 3 (1.13472 kg, 795 J/(kg K), 0.032 m^2).
  EXPECT_DOUBLE_EQ(p.modules, 320.0);
  CF_EXPECT_CLOSE_REL(p.kernel.heat_capacity_J_per_K, 320.0 * 1.13472 * 795.0, 1e-14);
  const double wall = 0.001 / 15.0, area = 320.0 * 0.032;
  CF_EXPECT_CLOSE_REL(p.kernel.conductance_fan_off_W_per_K, area / (1.0 / 4.0 + wall), 1e-14);
  const double u = 0.005833333 / (1.2 * 0.0011);  // 4.42 m/s through the module's flow area
  CF_EXPECT_CLOSE_REL(p.air_speed_mps, u, 1e-14);
  const double h = 30.0 * std::pow(u / 5.0, 0.8);
  const double ua = area / (1.0 / h + wall), air = 2.0 * 320.0 * 0.005833333 * 1006.0;
  CF_EXPECT_CLOSE_REL(p.kernel.conductance_fan_on_W_per_K, 1.0 / (1.0 / ua + 1.0 / air), 1e-14);
  EXPECT_EQ(p.kernel.fan_on_C, 35.0);
  EXPECT_EQ(p.kernel.ambient_C, 10.0);
  th.forced_convection_W_per_m2K = 50.0;
  EXPECT_NEAR(make_pack_thermal(cells, test::thesis_pack_params(), th, "t").h_forced_W_per_m2K, 50.0, 0.0);
}

TEST(BatteryThermal, CellDataWithoutThermalIsAnError) {
  CellTableData cells = load_cell_table(kLi7);
  cells.thermal.reset();
  try {
    make_pack_thermal(cells, test::thesis_pack_params(), {}, "cfg.toml: battery.thermal");
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("has no [thermal]"), std::string::npos) << e.what();
  }
}

TEST(BatteryThermal, BadThermalDataIsReportedWithItsKey) {
  const test::TempDir dir;
  std::string text = test::read_text(kLi7);
  const std::string key = "module_cp_J_per_kgK = 795.0";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "module_cp_J_per_kgK = -1.0");
  const auto bad = dir / "li7_bad.toml";
  test::write_text(bad, text);
  try {
    load_cell_table(bad);
    FAIL() << "no error";
  } catch (const UserError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("thermal.module_cp_J_per_kgK = -1: must be > 0"), std::string::npos) << w;
    EXPECT_NE(w.find("li7_bad.toml:"), std::string::npos) << w;
  }
}

TEST(BatteryThermal, PackBetweenTheColumnsIsThePackAtThatTemperature) {
  const CellTableData cells = load_cell_table(kLi7);
  const BatteryPackOverTemperature cols = make_battery_packs(cells, test::thesis_pack_params());
  ASSERT_EQ(cols.temperature_C, (std::vector<double>{0.0, 25.0, 41.0}));
  for (double t : {0.0, 7.5, 25.0, 33.0, 41.0}) {
    BatteryParams b = test::thesis_pack_params();
    b.temperature_C = t;
    const BatteryPack ref = make_battery_pack(cells, b);
    for (double soc : {0.0, 0.05, 0.3, 0.7, 0.95, 1.0}) {
      const PackState s = pack_state(cols, t, soc);
      SCOPED_TRACE(std::to_string(t) + " C, SOC " + std::to_string(soc));
      CF_EXPECT_CLOSE_REL(s.voc_V, ref.voc_V.clamped(soc), 1e-14);
      CF_EXPECT_CLOSE_REL(s.r_dis_ohm, ref.r_dis_ohm.clamped(soc), 1e-13);
      CF_EXPECT_CLOSE_REL(s.r_chg_ohm, ref.r_chg_ohm.clamped(soc), 1e-13);
      CF_EXPECT_CLOSE_REL(s.capacity_Ah, ref.capacity_Ah, 1e-14);
      CF_EXPECT_CLOSE_REL(s.coulombic_eff, ref.coulombic_eff, 1e-14);
      EXPECT_FALSE(s.outside_data);
    }
  }
  // Outside the data: held at the end column, and said so.
  const PackState hot = pack_state(cols, 45.0, 0.5);
  EXPECT_TRUE(hot.outside_data);
  EXPECT_EQ(hot.voc_V, pack_state(cols, 41.0, 0.5).voc_V);
}

}  // namespace
}  // namespace cf
