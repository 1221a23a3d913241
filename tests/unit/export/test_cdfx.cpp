// CDFX (ASAM CDF 2.0): layout, write -> read round trips through libxml2
// (asymmetric 3 x 5 set and the real regen tables: values and axes bit-identical,
// orientation included), and the reader's errors.
#include <gtest/gtest.h>

#include <cstring>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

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

// A table of a shipped <set>.csv (export/csv.hpp's layout), read here
// independently of both writers: axes in CSV order (rows, then columns) and the
// values row-major.
struct CsvTable {
  std::vector<std::vector<double>> axes;
  std::vector<double> values;
};

std::vector<double> csv_numbers(const std::string& line, std::size_t from) {
  std::vector<double> v;
  std::stringstream in(line.substr(from));
  for (std::string cell; std::getline(in, cell, ',');) v.push_back(std::stod(cell));
  return v;
}

std::map<std::string, CsvTable> read_csv_tables(const std::filesystem::path& file) {
  std::map<std::string, CsvTable> out;
  std::stringstream in(test::read_text(file));
  std::vector<std::string> block;
  std::string block_name;  // from the '#' line that opens the block
  auto flush = [&] {
    if (block.empty()) return;
    const std::string& head = block.front();
    CsvTable t;
    std::string name;
    if (head.find('\\') != std::string::npos) {  // 2-D: "a0\a1,<a1...>", then "<a0>,<row...>"
      std::vector<double> a0;
      t.axes = {{}, csv_numbers(head, head.find(',') + 1)};
      for (std::size_t k = 1; k < block.size(); ++k) {
        std::vector<double> row = csv_numbers(block[k], 0);
        a0.push_back(row.front());
        t.values.insert(t.values.end(), row.begin() + 1, row.end());
      }
      t.axes[0] = a0;
    } else if (block.size() == 1) {  // scalar: "<table>,<value>"
      name = head.substr(0, head.find(','));
      t.values = csv_numbers(head, head.find(',') + 1);
    } else {  // 1-D: "<axis>,<table>", then "<breakpoint>,<value>"
      name = head.substr(head.find(',') + 1);
      t.axes = {{}};
      for (std::size_t k = 1; k < block.size(); ++k) {
        const std::vector<double> row = csv_numbers(block[k], 0);
        t.axes[0].push_back(row.at(0));
        t.values.push_back(row.at(1));
      }
    }
    out[name.empty() ? block_name : name] = t;
    block.clear();
  };
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      flush();
    } else if (line[0] == '#') {
      if (block.empty() && line.find(" [") != std::string::npos) block_name = line.substr(2, line.find(" [") - 2);
    } else {
      block.push_back(line);
    }
  }
  flush();
  return out;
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
  // CDF 2.0: one VG per Y breakpoint (the table's first axis, soc), labelled
  // with it, holding the values over X (speed): the first VG is row 0.
  const Table& m = s.tables[0];
  std::string vg0 = "<VG>\n                  <LABEL>10</LABEL>\n                  ";
  for (std::size_t j = 0; j < 5; ++j) vg0 += "<V>" + ecu::number(m.at(0, j)) + "</V>";
  vg0 += "\n                </VG>";
  EXPECT_NE(x.find(vg0), std::string::npos) << x;
  EXPECT_NE(x.find("<LABEL>35.5</LABEL>"), std::string::npos);
  EXPECT_NE(x.find("<LABEL>90</LABEL>"), std::string::npos);
  std::size_t vgs = 0;
  for (std::size_t at = x.find("<VG>"); at != std::string::npos; at = x.find("<VG>", at + 1)) ++vgs;
  EXPECT_EQ(vgs, 3u);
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

// A CDFX written by hand in the CDF 2.0 layout (not by our writer): every cell
// lands where the standard puts it.
TEST(CdfxReader, HandWrittenCdf20Fixture) {
  const CdfxFile f = read_cdfx(test::source_dir() / "tests/data/cdfx/map_3x4_cdf20.cdfx");
  EXPECT_EQ(f.name, "fixture");
  ASSERT_EQ(f.instances.size(), 3u);
  const CdfxInstance* m = f.find("fixture_map");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->category, "MAP");
  EXPECT_EQ(m->unit, "N*m");
  ASSERT_EQ(m->axes.size(), 2u);
  EXPECT_EQ(m->axes[0].values, (std::vector<double>{1, 2, 4, 8}));  // X
  EXPECT_EQ(m->axes[0].unit, "rpm");
  EXPECT_EQ(m->axes[1].values, (std::vector<double>{10, 20, 30}));  // Y
  EXPECT_EQ(m->axes[1].unit, "%");
  ASSERT_EQ(m->values.size(), 12u);
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 4; ++j) {
      EXPECT_EQ(m->values[i * 4 + j], 100.0 * static_cast<double>(i + 1) + static_cast<double>(j + 1) + 0.25)
          << "Y #" << i << ", X #" << j;
    }
  }
  const CdfxInstance* c = f.find("fixture_curve");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->values, (std::vector<double>{7.5, -1, 0.125}));
  EXPECT_EQ(c->axes.at(0).values, (std::vector<double>{-20, 0, 45}));
  const CdfxInstance* v = f.find("fixture_value");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->values, (std::vector<double>{60.125}));
}

// The committed CDFX of every shipped set reads back equal to the committed
// CSV of the same set, cell for cell (X = the CSV's columns, Y = its rows).
TEST(CdfxReader, ShippedCdfxEqualsShippedCsv) {
  for (const char* set : {"ev_thesis", "ev_realistic", "scooter_rex"}) {
    SCOPED_TRACE(set);
    const std::filesystem::path dir = test::source_dir() / "tables";
    const CdfxFile f = read_cdfx(dir / (std::string(set) + ".cdfx"));
    const std::map<std::string, CsvTable> csv = read_csv_tables(dir / (std::string(set) + ".csv"));
    ASSERT_FALSE(f.instances.empty());
    for (const CdfxInstance& in : f.instances) {
      SCOPED_TRACE(in.name);
      ASSERT_EQ(in.name.rfind(std::string(set) + "_", 0), 0u);
      const auto it = csv.find(in.name.substr(std::strlen(set) + 1));
      ASSERT_NE(it, csv.end()) << "not in the CSV";
      const CsvTable& t = it->second;
      EXPECT_TRUE(test::SameDoubles(in.values, t.values));
      ASSERT_EQ(in.axes.size(), t.axes.size());
      if (t.axes.size() == 1) EXPECT_TRUE(test::SameDoubles(in.axes[0].values, t.axes[0]));
      if (t.axes.size() == 2) {
        EXPECT_TRUE(test::SameDoubles(in.axes[0].values, t.axes[1]));  // X = the columns
        EXPECT_TRUE(test::SameDoubles(in.axes[1].values, t.axes[0]));  // Y = the rows
      }
    }
  }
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
  // A map written the transposed way (one VG per X breakpoint) is refused, not read transposed.
  const std::string axes2 =
      "<SW-AXIS-CONTS><SW-AXIS-CONT><SW-VALUES-PHYS><V>1</V><V>2</V><V>3</V></SW-VALUES-PHYS></SW-AXIS-CONT>"
      "<SW-AXIS-CONT><SW-VALUES-PHYS><V>10</V><V>20</V></SW-VALUES-PHYS></SW-AXIS-CONT></SW-AXIS-CONTS>";
  EXPECT_EQ(error_of("<MSRSW><SW-INSTANCE><SHORT-NAME>m</SHORT-NAME><SW-VALUE-CONT><SW-VALUES-PHYS>\n"
                     "<VG><V>1</V><V>2</V></VG><VG><V>3</V><V>4</V></VG><VG><V>5</V><V>6</V></VG>"
                     "</SW-VALUES-PHYS></SW-VALUE-CONT>" + axes2 + "</SW-INSTANCE></MSRSW>"),
            "in.cdfx:2: SW-INSTANCE m: 3 VGs of 2 values, CDF 2.0 wants one VG per Y breakpoint (2) holding the "
            "values over X (3)");
  EXPECT_EQ(error_of("<MSRSW><SW-INSTANCE><SHORT-NAME>m</SHORT-NAME><SW-VALUE-CONT><SW-VALUES-PHYS>"
                     "<VG><LABEL>10</LABEL><V>1</V><V>2</V><V>3</V></VG>\n<VG><LABEL>25</LABEL><V>4</V><V>5</V>"
                     "<V>6</V></VG></SW-VALUES-PHYS></SW-VALUE-CONT>" + axes2 + "</SW-INSTANCE></MSRSW>"),
            "in.cdfx:2: SW-INSTANCE m: VG #2 LABEL = 25, the Y breakpoint #2 is 20");
  // An external entity is neither fetched nor expanded.
  const std::string xxe =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE MSRSW [<!ENTITY e SYSTEM \"file:///etc/passwd\">]>\n"
      "<MSRSW><SW-INSTANCE><SHORT-NAME>&e;</SHORT-NAME></SW-INSTANCE></MSRSW>";
  EXPECT_EQ(error_of(xxe), "in.cdfx:3: SW-INSTANCE without a SHORT-NAME");
}

}  // namespace
}  // namespace cf
