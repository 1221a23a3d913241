// CDFX (ASAM CDF 2.0): layout, write -> read round trips through libxml2
// (asymmetric 3 x 5 set and the real regen tables: values and axes bit-identical,
// orientation included), and the reader's errors.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "export/cdfx_reader.hpp"
#include "export/cdfx_writer.hpp"
#include "export/ecu_naming.hpp"
#include "unit/export/export_sets.hpp"

namespace cf {
namespace {

void expect_same(const TableSet& set, const CdfxFile& f) {
  EXPECT_EQ(f.name, set.name);
  ASSERT_EQ(f.instances.size(), set.tables.size());
  for (std::size_t k = 0; k < set.tables.size(); ++k) {
    const Table& t = set.tables[k];
    SCOPED_TRACE(t.name);
    const CdfxInstance& in = f.instances[k];
    EXPECT_EQ(in.name, ecu::symbol(set, t));
    EXPECT_EQ(in.long_name, ecu::one_line(t.description));
    EXPECT_EQ(in.unit, t.unit);
    EXPECT_EQ(in.category, t.axes.empty() ? "VALUE" : t.axes.size() == 1 ? "CURVE" : "MAP");
    EXPECT_TRUE(test::SameDoubles(in.values, t.values));
    ASSERT_EQ(in.axes.size(), t.axes.size());
    if (t.axes.empty()) continue;
    EXPECT_TRUE(test::SameDoubles(in.axes[0].values, ecu::x_axis(t).breakpoints));
    EXPECT_EQ(in.axes[0].unit, ecu::x_axis(t).unit);
    EXPECT_EQ(in.axes[0].category, "STD_AXIS");
    if (t.axes.size() == 2) {
      EXPECT_TRUE(test::SameDoubles(in.axes[1].values, ecu::y_axis(t).breakpoints));
      EXPECT_EQ(in.axes[1].unit, ecu::y_axis(t).unit);
    }
  }
}

std::string error_of(const std::string& xml) {
  try {
    parse_cdfx(xml, "in.cdfx");
  } catch (const UserError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << xml;
  return "";
}

TEST(Cdfx, Layout) {
  const TableSet s = test::asymmetric_set();
  const std::string x = cdfx_text(s);
  EXPECT_EQ(x.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!DOCTYPE MSRSW PUBLIC", 0), 0u);
  EXPECT_NE(x.find("<CATEGORY>CDF20</CATEGORY>"), std::string::npos);
  EXPECT_NE(x.find("<SHORT-NAME>demo_torque_Nm</SHORT-NAME>"), std::string::npos);
  EXPECT_NE(x.find("<LONG-NAME>regen torque &quot;tau&quot;</LONG-NAME>"), std::string::npos);
  EXPECT_NE(x.find("<SW-ARRAYSIZE><V>5</V><V>3</V></SW-ARRAYSIZE>"), std::string::npos);
  // The first VG is the first X breakpoint (-100 rpm): the column over soc.
  const Table& m = s.tables[0];
  const std::string vg0 = "<VG>\n                  <V>" + ecu::number(m.at(0, 0)) + "</V><V>" + ecu::number(m.at(1, 0)) +
                          "</V><V>" + ecu::number(m.at(2, 0)) + "</V>\n                </VG>";
  EXPECT_NE(x.find(vg0), std::string::npos) << x;
  EXPECT_NE(x.find("<V>-100</V><V>0</V><V>250.25</V><V>1000</V><V>7300</V>"), std::string::npos);
  EXPECT_EQ(x, cdfx_text(s));
}

TEST(Cdfx, RoundTripAsymmetric) {
  const TableSet s = test::asymmetric_set();
  const CdfxFile f = parse_cdfx(cdfx_text(s), "demo.cdfx");
  expect_same(s, f);
  const CdfxInstance* m = f.find("demo_torque_Nm");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->values[1 * 5 + 2], s.tables[0].at(1, 2));
  EXPECT_EQ(m->values[2 * 5 + 0], s.tables[0].at(2, 0));
}

TEST(Cdfx, RoundTripRealRegenTables) {
  const TableSet& s = test::regen_set();
  expect_same(s, parse_cdfx(cdfx_text(s), "ev_thesis.cdfx"));
}

TEST(CdfxReader, Errors) {
  EXPECT_EQ(error_of("<MSRSW><SHORT-NAME>a</SHORT-NAME>\n<SW-INSTANCE>"),
            "in.cdfx:2: not a well-formed XML file: Premature end of data in tag SW-INSTANCE line 2");
  EXPECT_EQ(error_of("<?xml version=\"1.0\"?>\n<ROOT/>"), "in.cdfx:2: the root element must be MSRSW (an ASAM CDF 2.0 file)");
  EXPECT_EQ(error_of("<MSRSW>\n<SW-INSTANCE><SHORT-NAME>x</SHORT-NAME><SW-VALUE-CONT><SW-VALUES-PHYS>\n<V>1.5x</V>"
                     "</SW-VALUES-PHYS></SW-VALUE-CONT></SW-INSTANCE></MSRSW>"),
            "in.cdfx:3: V = 1.5x: not a finite number");
  EXPECT_EQ(error_of("<MSRSW>\n<SW-INSTANCE><SHORT-NAME>m</SHORT-NAME><SW-VALUE-CONT><SW-VALUES-PHYS>\n"
                     "<VG><V>1</V><V>2</V></VG>\n<VG><V>3</V></VG></SW-VALUES-PHYS></SW-VALUE-CONT></SW-INSTANCE></MSRSW>"),
            "in.cdfx:4: SW-INSTANCE m: VG #2 has 1 values, VG #1 has 2");
  EXPECT_EQ(error_of("<MSRSW>\n<SW-INSTANCE><SHORT-NAME>c</SHORT-NAME><SW-VALUE-CONT><SW-VALUES-PHYS><V>1</V>"
                     "</SW-VALUES-PHYS></SW-VALUE-CONT>\n<SW-AXIS-CONTS><SW-AXIS-CONT><SW-VALUES-PHYS><V>1</V><V>2</V>"
                     "</SW-VALUES-PHYS></SW-AXIS-CONT></SW-AXIS-CONTS></SW-INSTANCE></MSRSW>"),
            "in.cdfx:3: SW-INSTANCE c: the axes have 2 points, the values 1");
  // An external entity is neither fetched nor expanded.
  const std::string xxe =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE MSRSW [<!ENTITY e SYSTEM \"file:///etc/passwd\">]>\n"
      "<MSRSW><SW-INSTANCE><SHORT-NAME>&e;</SHORT-NAME></SW-INSTANCE></MSRSW>";
  EXPECT_EQ(error_of(xxe), "in.cdfx:3: SW-INSTANCE without a SHORT-NAME");
}

}  // namespace
}  // namespace cf
