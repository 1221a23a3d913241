#include "core/table_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace {

using cf::Table;
using cf::TableAxis;
using cf::TableSet;

TableSet sample_set() {
  TableAxis soc{"soc_pct", "%", "state of charge", {10, 30, 50}};
  TableAxis speed{"motor_speed_rpm", "rpm", "motor speed", {0, 1000, 2500, 4000, 6000}};
  TableSet s;
  s.name = "ev_test";
  s.description = "test set";
  s.provenance.tool_version = "0.1.0";
  Table map{"regen_torque_opt_Nm", "N*m", "optimal regen torque", {soc, speed}, {}, {}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 5; ++j) map.values.push_back(10.0 * i + j + 0.5);
  }
  map.attributes["sign_convention"] = "magnitude, >= 0";
  Table curve{"brake_blend_pct", "%", "friction share", {speed}, {90, 60, 30, 10, 5}, {}};
  Table scalar{"max_regen_power_kW", "kW", "power limit", {}, {60.5}, {}};
  s.tables = {map, curve, scalar};
  return s;
}

// Messages of the UserError thrown by validate(), or empty if none.
std::vector<cf::Problem> problems_of(const TableSet& s) {
  try {
    s.validate();
  } catch (const cf::UserError& e) {
    return e.problems();
  }
  return {};
}

bool any_contains(const std::vector<cf::Problem>& ps, const std::string& text) {
  for (const auto& p : ps) {
    if (p.str().find(text) != std::string::npos) return true;
  }
  return false;
}

std::string all_text(const std::vector<cf::Problem>& ps) {
  std::string t;
  for (const auto& p : ps) t += p.str() + "\n";
  return t;
}

TEST(TableSet, SampleIsValid) {
  EXPECT_NO_THROW(sample_set().validate());
  EXPECT_EQ(sample_set().tables[0].size(), 15u);
  EXPECT_EQ(sample_set().tables[2].size(), 1u);
}

TEST(TableSet, AtIsRowMajorLastAxisFastest) {
  const TableSet s = sample_set();
  const Table& t = s.tables[0];
  EXPECT_EQ(t.at(0, 1), 1.5);
  EXPECT_EQ(t.at(1, 0), 10.5);
  EXPECT_EQ(t.at(2, 4), 24.5);
}

TEST(TableSet, FindAndTable) {
  TableSet s = sample_set();
  EXPECT_EQ(s.table("brake_blend_pct").unit, "%");
  EXPECT_THROW(s.table("nope"), std::out_of_range);
  EXPECT_EQ(s.find("nope"), nullptr);
  ASSERT_NE(s.find("max_regen_power_kW"), nullptr);
  s.find("max_regen_power_kW")->values[0] = 1;
  EXPECT_EQ(s.table("max_regen_power_kW").values[0], 1);
}

TEST(TableSet, RejectsBadNames) {
  TableSet s = sample_set();
  s.name = "ev-test";
  s.tables[1].name = "1curve";
  s.tables[0].axes[0].name = "soc pct";
  s.tables[2].name = "";
  const auto ps = problems_of(s);
  EXPECT_TRUE(any_contains(ps, "\"ev-test\" is not a C identifier")) << all_text(ps);
  EXPECT_TRUE(any_contains(ps, "\"1curve\" is not a C identifier")) << all_text(ps);
  EXPECT_TRUE(any_contains(ps, "\"soc pct\" is not a C identifier")) << all_text(ps);
  EXPECT_TRUE(any_contains(ps, "\"\" is not a C identifier")) << all_text(ps);
}

TEST(TableSet, RejectsKeywordAxisName) {
  TableSet s = sample_set();
  s.tables[1].axes[0].name = "float";
  EXPECT_TRUE(any_contains(problems_of(s), "keyword"));
}

TEST(TableSet, RejectsDuplicateNames) {
  TableSet s = sample_set();
  s.tables[2].name = "brake_blend_pct";
  auto ps = problems_of(s);
  EXPECT_TRUE(any_contains(ps, "used twice")) << all_text(ps);

  TableSet t = sample_set();
  t.tables[2].name = "soc_pct";  // a table named like an axis
  ps = problems_of(t);
  EXPECT_TRUE(any_contains(ps, "same name as table")) << all_text(ps);

  TableSet u = sample_set();
  u.tables[0].axes[1] = u.tables[0].axes[0];  // (soc_pct, soc_pct)
  u.tables[0].values.resize(9, 1.0);
  ps = problems_of(u);
  EXPECT_TRUE(any_contains(ps, "axis used twice in the same table")) << all_text(ps);
}

TEST(TableSet, RejectsBadAxes) {
  TableSet s = sample_set();
  s.tables[0].axes[0].breakpoints = {10, 30, 30};
  EXPECT_TRUE(any_contains(problems_of(s), "must be strictly increasing"));
  s.tables[0].axes[0].breakpoints = {10, 5, 50};
  EXPECT_TRUE(any_contains(problems_of(s), "must be strictly increasing"));
  s.tables[0].axes[0].breakpoints = {10, std::numeric_limits<double>::infinity(), 50};
  EXPECT_TRUE(any_contains(problems_of(s), "must be finite"));
  s.tables[0].axes[0].breakpoints = {};
  s.tables[0].values.clear();
  EXPECT_TRUE(any_contains(problems_of(s), "no breakpoints"));
}

TEST(TableSet, RejectsNonFiniteValues) {
  TableSet s = sample_set();
  s.tables[0].values[7] = std::nan("");
  s.tables[0].values[8] = std::numeric_limits<double>::infinity();
  const auto ps = problems_of(s);
  ASSERT_EQ(ps.size(), 1u) << all_text(ps);
  EXPECT_NE(ps[0].message.find("value(1, 2) = nan: must be finite (2 non-finite values in all)"),
            std::string::npos)
      << ps[0].str();
  EXPECT_EQ(ps[0].where, "table set ev_test: table regen_torque_opt_Nm");
}

TEST(TableSet, RejectsSizeMismatch) {
  TableSet s = sample_set();
  s.tables[0].values.pop_back();
  auto ps = problems_of(s);
  EXPECT_TRUE(any_contains(ps, "has 14 values but its axes (3 x 5) need 15")) << all_text(ps);
  s = sample_set();
  s.tables[2].values.clear();
  ps = problems_of(s);
  EXPECT_TRUE(any_contains(ps, "has 0 values but its axes (scalar) need 1")) << all_text(ps);
}

TEST(TableSet, RejectsTooManyAxes) {
  TableSet s = sample_set();
  while (s.tables[1].axes.size() < 4)  // four axes, whatever the table had
    s.tables[1].axes.push_back({"a" + std::to_string(s.tables[1].axes.size()), "-", "", {1, 2}});
  EXPECT_TRUE(any_contains(problems_of(s), "at most 3")) << all_text(problems_of(s));
}

TEST(TableSet, RejectsInconsistentSharedAxis) {
  TableSet s = sample_set();
  s.tables[1].axes[0].breakpoints[4] = 6500;
  auto ps = problems_of(s);
  EXPECT_TRUE(any_contains(ps, "breakpoints differ from those of axis motor_speed_rpm of table regen_torque_opt_Nm"))
      << all_text(ps);
  s = sample_set();
  s.tables[1].axes[0].unit = "1/min";
  ps = problems_of(s);
  EXPECT_TRUE(any_contains(ps, "unit \"1/min\" differs")) << all_text(ps);
  EXPECT_EQ(ps.at(0).where, "table set ev_test: table brake_blend_pct: axis motor_speed_rpm");
}

TEST(TableSet, ListsAllProblemsAtOnce) {
  TableSet s = sample_set();
  s.tables[0].values[0] = std::nan("");
  s.tables[1].axes[0].unit = "1/min";
  s.tables[2].name = "max regen";
  s.tables[0].axes[0].breakpoints = {10, 30, 20};
  const auto ps = problems_of(s);
  EXPECT_GE(ps.size(), 4u) << all_text(ps);
  EXPECT_TRUE(any_contains(ps, "must be finite"));
  EXPECT_TRUE(any_contains(ps, "differs"));
  EXPECT_TRUE(any_contains(ps, "not a C identifier"));
  EXPECT_TRUE(any_contains(ps, "strictly increasing"));
  try {
    s.validate();
    FAIL() << "no throw";
  } catch (const cf::UserError& e) {
    // what() lists every problem, one a line.
    const std::string what = e.what();
    EXPECT_EQ(static_cast<std::size_t>(std::count(what.begin(), what.end(), '\n')) + 1, ps.size());
  }
}

TEST(TableSet, ContentHashIsStableAndSensitive) {
  const TableSet a = sample_set();
  const std::string h = a.content_sha256();
  EXPECT_EQ(h.size(), 64u);
  EXPECT_EQ(h, sample_set().content_sha256());
  // Pinned: the canonical form must not drift between runs, machines or
  // versions without notice (every emitted banner carries this hash).
  // If the canonical form changes on purpose, update this value.
  EXPECT_EQ(h, "851b3bfdef759be6a46e48cb659f958e56ffebe4c5fd0fdbe3ae26c8c26177d8");

  TableSet b = sample_set();
  b.tables[0].values[7] = std::nextafter(b.tables[0].values[7], 1e9);  // one ulp
  EXPECT_NE(b.content_sha256(), h);

  TableSet c = sample_set();
  c.tables[0].attributes["sign_convention"] = "signed";
  EXPECT_NE(c.content_sha256(), h);

  TableSet d = sample_set();
  d.tables[1].unit = "-";
  EXPECT_NE(d.content_sha256(), h);

  // Provenance is not content.
  TableSet e = sample_set();
  e.provenance.git_commit = "deadbeef";
  e.provenance.inputs["x.csv"] = "00";
  EXPECT_EQ(e.content_sha256(), h);

  // Moving text between neighbouring fields changes the hash (length-prefixed).
  TableSet f = sample_set();
  f.tables[0].unit = "N*";
  f.tables[0].description = "moptimal regen torque";
  EXPECT_NE(f.content_sha256(), h);
}

TEST(TableSet, SubsetsByTheEcuAndPlantMarks) {
  TableSet s = sample_set();
  s.tables[0].attributes["ecu"] = "yes";
  s.tables[1].attributes["ecu"] = "no";  // only "yes" marks
  s.tables[2].attributes["plant"] = "yes";
  const TableSet ecu = cf::ecu_subset(s);
  ASSERT_EQ(ecu.tables.size(), 1u);
  EXPECT_EQ(ecu.tables[0].name, "regen_torque_opt_Nm");
  EXPECT_EQ(ecu.name, "ev_test");
  EXPECT_EQ(ecu.description, "test set");
  EXPECT_EQ(ecu.provenance.tool_version, "0.1.0");
  const TableSet calib = cf::without_plant(s);
  ASSERT_EQ(calib.tables.size(), 2u);
  EXPECT_EQ(calib.tables[1].name, "brake_blend_pct");
  EXPECT_TRUE(cf::ecu_subset(sample_set()).tables.empty());
  EXPECT_EQ(cf::without_plant(sample_set()).tables.size(), 3u);
}

}  // namespace
