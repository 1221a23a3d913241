// A2L fragment: record layouts, conversions, characteristics with STD_AXIS
// axis descriptions whose counts and limits come from the data (X = the
// table's second axis), placeholders for addresses, names = C symbols. The
// memory round trip (A2L layout over the compiled calibratable header) is in
// tests/integration/test_cli_export.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <vector>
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
  EXPECT_NE(a.find("/begin RECORD_LAYOUT demo_RL_MAP_F32\n  AXIS_PTS_X 1 FLOAT32_IEEE INDEX_INCR DIRECT\n"
                   "  AXIS_PTS_Y 2 FLOAT32_IEEE INDEX_INCR DIRECT\n  FNC_VALUES 3 FLOAT32_IEEE ROW_DIR DIRECT\n"
                   "/end RECORD_LAYOUT"),
            std::string::npos);
  EXPECT_NE(a.find("/begin RECORD_LAYOUT demo_RL_CURVE_F32\n  AXIS_PTS_X 1 FLOAT32_IEEE INDEX_INCR DIRECT\n"
                   "  FNC_VALUES 2 FLOAT32_IEEE COLUMN_DIR DIRECT\n/end RECORD_LAYOUT"),
            std::string::npos);
  EXPECT_NE(a.find("/begin RECORD_LAYOUT demo_RL_VALUE_F32\n"), std::string::npos);
  // One IDENTICAL conversion per unit: %, rpm, N*m, degC, kW.
  EXPECT_EQ(count(a, "/begin COMPU_METHOD"), 5u);
  EXPECT_NE(a.find("/begin COMPU_METHOD demo_CM_2_N_m \"identical, unit N*m\"\n  IDENTICAL \"%12.6\" \"N*m\"\n"),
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
  EXPECT_NE(c.find("/* placeholder: set from the ELF symbol demo_torque_Nm */"), std::string::npos);
  std::string layout, conv;
  double maxdiff = 1, lower = 0, upper = 0;
  in.ignore(1000, '\n');
  in >> layout >> maxdiff >> conv >> lower >> upper;
  EXPECT_EQ(layout, "demo_RL_MAP_F32");
  EXPECT_EQ(maxdiff, 0);
  EXPECT_EQ(conv, "demo_CM_2_N_m");
  // Limits: the data's extremes rounded outward to float (the ECU stores floats).
  EXPECT_LE(lower, *lo);
  EXPECT_GE(upper, *hi);
  EXPECT_EQ(lower, static_cast<double>(static_cast<float>(lower)));
  EXPECT_LT(*lo - lower, 1e-13);
  EXPECT_LE(upper - *hi, std::abs(*hi) * 1.2e-7);  // at most one float ulp
  // X first: 5 points of speed_rpm (the second axis), then Y: 3 of soc_pct.
  const auto x = c.find("/begin AXIS_DESCR STD_AXIS NO_INPUT_QUANTITY demo_CM_1_rpm 5 -100 7300\n");
  const auto y = c.find("/begin AXIS_DESCR STD_AXIS NO_INPUT_QUANTITY demo_CM_0_pct 3 10 90\n");
  EXPECT_NE(x, std::string::npos) << c;
  EXPECT_NE(y, std::string::npos) << c;
  EXPECT_LT(x, y);
  EXPECT_NE(c.find("SYMBOL_LINK \"demo_torque_Nm\" 0"), std::string::npos);
}

TEST(A2l, CurveValueAndFunction) {
  const std::string a = a2l_text(test::asymmetric_set());
  const std::string c = characteristic(a, "demo_derate_pct");
  EXPECT_NE(c.find("  CURVE 0x0"), std::string::npos) << c;
  EXPECT_NE(c.find("  demo_RL_CURVE_F32 0 demo_CM_0_pct 0.09999999403953552 100\n"), std::string::npos) << c;
  EXPECT_NE(c.find("STD_AXIS NO_INPUT_QUANTITY demo_CM_3_degC 3 -20 45\n"), std::string::npos) << c;
  const std::string v = characteristic(a, "demo_max_power_kW");
  EXPECT_NE(v.find("  VALUE 0x0"), std::string::npos) << v;
  EXPECT_NE(v.find("  demo_RL_VALUE_F32 0 demo_CM_4_kW 60.125 60.125\n"), std::string::npos) << v;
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
  EXPECT_NE(c.find("STD_AXIS NO_INPUT_QUANTITY ev_thesis_CM_1_rpm " +
                   std::to_string(tau.axes[1].breakpoints.size()) + " "),
            std::string::npos)
      << c;
  EXPECT_NE(c.find("ev_thesis_CM_0_pct " + std::to_string(tau.axes[0].breakpoints.size()) + " "), std::string::npos);
}

// The fragments of every shipped set, concatenated into one MODULE as an ECU's
// A2L would /include them: every name the MODULE holds is unique (ASAP2 has one
// namespace per MODULE for these objects), and each starts with its set.
TEST(A2l, ShippedFragmentsShareOneModuleWithUniqueNames) {
  const std::vector<std::string> sets = {"ev_thesis", "ev_realistic", "scooter_rex"};
  std::string module = "/begin MODULE ecu \"\"\n";
  for (const std::string& set : sets) module += test::read_text(test::source_dir() / "tables" / (set + ".a2l"));
  module += "/end MODULE\n";
  const std::vector<std::string> kinds = {"RECORD_LAYOUT", "COMPU_METHOD", "CHARACTERISTIC", "AXIS_PTS",
                                          "MEASUREMENT",   "COMPU_TAB",    "COMPU_VTAB",     "FUNCTION",
                                          "GROUP",         "UNIT"};
  std::map<std::string, std::string> seen;  // name -> kind
  std::size_t names = 0;
  std::istringstream in(module);
  std::string current_set;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("/* ", 0) == 0 && line.find(": A2L fragment") != std::string::npos) {
      current_set = line.substr(3, line.find(':') - 3);
    }
    std::istringstream words(line);
    std::string begin, kind, name;
    if (!(words >> begin >> kind >> name) || begin != "/begin") continue;
    if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) continue;
    ++names;
    EXPECT_EQ(name.rfind(current_set, 0), 0u) << kind << " " << name << " does not start with " << current_set;
    const auto [it, fresh] = seen.emplace(name, kind);
    EXPECT_TRUE(fresh) << kind << " " << name << " repeats the " << it->second << " of that name";
  }
  EXPECT_GT(names, 3 * 5u);
  EXPECT_EQ(count(module, "/begin RECORD_LAYOUT"), 2u + 2u + 3u);  // curve, map (EV sets); value, curve, map (scooter)
}

TEST(A2l, GeneratedNameClashIsAProblem) {
  TableSet s = test::asymmetric_set();
  s.tables[2].name = "RL_MAP_F32";  // the symbol demo_RL_MAP_F32 is the map's record layout
  try {
    a2l_text(s);
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("A2L name demo_RL_MAP_F32 of the CHARACTERISTIC is already the name of the "
                                         "RECORD_LAYOUT"),
              std::string::npos)
        << e.what();
  }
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
