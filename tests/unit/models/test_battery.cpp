// Rint pack: closed-form currents, P_max handling, pack scaling of the Saft
// cell data.
#include "models/battery.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.hpp"
#include "unit/models/thesis_pack.hpp"

namespace cf {
namespace {

using test::thesis_pack_params;

TEST(Rint, ConstantPowerHasTheClosedFormCurrent) {
  // voc = 350 V, r = 0.1 ohm, P = 30 kW: I = (350 - sqrt(350^2 - 4*0.1*30000)) / 0.2
  const double voc = 350, r = 0.1, p = 30000;
  const double expected = (voc - std::sqrt(voc * voc - 4 * r * p)) / (2 * r);
  RintSolution s = rint_solve(voc, r, p);
  CF_EXPECT_CLOSE_REL(s.current_A, expected, 1e-13);
  CF_EXPECT_CLOSE_REL(s.terminal_V * s.current_A, p, 1e-12);  // delivers exactly P
  EXPECT_FALSE(s.power_limited);
  // Charging: I < 0 and V_b > voc.
  RintSolution c = rint_solve(voc, r, -20000);
  EXPECT_LT(c.current_A, 0);
  EXPECT_GT(c.terminal_V, voc);
  CF_EXPECT_CLOSE_REL(c.terminal_V * c.current_A, -20000, 1e-12);
  // Zero power: zero current, open-circuit voltage.
  EXPECT_EQ(rint_solve(voc, r, 0).current_A, 0.0);
}

TEST(Rint, PowerBeyondPmaxIsDeliveredAtPmaxAndFlagged) {
  const double voc = 53, r = 0.12;  // the scooter pack: P_max = 5852 W
  RintSolution s = rint_solve(voc, r, 8000);
  EXPECT_TRUE(s.power_limited);
  CF_EXPECT_CLOSE_REL(s.power_W, voc * voc / (4 * r), 1e-14);
  CF_EXPECT_CLOSE_REL(s.current_A, voc / (2 * r), 1e-14);
  EXPECT_TRUE(std::isfinite(s.terminal_V));
  CF_EXPECT_CLOSE_REL(s.terminal_V, voc / 2, 1e-14);
}

TEST(BatteryPack, ScalesTheSaftCellsTo96s10p) {
  CellTableData cells = load_cell_table(test::calib_dir() / "components/battery_li7_saft6ah.toml");
  BatteryPack b = make_battery_pack(cells, thesis_pack_params());
  // 25 C column, SOC 0.6: voc 3.616 V, r_dis 0.00505, r_chg 0.00463 per cell.
  CF_EXPECT_CLOSE_REL(b.voc_V.clamped(0.6), 96 * 3.616, 1e-13);
  CF_EXPECT_CLOSE_REL(b.r_dis_ohm.clamped(0.6), 0.00505 * 96 / 10, 1e-13);
  CF_EXPECT_CLOSE_REL(b.r_chg_ohm.clamped(0.6), 0.00463 * 96 / 10, 1e-13);
  CF_EXPECT_CLOSE_REL(b.capacity_Ah, 70.35, 1e-13);
  CF_EXPECT_CLOSE_REL(b.coulombic_eff, 0.99, 1e-13);
  CF_EXPECT_CLOSE_REL(b.voltage_max_V, 96 * 3.9, 1e-13);
  // ~24 kWh at ~347 V nominal (SPEC A.8).
  EXPECT_NEAR(b.capacity_Ah * b.voc_V.clamped(0.6) / 1000, 24.4, 0.1);
}

TEST(BatteryPack, InterpolatesTemperatureAndRejectsOutside) {
  CellTableData cells = load_cell_table(test::calib_dir() / "components/battery_li7_saft6ah.toml");
  BatteryParams p = thesis_pack_params();
  p.temperature_C = 12.5;  // halfway between the 0 and 25 C columns
  BatteryPack b = make_battery_pack(cells, p);
  CF_EXPECT_CLOSE_REL(b.voc_V.clamped(1.0), 96 * (3.896 + 3.898) / 2, 1e-13);
  CF_EXPECT_CLOSE_REL(b.capacity_Ah, 10 * (5.943 + 7.035) / 2, 1e-13);
  p.temperature_C = 50;
  try {
    make_battery_pack(cells, p, "cfg.toml");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("battery.temperature_C = 50: outside the cell data's temperature range 0 .. 41"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cf
