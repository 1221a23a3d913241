// Golden file: tests/data/golden/csv_small.csv. After an intended change of the
// CSV format, regenerate it with
//   CF_UPDATE_GOLDEN=1 ./tests/calforge_unit_tests --gtest_filter='Csv.Golden'
// (from the build folder), review the diff and commit it.
#include "export/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "support/test_support.hpp"

namespace {

using cf::Table;
using cf::TableAxis;
using cf::TableSet;

// Small, asymmetric (2 x 3), every value distinct.
TableSet small_set() {
  TableAxis soc{"soc_pct", "%", "state of charge", {20, 80}};
  TableAxis speed{"speed_rpm", "rpm", "motor speed", {0, 1500, 6000}};
  TableSet s;
  s.name = "demo";
  s.description = "small demo set";
  s.provenance.tool = "calforge";
  s.provenance.tool_version = "0.1.0";
  s.provenance.git_commit = "0123456789ab";
  s.provenance.config_name = "demo.toml";
  s.provenance.inputs_sha256 = std::string(64, 'a');
  s.tables.push_back({"torque_Nm", "N*m", "regen torque", {soc, speed}, {1, 2, 3, 4.5, 5.5, 6.5},
                      {{"sign_convention", "magnitude, >= 0"}}});
  s.tables.push_back({"blend_pct", "%", "friction share", {speed}, {100, 50, 0.25}, {}});
  s.tables.push_back({"max_power_kW", "kW", "power limit", {}, {60}, {}});
  return s;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> v;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) v.push_back(f);
  return v;
}

// The block of table `name`: its lines from the '#' line to the blank line.
std::vector<std::string> block_of(const std::string& text, const std::string& name) {
  const auto all = lines_of(text);
  std::vector<std::string> b;
  bool in = false;
  for (const auto& l : all) {
    if (!in && l.rfind("# " + name + " [", 0) == 0) in = true;
    if (in && l.empty()) break;
    if (in) b.push_back(l);
  }
  return b;
}

TEST(Csv, MapBlockIsRowsByFirstAxis) {
  const TableSet s = small_set();
  const auto b = block_of(cf::csv_text(s), "torque_Nm");
  ASSERT_EQ(b.size(), 5u);  // comment, attribute, header, 2 rows
  EXPECT_EQ(b[0], "# torque_Nm [N*m]: regen torque; axes: soc_pct [%] (rows) x speed_rpm [rpm] (columns)");
  EXPECT_EQ(b[1], "# sign_convention: magnitude, >= 0");
  EXPECT_EQ(b[2], "soc_pct\\speed_rpm,0,1500,6000");
  const Table& t = s.tables[0];
  for (std::size_t i = 0; i < 2; ++i) {
    const auto f = split(b[3 + i]);
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(std::strtod(f[0].c_str(), nullptr), t.axes[0].breakpoints[i]);
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(std::strtod(f[1 + j].c_str(), nullptr), t.at(i, j));
  }
}

TEST(Csv, CurveAndScalarBlocks) {
  const std::string text = cf::csv_text(small_set());
  const auto c = block_of(text, "blend_pct");
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0], "# blend_pct [%]: friction share; axis: speed_rpm [rpm]");
  EXPECT_EQ(c[1], "speed_rpm,blend_pct");
  EXPECT_EQ(c[2], "0,100");
  EXPECT_EQ(c[4], "6000,0.25");
  const auto k = block_of(text, "max_power_kW");
  ASSERT_EQ(k.size(), 2u);
  EXPECT_EQ(k[0], "# max_power_kW [kW]: power limit; scalar");
  EXPECT_EQ(k[1], "max_power_kW,60");
  // Banner and blank-line separated blocks.
  EXPECT_EQ(text.rfind("# table set demo: small demo set\n", 0), 0u);
  EXPECT_NE(text.find("# content SHA-256: " + small_set().content_sha256() + "\n"), std::string::npos);
  EXPECT_NE(text.find("\n\n# blend_pct ["), std::string::npos);
  EXPECT_EQ(text.find("0123456789ab"), std::string::npos);  // no commit: same as the header
  EXPECT_EQ(text, cf::csv_text(small_set()));
}

TEST(Csv, NumbersRoundTripExactly) {
  TableSet s = small_set();
  const std::vector<double> awkward = {0.1, 1.0 / 3.0, 1e-7, 255, -0.0, 3.4e38, 1e300, -2.5e-310};
  TableAxis k{"k_idx", "-", "", {}};
  for (std::size_t i = 0; i < awkward.size(); ++i) k.breakpoints.push_back(static_cast<double>(i) + 0.1);
  s.tables.push_back({"awkward", "-", "", {k}, awkward, {}});
  const auto b = block_of(cf::csv_text(s), "awkward");
  ASSERT_EQ(b.size(), 2 + awkward.size());
  for (std::size_t i = 0; i < awkward.size(); ++i) {
    const auto f = split(b[2 + i]);
    ASSERT_EQ(f.size(), 2u);
    const double x = std::strtod(f[0].c_str(), nullptr);
    const double v = std::strtod(f[1].c_str(), nullptr);
    EXPECT_EQ(x, k.breakpoints[i]);
    EXPECT_EQ(std::memcmp(&v, &awkward[i], sizeof v), 0) << f[1];
  }
  EXPECT_EQ(b[2 + 4], "4.0999999999999996,-0");
}

TEST(Csv, RejectsInvalidSets) {
  TableSet s = small_set();
  s.tables[1].values[0] = std::nan("");
  EXPECT_THROW(cf::csv_text(s), cf::UserError);
}

TEST(Csv, Golden) {
  const std::string text = cf::csv_text(small_set());
  const auto golden = cf::test::test_data_dir() / "golden" / "csv_small.csv";
  if (std::getenv("CF_UPDATE_GOLDEN")) {
    cf::test::write_text(golden, text);
    GTEST_SKIP() << "rewrote " << golden;
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " missing; see the top of this file";
  EXPECT_EQ(text, cf::test::read_text(golden));
}

}  // namespace
