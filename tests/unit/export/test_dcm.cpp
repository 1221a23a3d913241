// DCM 2.0: writer layout, write -> read round trips (asymmetric 3 x 5 set and
// the real regen tables: values and axes bit-identical, orientation included),
// the reader on files other tools write, and its errors (file:line:col).
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "core/error.hpp"
#include "export/dcm_reader.hpp"
#include "export/dcm_writer.hpp"
#include "export/ecu_naming.hpp"
#include "unit/export/export_sets.hpp"

namespace cf {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

// The text of the block of `name` (from its keyword line to END).
std::vector<std::string> block(const std::string& dcm, const std::string& head) {
  std::vector<std::string> out;
  bool in = false;
  for (const auto& l : lines_of(dcm)) {
    if (l.rfind(head, 0) == 0) in = true;
    if (in) out.push_back(l);
    if (in && l == "END") break;
  }
  return out;
}

std::string expect_error(const std::string& text) {
  try {
    parse_dcm(text, "in.dcm");
  } catch (const UserError& e) {
    EXPECT_EQ(e.problems().size(), 1u);
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

// Every table of `set` is in `f` under its ECU symbol with the same axes,
// values (bit for bit, TableSet order) and units.
void expect_same(const TableSet& set, const DcmFile& f) {
  ASSERT_EQ(f.parameters.size(), set.tables.size());
  for (std::size_t k = 0; k < set.tables.size(); ++k) {
    const Table& t = set.tables[k];
    SCOPED_TRACE(t.name);
    const DcmParameter& p = f.parameters[k];
    EXPECT_EQ(p.name, ecu::symbol(set, t));
    EXPECT_EQ(p.rank(), static_cast<int>(t.axes.size()));
    EXPECT_EQ(p.unit_w, t.unit);
    EXPECT_EQ(p.functions, std::vector<std::string>{set.name});
    EXPECT_TRUE(test::SameDoubles(p.values, t.values));
    if (t.axes.size() == 2) {
      EXPECT_EQ(p.keyword, "KENNFELD");
      EXPECT_TRUE(test::SameDoubles(p.x, t.axes[1].breakpoints));  // X = second axis
      EXPECT_TRUE(test::SameDoubles(p.y, t.axes[0].breakpoints));  // Y = first axis
      EXPECT_EQ(p.unit_x, t.axes[1].unit);
      EXPECT_EQ(p.unit_y, t.axes[0].unit);
    } else if (t.axes.size() == 1) {
      EXPECT_EQ(p.keyword, "KENNLINIE");
      EXPECT_TRUE(test::SameDoubles(p.x, t.axes[0].breakpoints));
      EXPECT_EQ(p.unit_x, t.axes[0].unit);
    } else {
      EXPECT_EQ(p.keyword, "FESTWERT");
    }
  }
}

TEST(Dcm, KennfeldLayoutXIsTheSecondAxisOneWertRowPerY) {
  const TableSet s = test::asymmetric_set();
  const std::string dcm = dcm_text(s);
  EXPECT_NE(dcm.find("\nKONSERVIERUNG_FORMAT 2.0\n"), std::string::npos);
  const auto b = block(dcm, "KENNFELD demo_torque_Nm");
  ASSERT_FALSE(b.empty()) << dcm;
  const std::vector<std::string> expected = {
      "KENNFELD demo_torque_Nm 5 3",
      "   LANGNAME \"regen torque 'tau'\"",
      "   FUNKTION demo",
      "   EINHEIT_X \"rpm\"",
      "   EINHEIT_Y \"%\"",
      "   EINHEIT_W \"N*m\"",
      "   ST/X   -100   0   250.25   1000   7300",
      "   ST/Y   10",
      "   WERT   0.3333333333333333   10.333333333333334   20.333333333333332   30.333333333333332   "
      "40.333333333333336",
      "   ST/Y   35.5",
      "   WERT   " + ecu::number(s.tables[0].at(1, 0)) + "   " + ecu::number(s.tables[0].at(1, 1)) +
          "   -2.5e-07   " + ecu::number(s.tables[0].at(1, 3)) + "   " + ecu::number(s.tables[0].at(1, 4)),
      "   ST/Y   90",
  };
  ASSERT_GE(b.size(), expected.size() + 2);
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(b[i], expected[i]) << "line " << i;
  EXPECT_EQ(b.back(), "END");
  const auto c = block(dcm, "KENNLINIE demo_derate_pct 3");
  ASSERT_EQ(c.size(), 8u) << dcm;
  EXPECT_EQ(c[5], "   ST/X   -20   0.1   45");
  EXPECT_EQ(c[6], "   WERT   0.1   100   0.6666666666666666");
  const auto f = block(dcm, "FESTWERT demo_max_power_kW");
  ASSERT_EQ(f.size(), 6u) << dcm;
  EXPECT_EQ(f[3], "   EINHEIT_W \"kW\"");
  EXPECT_EQ(f[4], "   WERT 60.125");
  // Deterministic and free of timestamps.
  EXPECT_EQ(dcm, dcm_text(s));
  EXPECT_NE(dcm.find("* content SHA-256: " + s.content_sha256()), std::string::npos);
}

TEST(Dcm, LongLinesWrapAfterSixNumbers) {
  TableSet s = test::asymmetric_set();
  Table& c = s.tables[1];
  c.axes[0].breakpoints = {1, 2, 3, 4, 5, 6, 7, 8};
  c.values = {8, 7, 6, 5, 4, 3, 2, 1.5};
  const auto b = block(dcm_text(s), "KENNLINIE demo_derate_pct 8");
  ASSERT_EQ(b.size(), 10u);
  EXPECT_EQ(b[5], "   ST/X   1   2   3   4   5   6");
  EXPECT_EQ(b[6], "   ST/X   7   8");
  EXPECT_EQ(b[7], "   WERT   8   7   6   5   4   3");
  EXPECT_EQ(b[8], "   WERT   2   1.5");
}

TEST(Dcm, RoundTripAsymmetric) {
  const TableSet s = test::asymmetric_set();
  const DcmFile f = parse_dcm(dcm_text(s), "demo.dcm");
  EXPECT_EQ(f.format_version, "2.0");
  EXPECT_EQ(f.functions, std::vector<std::string>{"demo"});
  expect_same(s, f);
  // Orientation spelled out: row 1 (soc 35.5), column 2 (250.25 rpm).
  const DcmParameter* p = f.find("demo_torque_Nm");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->y[1], 35.5);
  EXPECT_EQ(p->x[2], 250.25);
  EXPECT_EQ(p->values[1 * 5 + 2], s.tables[0].at(1, 2));
  EXPECT_EQ(p->langname, "regen torque 'tau'");
}

TEST(Dcm, RoundTripRealRegenTables) {
  const TableSet& s = test::regen_set();
  const Table& tau = s.table("regen_torque_opt_Nm");
  ASSERT_EQ(tau.axes.size(), 2u);
  ASSERT_NE(tau.axes[0].breakpoints.size(), tau.axes[1].breakpoints.size());
  expect_same(s, parse_dcm(dcm_text(s), "ev_thesis.dcm"));
}

TEST(Dcm, NumbersReadBackExactly) {
  TableSet s = test::asymmetric_set();
  s.tables[2].values = {0.1 + 0.2};
  for (double v : {0.1 + 0.2, 1e-300, -1.7976931348623157e308, 5e-324, -0.0, 123456789012345678.0}) {
    s.tables[2].values = {v};
    const DcmFile f = parse_dcm(dcm_text(s), "x.dcm");
    EXPECT_TRUE(test::SameDoubles(f.parameters[2].values, {v})) << v;
  }
}

TEST(DcmReader, ReadsWhatOtherToolsWrite) {
  // Comments of all three kinds, a FUNKTIONEN block, tabs, CRLF, a MODULKOPF,
  // VARIANTENKODIERUNG, other wrapping, TEXTSTRING, FESTWERTEBLOCK, an axis
  // distribution, a text FESTWERT, upper-case exponents and a leading '+'.
  const std::string text =
      "* exported by some tool\r\n"
      "! another comment\n"
      ". and another\n"
      "KONSERVIERUNG_FORMAT 2.0\n"
      "MODULKOPF Projekt \"demo\"\n"
      "\n"
      "FUNKTIONEN\n"
      "  FKT fn_a \"1.0\" \"first\"\n"
      "  FKT fn_b \"\" \"\"\n"
      "END\n"
      "VARIANTENKODIERUNG\n"
      "  KRITERIUM engine v1 v2\n"
      "END\n"
      "KENNFELD map_a 3 2\n"
      "\tLANGNAME \"a map\"\n"
      "\tFUNKTION fn_a fn_b\n"
      "\tDISPLAYNAME map.a\n"
      "\tEINHEIT_X \"rpm\"\n"
      "\tEINHEIT_Y \"%\"\n"
      "\tEINHEIT_W \"Nm\"\n"
      "\tST/X 1.0E+03\n"
      "\tST/X 2000 +3.5e3\n"
      "\tST/Y 0\n"
      "\tWERT 1 2\n"
      "\tWERT 3\n"
      "* a comment inside a block\n"
      "\tST/Y 50\n"
      "\tWERT 4 5 6\n"
      "END\n"
      "TEXTSTRING name_txt\n  TEXT \"hello world\"\nEND\n"
      "FESTWERTEBLOCK blk 3 @ 2\n  WERT 1 2 3\n  WERT 4 5 6\nEND\n"
      "STUETZSTELLENVERTEILUNG axis_a 2\n  EINHEIT_X \"s\"\n  ST/X 0 1\nEND\n"
      "FESTWERT mode\n  TEXT \"ON\"\nEND\n"
      "GRUPPENKENNLINIE grp 2\n*SSTX axis_a\n  ST/X 0 1\n  WERT 7 8\nEND\n";
  const DcmFile f = parse_dcm(text, "tool.dcm");
  EXPECT_EQ(f.functions, (std::vector<std::string>{"fn_a", "fn_b"}));
  ASSERT_EQ(f.parameters.size(), 6u);
  const DcmParameter& m = f.parameters[0];
  EXPECT_EQ(m.x, (std::vector<double>{1000, 2000, 3500}));
  EXPECT_EQ(m.y, (std::vector<double>{0, 50}));
  EXPECT_EQ(m.values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(m.functions, (std::vector<std::string>{"fn_a", "fn_b"}));
  EXPECT_EQ(m.displayname, "map.a");
  EXPECT_EQ(m.unit_w, "Nm");
  EXPECT_EQ(m.line, 14);
  EXPECT_EQ(f.find("name_txt")->text, "hello world");
  EXPECT_EQ(f.find("blk")->values.size(), 6u);
  EXPECT_EQ(f.find("axis_a")->x, (std::vector<double>{0, 1}));
  EXPECT_EQ(f.find("mode")->text, "ON");
  EXPECT_EQ(f.find("grp")->values, (std::vector<double>{7, 8}));
  EXPECT_EQ(f.find("nope"), nullptr);
}

TEST(DcmReader, ErrorsNameFileLineAndColumn) {
  const std::string head = "KONSERVIERUNG_FORMAT 2.0\n";
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"KONSERVIERUNG_FORMAT 1.0\n", "in.dcm:1:22: KONSERVIERUNG_FORMAT = 1.0: only format 2.0 is read"},
      {head + "FOO bar\n", "in.dcm:2:1: FOO: unknown keyword"},
      {head + "FESTWERT x\n  WERT abc\nEND\n", "in.dcm:3:8: WERT = abc: not a number"},
      {head + "FESTWERT x\n  WERT nan\nEND\n", "in.dcm:3:8: WERT = nan: must be finite"},
      {head + "FESTWERT x\n  WERT 1e999\nEND\n", "in.dcm:3:8: WERT = 1e999: outside the double range"},
      {head + "FESTWERT x\n  WERT 1\n", "in.dcm:2: FESTWERT x has no END"},
      {head + "FESTWERT x\n  LANGNAME \"open\nEND\n", "in.dcm:3:12: string is not closed (missing '\"')"},
      {head + "KENNLINIE c 3\n  ST/X 1 2 3\n  WERT 1 2\nEND\n",
       "in.dcm:5:1: KENNLINIE c: 2 WERT values, expected 3"},
      {head + "KENNLINIE c 2\n  ST/X 1 2 3\n", "in.dcm:3:12: KENNLINIE c: more than nx = 2 ST/X values"},
      {head + "KENNLINIE c 0\nEND\n", "in.dcm:2:13: KENNLINIE nx = 0: must be a whole number in 1..65535"},
      {head + "KENNLINIE c 99999999999999999999\nEND\n",
       "in.dcm:2:13: KENNLINIE nx = 99999999999999999999: must be a whole number in 1..65535"},
      {head + "KENNFELD m 2 2\n  ST/X 1 2\n  WERT 1 2\nEND\n", "in.dcm:4:3: KENNFELD m: WERT before the first ST/Y line"},
      {head + "KENNFELD m 2 2\n  ST/X 1 2\n  ST/Y 0\n  WERT 1\n  ST/Y 1\n  WERT 1 2\nEND\n",
       "in.dcm:6:3: KENNFELD m: WERT row for ST/Y 1 has 1 values, nx = 2"},
      {head + "KENNFELD m 2 2\n  ST/X 1 2\n  ST/Y 0\n  WERT 1 2 3\nEND\n",
       "in.dcm:5:12: KENNFELD m: more WERT values than the parameter holds (2)"},
      {head + "KENNFELD m 2 2\n  ST/X 1 2\n  ST/Y 0\n  WERT 1 2\nEND\n", "in.dcm:6:1: KENNFELD m: 1 ST/Y lines, expected 2"},
      {head + "KENNLINIE c 1\n  ST/Y 1\nEND\n", "in.dcm:3:3: KENNLINIE c: ST/Y: only a map has a Y axis"},
      {head + "FESTWERT x\n  WERT 1\nEND\nFESTWERT x\n  WERT 2\nEND\n", "in.dcm:5: x is defined twice"},
      {head + "FUNKTIONEN\n  FKT a\n", "in.dcm:2: FUNKTIONEN block has no END"},
      {head + "KENNLINIE c 1\n  ST_TX/X \"a\"\nEND\n", "in.dcm:3:3: KENNLINIE c: ST_TX/X: text axes are not supported"},
      {head + "FESTWERT x\n  GRUSS 1\nEND\n", "in.dcm:3:3: FESTWERT x: GRUSS: unknown keyword inside a parameter"},
      {head + "FESTWERT\n", "in.dcm:2:1: FESTWERT: expected \"FESTWERT <name>\" (2 items), found 1"},
  };
  for (const Case& c : cases) EXPECT_EQ(expect_error(c.text), c.expected) << c.text;
}

TEST(DcmReader, MissingFile) {
  test::TempDir d;
  try {
    read_dcm(d / "nope.dcm");
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.dcm: cannot open the DCM file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cf
