// The active strategy's regen limit: read from a regen TableSet, checked
// against the config it is used with (provenance hash and axes).
#include "ev/regen_limit.hpp"

#include <gtest/gtest.h>

#include "regen/regen_temperature.hpp"

#include "pipeline/regen_build.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const RegenBuild& built() {
  static const RegenBuild b = [] {
    RegenBuildOptions o;
    o.method = "grid";
    return build_regen(test::calib_dir() / "ev_thesis.toml", o);
  }();
  return b;
}

std::string message_of(const TableSet& set) {
  try {
    check_tables_match_config(set, built().model, "--tables x.h5");
  } catch (const UserError& e) {
    EXPECT_EQ(e.problems().size(), 1u);
    return e.problems().front().str();
  }
  return "";
}

TEST(RegenLimit, LooksUpTheOptimalTorqueTable) {
  const TableSet& set = built().tables;
  const RegenLimit lim = regen_limit_from_tables(set, "test", 25.0);
  const Table& t = set.table(kRegenTorqueTable);
  const std::size_t n1 = t.axes[1].breakpoints.size();
  // At breakpoints: the stored value (SOC 70 % = row 14, 3000 rpm = column 60;
  // rpm -> rad/s -> rpm may miss the breakpoint by an ulp).
  EXPECT_EQ(t.axes[0].breakpoints[14], 70.0);
  EXPECT_EQ(t.axes[1].breakpoints[60], 3000.0);
  CF_EXPECT_CLOSE(lim.at(0.70, 3000.0 * config::kRpmToRadPerS), t.values[14 * n1 + 60], 1e-9);
  EXPECT_EQ(lim.at(0.70, 0.0), 0.0);  // standstill
  EXPECT_GT(lim.at(0.70, 3000.0 * config::kRpmToRadPerS), 0.0);
}

TEST(RegenLimit, TablesOfThisConfigMatch) { EXPECT_EQ(message_of(built().tables), ""); }

TEST(RegenLimit, AnotherVehiclesTablesAreRefused) {
  TableSet other = built().tables;
  other.provenance.inputs_sha256 = std::string(64, 'a');
  other.provenance.config_name = "ev_other.toml";
  const std::string m = message_of(other);
  EXPECT_NE(m.find("--tables x.h5: table set ev_thesis was built from inputs sha256 aaaaaaaaaaaaaaaa... (config "
                   "ev_other.toml), not from ev_thesis.toml"),
            std::string::npos)
      << m;
}

TEST(RegenLimit, DifferentAxesAreRefused) {
  TableSet moved = built().tables;
  for (auto& t : moved.tables)
    for (auto& a : t.axes)
      if (a.name == "motor_speed_rpm") a.breakpoints.back() += 1.0;
  const std::string m = message_of(moved);
  EXPECT_NE(m.find("its axes are not the SOC x speed grid of ev_thesis.toml"), std::string::npos) << m;
}

TEST(RegenLimit, MalformedTablesAreUserErrors) {
  TableSet none = built().tables;
  none.tables.clear();
  EXPECT_THROW(regen_limit_from_tables(none, "f", 25.0), UserError);
  TableSet neg = built().tables;
  neg.find(kRegenTorqueTable)->values[5] = -1.0;
  EXPECT_THROW(regen_limit_from_tables(neg, "f", 25.0), UserError);
}

// A 3-D set over battery temperature gives the simulator its plane at the
// pack's temperature: at a breakpoint that plane, between two the blend,
// outside the axis an error (no silent clamp).
TEST(RegenLimit, ThreeDimensionalSetGivesThePlaneAtThePacksTemperature) {
  const TableSet two = built().tables;
  const Table& t2 = *two.find(kRegenTorqueTable);
  TableSet three = two;
  Table& t3 = *three.find(kRegenTorqueTable);
  t3.axes.insert(t3.axes.begin(), TableAxis{kBatteryTemperatureAxis, "degC", "battery temperature", {0, 25, 41}});
  t3.values.clear();
  for (double f : {0.5, 1.0, 1.25})
    for (double v : t2.values) t3.values.push_back(f * v);
  const RegenLimit a = regen_limit_from_tables(two, "2d", 25.0), b = regen_limit_from_tables(three, "3d", 25.0);
  const RegenLimit c = regen_limit_from_tables(three, "3d", 12.5);
  for (double soc : {0.2, 0.55, 0.9})
    for (double w : {100.0, 400.0, 800.0}) {
      EXPECT_EQ(b.at(soc, w), a.at(soc, w));
      CF_EXPECT_CLOSE(c.at(soc, w), 0.75 * a.at(soc, w), 1e-9 * (1 + a.at(soc, w)));
    }
  EXPECT_THROW(regen_limit_from_tables(three, "3d", 45.0), UserError);
}

}  // namespace
}  // namespace cf
