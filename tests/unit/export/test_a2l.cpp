// A2L fragment: record layouts, conversions, characteristics with STD_AXIS
// axis descriptions whose counts and limits come from the data (X = the
// table's second axis), placeholders for addresses, names = C symbols. The
// memory round trip (A2L layout over the compiled calibratable header) is in
// tests/integration/test_cli_export.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "export/a2l.hpp"
#include "export/ecu_naming.hpp"
#include "unit/export/export_sets.hpp"

namespace cf {
namespace {

// The text between "/begin CHARACTERISTIC <name> " and its "/end CHARACTERISTIC".
std::string characteristic(const std::string& a2l, const std::string& name) {
  const auto b = a2l.find("/begin CHARACTERISTIC " + name + " ");
  if (b == std::string::npos) return "";
  return a2l.substr(b, a2l.find("/end CHARACTERISTIC", b) - b);
}

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

TEST(A2l, RecordLayoutsAndConversions) {
  const std::string a = a2l_text(test::asymmetric_set());
  EXPECT_NE(a.find("/begin RECORD_LAYOUT CF_MAP_F32\n  AXIS_PTS_X 1 FLOAT32_IEEE INDEX_INCR DIRECT\n"
                   "  AXIS_PTS_Y 2 FLOAT32_IEEE INDEX_INCR DIRECT\n  FNC_VALUES 3 FLOAT32_IEEE ROW_DIR DIRECT\n"
                   "/end RECORD_LAYOUT"),
            std::string::npos);
  EXPECT_NE(a.find("/begin RECORD_LAYOUT CF_CURVE_F32\n  AXIS_PTS_X 1 FLOAT32_IEEE INDEX_INCR DIRECT\n"
                   "  FNC_VALUES 2 FLOAT32_IEEE COLUMN_DIR DIRECT\n/end RECORD_LAYOUT"),
            std::string::npos);
  EXPECT_NE(a.find("/begin RECORD_LAYOUT CF_VALUE_F32\n"), std::string::npos);
  // One IDENTICAL conversion per unit: %, rpm, N*m, degC, kW.
  EXPECT_EQ(count(a, "/begin COMPU_METHOD"), 5u);
  EXPECT_NE(a.find("/begin COMPU_METHOD CM_demo_2_N_m \"identical, unit N*m\"\n  IDENTICAL \"%12.6\" \"N*m\"\n"),
            std::string::npos)
      << a;
  EXPECT_EQ(count(a, "/begin "), count(a, "/end "));
  EXPECT_EQ(a, a2l_text(test::asymmetric_set()));
}

TEST(A2l, MapAxesXThenYWithLimitsFromTheData) {
  const TableSet s = test::asymmetric_set();
  const std::string c = characteristic(a2l_text(s), "demo_torque_Nm");
  ASSERT_FALSE(c.empty());
  const auto& v = s.tables[0].values;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  std::istringstream in(c);
  std::string begin, kw, name, desc, type, addr;
  in >> begin >> kw >> name;
  std::getline(in, desc);
  in >> type >> addr;
  EXPECT_EQ(type, "MAP");
  EXPECT_EQ(addr, "0x0");
  EXPECT_NE(c.find("/* placeholder: set from the linker map / ELF symbol demo_torque_Nm */"), std::string::npos);
  std::string layout, conv;
  double maxdiff = 1, lower = 0, upper = 0;
  in.ignore(1000, '\n');
  in >> layout >> maxdiff >> conv >> lower >> upper;
  EXPECT_EQ(layout, "CF_MAP_F32");
  EXPECT_EQ(maxdiff, 0);
  EXPECT_EQ(conv, "CM_demo_2_N_m");
  // Limits: the data's extremes rounded outward to float (the ECU stores floats).
  EXPECT_LE(lower, *lo);
  EXPECT_GE(upper, *hi);
  EXPECT_EQ(lower, static_cast<double>(static_cast<float>(lower)));
  EXPECT_LT(*lo - lower, 1e-13);
  EXPECT_LE(upper - *hi, std::abs(*hi) * 1.2e-7);  // at most one float ulp
  // X first: 5 points of speed_rpm (the second axis), then Y: 3 of soc_pct.
  const auto x = c.find("/begin AXIS_DESCR STD_AXIS NO_INPUT_QUANTITY CM_demo_1_rpm 5 -100 7300\n");
  const auto y = c.find("/begin AXIS_DESCR STD_AXIS NO_INPUT_QUANTITY CM_demo_0_pct 3 10 90\n");
  EXPECT_NE(x, std::string::npos) << c;
  EXPECT_NE(y, std::string::npos) << c;
  EXPECT_LT(x, y);
  EXPECT_NE(c.find("SYMBOL_LINK \"demo_torque_Nm\" 0"), std::string::npos);
}

TEST(A2l, CurveValueAndFunction) {
  const std::string a = a2l_text(test::asymmetric_set());
  const std::string c = characteristic(a, "demo_derate_pct");
  EXPECT_NE(c.find("  CURVE 0x0"), std::string::npos) << c;
  EXPECT_NE(c.find("  CF_CURVE_F32 0 CM_demo_0_pct 0.09999999403953552 100\n"), std::string::npos) << c;
  EXPECT_NE(c.find("STD_AXIS NO_INPUT_QUANTITY CM_demo_3_degC 3 -20 45\n"), std::string::npos) << c;
  const std::string v = characteristic(a, "demo_max_power_kW");
  EXPECT_NE(v.find("  VALUE 0x0"), std::string::npos) << v;
  EXPECT_NE(v.find("  CF_VALUE_F32 0 CM_demo_4_kW 60.125 60.125\n"), std::string::npos) << v;
  EXPECT_EQ(v.find("AXIS_DESCR"), std::string::npos);
  EXPECT_NE(a.find("/begin FUNCTION demo \"asymmetric export test set: 'quotes', <xml> & */ specials\"\n"
                   "  /begin DEF_CHARACTERISTIC\n    demo_torque_Nm\n    demo_derate_pct\n    demo_max_power_kW\n"),
            std::string::npos)
      << a;
}

TEST(A2l, RealRegenTablesEveryCharacteristicHasLimits) {
  const TableSet& s = test::regen_set();
  const std::string a = a2l_text(s);
  EXPECT_EQ(count(a, "/begin CHARACTERISTIC "), s.tables.size());
  const Table& tau = s.table("regen_torque_opt_Nm");
  const std::string c = characteristic(a, ecu::symbol(s, tau));
  EXPECT_NE(c.find("STD_AXIS NO_INPUT_QUANTITY CM_ev_thesis_1_rpm " +
                   std::to_string(tau.axes[1].breakpoints.size()) + " "),
            std::string::npos)
      << c;
  EXPECT_NE(c.find("CM_ev_thesis_0_pct " + std::to_string(tau.axes[0].breakpoints.size()) + " "), std::string::npos);
}

TEST(A2l, ValueOutsideFloatRangeIsAProblem) {
  TableSet s = test::asymmetric_set();
  s.tables[2].values = {1e300};
  try {
    a2l_text(s);
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("table set demo: table max_power_kW: value 1e+300 is outside the float32 range"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cf
