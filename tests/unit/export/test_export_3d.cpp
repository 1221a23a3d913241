// 3-D tables in the exports (issue 21 item 2): the formats without a 3-D
// type (DCM, CDFX, A2L, the calibratable header, CSV) get one map per
// breakpoint of the first axis, named <table>_T<t>C, plus that axis as a
// table; the static C header keeps the 3-D array and looks it up with
// cf_lut3, and compiles.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "export/c_runtime_files.hpp"
#include "export/dcm_reader.hpp"
#include "export/ecu_exports.hpp"
#include "export_sets.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

// The asymmetric map over a first axis of two temperatures, -10 and 2.5 degC.
TableSet cube_set() {
  TableSet s = test::asymmetric_set();
  Table m = s.tables[0];
  m.name = "torque3_Nm";
  m.axes.insert(m.axes.begin(), TableAxis{"battery_temperature_C", "degC", "battery temperature", {-10, 2.5}});
  const std::vector<double> plane = m.values;
  m.values.clear();
  for (int k = 0; k < 2; ++k)
    for (double v : plane) m.values.push_back(v + 1000.0 * k);
  m.attributes["ecu"] = "yes";
  s.tables.push_back(m);
  return s;
}

TEST(Export3d, PlanesAreNamedByTheirBreakpointAndTheAxisTravels) {
  const TableSet s = cube_set();
  const TableSet p = split_3d_planes(s);
  const Table& a = p.table("torque3_Nm_Tm10C");
  const Table& b = p.table("torque3_Nm_T2p5C");
  ASSERT_EQ(a.axes.size(), 2u);
  EXPECT_EQ(a.axes[0].name, "soc_pct");
  EXPECT_EQ(a.values, s.tables[0].values);
  for (std::size_t k = 0; k < b.values.size(); ++k) EXPECT_EQ(b.values[k], s.tables[0].values[k] + 1000.0);
  EXPECT_EQ(a.attributes.at("plane_value"), "-10");
  const Table& t = p.table("battery_temperature_C_breakpoints");
  EXPECT_EQ(t.values, (std::vector<double>{-10, 2.5}));
  EXPECT_EQ(t.attributes.at("ecu"), "yes");
  EXPECT_EQ(p.find("torque3_Nm"), nullptr);
  EXPECT_NO_THROW(p.validate());
  const TableSet two_d = test::asymmetric_set();
  EXPECT_EQ(split_3d_planes(two_d).content_sha256(), two_d.content_sha256());  // unchanged
}

TEST(Export3d, EveryFormatWritesTheSetAndTheDcmReadsBackThePlanes) {
  const TableSet s = cube_set();
  for (const char* f : {"dcm", "a2l", "cdfx", "csv"}) {
    const std::string text = export_text(s, f);
    EXPECT_NE(text.find("torque3_Nm_Tm10C"), std::string::npos) << f;
    EXPECT_NE(text.find("torque3_Nm_T2p5C"), std::string::npos) << f;
  }
  EXPECT_NE(export_text(s, "c", CStorage::calib).find("torque3_Nm_T2p5C"), std::string::npos);
  const DcmFile d = parse_dcm(export_text(s, "dcm"), "t.dcm");
  const DcmParameter* p = d.find("demo_torque3_Nm_T2p5C");
  if (p == nullptr) p = d.find("torque3_Nm_T2p5C");
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(p->values.size(), s.tables[0].values.size());
  for (std::size_t k = 0; k < p->values.size(); ++k)
    CF_EXPECT_CLOSE_REL(p->values[k], s.tables[0].values[k] + 1000.0, 1e-7);
}

TEST(Export3d, StaticHeaderHasTheTrilinearLookupAndCompiles) {
  const TableSet s = cube_set();
  const std::string h = export_text(s, "c");
  EXPECT_NE(h.find("cf_lut3("), std::string::npos) << h;
  if (std::system("command -v gcc > /dev/null 2>&1") != 0) GTEST_SKIP() << "no gcc";
  test::TempDir dir;
  std::ofstream(dir / "demo.h") << h;
  for (const auto& [name, text] : c_runtime_files()) std::ofstream(dir / name) << text;
  // At (2.5 degC, SOC 35.5 %, 250.25 rpm), a node: the second plane's value; halfway in temperature: the mean.
  std::ofstream(dir / "main.c") << "#include <stdio.h>\n#include \"demo.h\"\nint main(void) {\n"
                                   "  printf(\"%.9g %.9g\\n\", (double)demo_torque3_Nm_lookup(2.5f, 35.5f, 250.25f),\n"
                                   "         (double)demo_torque3_Nm_lookup(-3.75f, 35.5f, 250.25f));\n"
                                   "  return 0;\n}\n";
  const std::string cmd = "cd " + test::shell_quote(dir.path().string()) +
                          " && gcc -std=c99 -pedantic -Wall -Wextra -Werror main.c cf_lut.c -o t -lm && ./t > out.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << h.substr(0, 2000);
  std::ifstream in(dir / "out.txt");
  double node = 0, mid = 0;
  in >> node >> mid;
  const double v = s.tables[0].values[1 * 5 + 2];  // (SOC 35.5, 250.25 rpm)
  CF_EXPECT_CLOSE_REL(node, v + 1000.0, 1e-6);
  CF_EXPECT_CLOSE_REL(mid, v + 500.0, 1e-6);
}

}  // namespace
}  // namespace cf
