// `calforge export` to every format, end to end, and what proves each export
// carries the tables intact:
//   - DCM and CDFX read back (dcm_reader, cdfx_reader) bit-identical, CDFX is
//     well-formed for xmllint;
//   - the calibratable C header (--storage calib) compiles with gcc and clang
//     as C99 -pedantic -Werror in two translation units, puts its records in
//     the named section (or the one the user defines), and the bytes of each
//     record, decoded with the A2L fragment's RECORD_LAYOUT / AXIS_DESCR, are
//     the table's axes and values (as floats): the A2L and the header agree,
//     orientation included;
//   - --tables picks the ECU's tables, all but the calforge-rt plant, or all,
//     and by default what calforge run writes in that format;
//   - bad input files (missing dataset, wrong dims, NaN, checksum, axis not
//     increasing, several sets for a one-set format, unknown format, a
//     selection that leaves no table): exit 1, one line, no output file.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/hdf5_io.hpp"
#include "export/a2l.hpp"
#include "export/cdfx_reader.hpp"
#include "export/cdfx_writer.hpp"
#include "export/dcm_reader.hpp"
#include "export/dcm_writer.hpp"
#include "export/ecu_exports.hpp"
#include "export/ecu_naming.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

namespace fs = std::filesystem;
using test::run_calforge;
using test::run_shell;
using test::shell_quote;
using test::TempDir;

std::string q(const fs::path& p) { return shell_quote(p.string()); }

// 3 x 5 map (non-uniform axes, distinct values), a curve, a scalar, all
// three marked for the ECU.
TableSet demo_set() {
  TableAxis soc{"soc_pct", "%", "state of charge", {10, 35.5, 90}};
  TableAxis speed{"speed_rpm", "rpm", "motor speed", {-100, 0, 250.25, 1000, 7300}};
  TableAxis temp{"temp_degC", "degC", "cell temperature", {-20, 0.1, 45}};
  TableSet s;
  s.name = "demo";
  s.description = "export end-to-end test";
  s.provenance.tool_version = "0.1.0";
  s.provenance.config_name = "demo.toml";
  Table map{"torque_Nm", "N*m", "regen torque", {soc, speed}, {}, {}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 5; ++j) map.values.push_back(100.0 * i + 10.0 * j + 0.1 * (j + 1) * (i + 2));
  }
  Table curve{"derate_pct", "%", "derating", {temp}, {0.1, 100, 2.0 / 3.0}, {}};
  Table scalar{"max_power_kW", "kW", "power limit", {}, {60.125}, {}};
  s.tables = {map, curve, scalar};
  for (Table& t : s.tables) t.attributes["ecu"] = "yes";
  return s;
}

// The demo set with what else a calforge table file holds: a diagnostic
// table (not for the ECU) and the runtime simulator's plant.
TableSet mixed_set() {
  TableSet s = demo_set();
  Table diag{"objective_W", "W", "solver objective", {s.tables[0].axes}, s.tables[0].values, {}};
  Table plant{"plant_mass_kg", "kg", "vehicle mass", {}, {1400}, {{"plant", "yes"}}};
  s.tables.insert(s.tables.begin() + 1, diag);
  s.tables.push_back(plant);
  return s;
}

std::vector<std::string> dir_entries(const fs::path& d) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(d)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

class ExportFormats : public ::testing::Test {
 protected:
  void SetUp() override { write_h5(dir_ / "in.h5", set_); }
  test::RunResult run(const std::string& args) { return run_calforge("export --in " + q(dir_ / "in.h5") + " " + args); }

  TableSet set_ = demo_set();
  TempDir dir_;
};

TEST_F(ExportFormats, EveryFormatIsTheLibraryText) {
  for (const std::string& f : export_formats()) {
    SCOPED_TRACE(f);
    const auto r = run("--format " + f + " --out " + q(dir_ / ("out." + f)));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(test::read_text(dir_ / ("out." + f)), export_text(set_, f));
  }
  const auto r = run("--format c --storage calib --out " + q(dir_ / "calib.h"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::read_text(dir_ / "calib.h"), export_text(set_, "c", CStorage::calib));
}

TEST_F(ExportFormats, DcmAndCdfxFromTheCliReadBackExactly) {
  ASSERT_EQ(run("--format dcm --out " + q(dir_ / "d.dcm")).exit_code, 0);
  ASSERT_EQ(run("--format cdfx --out " + q(dir_ / "d.cdfx")).exit_code, 0);
  const DcmFile d = read_dcm(dir_ / "d.dcm");
  const CdfxFile c = read_cdfx(dir_ / "d.cdfx");
  for (const Table& t : set_.tables) {
    SCOPED_TRACE(t.name);
    const DcmParameter* p = d.find(ecu::symbol(set_, t));
    const CdfxInstance* i = c.find(ecu::symbol(set_, t));
    ASSERT_TRUE(p && i);
    EXPECT_EQ(p->values, t.values);
    EXPECT_EQ(i->values, t.values);
    if (t.axes.size() == 2) {
      EXPECT_EQ(p->x, t.axes[1].breakpoints);
      EXPECT_EQ(p->y, t.axes[0].breakpoints);
      EXPECT_EQ(i->axes.at(0).values, t.axes[1].breakpoints);
      EXPECT_EQ(i->axes.at(1).values, t.axes[0].breakpoints);
    }
  }
}

TEST_F(ExportFormats, CdfxIsWellFormedForXmllint) {
  if (!fs::exists("/usr/bin/xmllint")) GTEST_SKIP() << "xmllint not installed (Debian package libxml2-utils)";
  ASSERT_EQ(run("--format cdfx --out " + q(dir_ / "d.cdfx")).exit_code, 0);
  auto r = run_shell("/usr/bin/xmllint --noout --nonet " + q(dir_ / "d.cdfx"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // The real regen tables too (the set calforge run exports).
  const fs::path shipped = test::source_dir() / "tables" / "ev_thesis.cdfx";
  ASSERT_TRUE(fs::exists(shipped));
  r = run_shell("/usr/bin/xmllint --noout --nonet " + q(shipped));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // And xmllint sees a broken file as broken (the check can fail).
  std::string broken = test::read_text(dir_ / "d.cdfx");
  broken.erase(broken.find("</SW-INSTANCE>"), 5);
  test::write_text(dir_ / "broken.cdfx", broken);
  EXPECT_NE(run_shell("/usr/bin/xmllint --noout --nonet " + q(dir_ / "broken.cdfx") + " 2>/dev/null").exit_code, 0);
}

// ---- which tables (--tables) ---------------------------------------------------

class ExportTablesOption : public ExportFormats {
 protected:
  void SetUp() override { write_h5(dir_ / "in.h5", mixed_); }
  TableSet mixed_ = mixed_set();
};

TEST_F(ExportTablesOption, DefaultIsWhatTheMainJobWritesPerFormat) {
  const TableSet ecu = export_selection(mixed_, ExportTables::ecu);
  for (const std::string& f : export_formats()) {
    SCOPED_TRACE(f);
    ASSERT_EQ(run("--format " + f + " --out " + q(dir_ / ("d." + f))).exit_code, 0);
    const TableSet& want = f == "csv" ? export_selection(mixed_, ExportTables::computed) : ecu;
    EXPECT_EQ(test::read_text(dir_ / ("d." + f)), export_text(want, f));
  }
  // The files calforge run writes beside the table file (ecu_exports) are these.
  const EcuExports e = ecu_exports(mixed_);
  for (const auto& [name, text] : e.files) {
    SCOPED_TRACE(name);
    if (name.rfind("cf_", 0) == 0) {  // a runtime file: every C export writes it beside the header
      EXPECT_EQ(test::read_text(dir_ / name), text);
      continue;
    }
    const std::string ext = fs::path(name).extension().string().substr(1);
    const bool calib = name == "demo_calib.h";
    ASSERT_EQ(run("--format " + std::string(calib || ext == "h" ? "c" : ext) + (calib ? " --storage calib" : "") +
                  " --out " + q(dir_ / ("e_" + name)))
                  .exit_code,
              0);
    EXPECT_EQ(test::read_text(dir_ / ("e_" + name)), text);
  }
}

TEST_F(ExportTablesOption, EachSelectionOnRequest) {
  for (const auto& [opt, which] : std::vector<std::pair<std::string, ExportTables>>{
           {"ecu", ExportTables::ecu}, {"computed", ExportTables::computed}, {"all", ExportTables::all}}) {
    for (const std::string& f : export_formats()) {
      SCOPED_TRACE(opt + " " + f);
      const auto r = run("--format " + f + " --tables " + opt + " --out " + q(dir_ / "o.x"));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_EQ(test::read_text(dir_ / "o.x"), export_text(export_selection(mixed_, which), f));
    }
  }
  // The plant's table reaches a DCM only with --tables all.
  ASSERT_EQ(run("--format dcm --tables all --out " + q(dir_ / "all.dcm")).exit_code, 0);
  EXPECT_NE(read_dcm(dir_ / "all.dcm").find("demo_plant_mass_kg"), nullptr);
  ASSERT_EQ(run("--format dcm --out " + q(dir_ / "ecu.dcm")).exit_code, 0);
  EXPECT_EQ(read_dcm(dir_ / "ecu.dcm").find("demo_plant_mass_kg"), nullptr);
  EXPECT_EQ(read_dcm(dir_ / "ecu.dcm").find("demo_objective_W"), nullptr);
}

// ---- the calibratable header, decoded through the A2L -----------------------

// Minimal A2L reading for the test: tokens (strings, words), comments skipped.
std::vector<std::string> a2l_tokens(const std::string& a) {
  std::vector<std::string> t;
  for (std::size_t i = 0; i < a.size();) {
    if (std::isspace(static_cast<unsigned char>(a[i]))) {
      ++i;
    } else if (a.compare(i, 2, "/*") == 0) {
      i = a.find("*/", i + 2) + 2;
    } else if (a[i] == '"') {
      const std::size_t e = a.find('"', i + 1);
      t.push_back(a.substr(i, e - i + 1));
      i = e + 1;
    } else {
      std::size_t e = i;
      while (e < a.size() && !std::isspace(static_cast<unsigned char>(a[e]))) ++e;
      t.push_back(a.substr(i, e - i));
      i = e;
    }
  }
  return t;
}

struct A2lChar {
  std::string type, layout;
  std::vector<std::size_t> axis_points;  // X, then Y
};
struct A2lModel {
  std::map<std::string, std::vector<std::pair<int, std::string>>> layouts;  // name -> (position, item kind)
  std::map<std::string, A2lChar> chars;
};

A2lModel parse_a2l(const std::string& a) {
  const auto t = a2l_tokens(a);
  A2lModel m;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if (t[i] == "/begin" && t[i + 1] == "RECORD_LAYOUT") {
      const std::string name = t[i + 2];
      for (i += 3; t[i] != "/end"; ++i) {
        if (t[i] == "AXIS_PTS_X" || t[i] == "AXIS_PTS_Y" || t[i] == "FNC_VALUES") {
          EXPECT_EQ(t[i + 2], "FLOAT32_IEEE");
          std::string kind = t[i];
          if (t[i] == "FNC_VALUES") kind += " " + t[i + 3];
          m.layouts[name].push_back({std::stoi(t[i + 1]), kind});
          i += 4;
        }
      }
    } else if (t[i] == "/begin" && t[i + 1] == "CHARACTERISTIC") {
      A2lChar c;
      const std::string name = t[i + 2];
      c.type = t[i + 4];
      EXPECT_EQ(t[i + 5], "0x0");
      c.layout = t[i + 6];
      for (i += 7; !(t[i] == "/end" && t[i + 1] == "CHARACTERISTIC"); ++i) {
        if (t[i] == "/begin" && t[i + 1] == "AXIS_DESCR") c.axis_points.push_back(std::stoul(t[i + 5]));
      }
      m.chars[name] = c;
    }
  }
  return m;
}

float f32(const std::vector<unsigned char>& bytes, std::size_t k) {
  float f = 0;
  std::memcpy(&f, bytes.data() + 4 * k, 4);
  return f;
}

std::vector<float> floats(const std::vector<double>& v) {
  std::vector<float> f;
  for (double d : v) f.push_back(static_cast<float>(d));
  return f;
}

// Dumps every record of demo_calib.h as "<name> <hex bytes>"; a second
// translation unit (other.c) uses the lookups through the extern declarations.
const char* kMain = R"(#define DEMO_CALIB_DEFINE
#include <stdio.h>
#include "demo_calib.h"
float other_lookup(float soc, float rpm);
static void dump(const char *name, const volatile void *p, size_t n) {
    const volatile unsigned char *b = (const volatile unsigned char *)p;
    size_t i;
    printf("%s ", name);
    for (i = 0; i < n; ++i) printf("%02x", (unsigned)b[i]);
    printf("\n");
}
int main(void) {
    dump("demo_torque_Nm", &demo_torque_Nm, sizeof demo_torque_Nm);
    dump("demo_derate_pct", &demo_derate_pct, sizeof demo_derate_pct);
    dump("demo_max_power_kW", &demo_max_power_kW, sizeof demo_max_power_kW);
    printf("lookup %.9g %.9g\n", (double)other_lookup(35.5f, 250.25f), (double)demo_derate_pct_lookup(0.1f));
    return 0;
}
)";
const char* kOther = R"(#include "demo_calib.h"
float other_lookup(float soc, float rpm);
float other_lookup(float soc, float rpm) { return demo_torque_Nm_lookup(soc, rpm); }
)";

class CalibHeader : public ExportFormats {
 protected:
  void SetUp() override {
    ExportFormats::SetUp();
    ASSERT_EQ(run("--format c --storage calib --out " + q(dir_ / "demo_calib.h")).exit_code, 0);
    ASSERT_EQ(run("--format a2l --out " + q(dir_ / "demo.a2l")).exit_code, 0);
    test::write_text(dir_ / "main.c", kMain);
    test::write_text(dir_ / "other.c", kOther);
  }
  fs::path runtime() const { return test::source_dir() / "src" / "runtime"; }

  // Builds and runs the program, returns its output.
  std::string build_run(const std::string& cc, const std::string& tag, const std::string& extra = "") {
    const std::string flags = "-std=c99 -Wall -Wextra -Werror -pedantic " + extra + " -I" + q(dir_.path()) + " -I" + q(runtime());
    const fs::path exe = dir_ / ("prog_" + tag);
    const std::string cmd = shell_quote(cc) + " " + flags + " -c " + q(dir_ / "main.c") + " -o " + q(dir_ / (tag + "_main.o")) +
                            " && " + shell_quote(cc) + " " + flags + " -c " + q(dir_ / "other.c") + " -o " +
                            q(dir_ / (tag + "_other.o")) + " && " + shell_quote(cc) + " -std=c99 -Wall -Wextra -Werror -pedantic -c " +
                            q(runtime() / "cf_lut.c") + " -o " + q(dir_ / (tag + "_lut.o")) + " && " + shell_quote(cc) + " " +
                            q(dir_ / (tag + "_main.o")) + " " + q(dir_ / (tag + "_other.o")) + " " + q(dir_ / (tag + "_lut.o")) +
                            " -o " + q(exe) + " -lm";
    const auto b = run_shell(cmd);
    EXPECT_EQ(b.exit_code, 0) << cmd << "\n" << b.err;
    EXPECT_EQ(b.err, "") << "warnings: " << cmd;
    const auto r = run_shell(q(exe));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  }

  // Decodes each record with the A2L description and compares with the table.
  void check_against_a2l(const std::string& out) {
    const A2lModel m = parse_a2l(test::read_text(dir_ / "demo.a2l"));
    std::istringstream in(out);
    std::map<std::string, std::vector<unsigned char>> records;
    std::string name, hex;
    while (in >> name >> hex && name != "lookup") {
      std::vector<unsigned char> b;
      for (std::size_t k = 0; k + 1 < hex.size(); k += 2) b.push_back(static_cast<unsigned char>(std::stoi(hex.substr(k, 2), nullptr, 16)));
      records[name] = b;
    }
    ASSERT_EQ(records.size(), set_.tables.size()) << out;
    for (const Table& t : set_.tables) {
      SCOPED_TRACE(t.name);
      const std::string sym = ecu::symbol(set_, t);
      ASSERT_EQ(m.chars.count(sym), 1u);
      const A2lChar& c = m.chars.at(sym);
      const auto& layout = m.layouts.at(c.layout);
      const auto& bytes = records.at(sym);
      // Walk the record in RECORD_LAYOUT position order.
      auto items = layout;
      std::sort(items.begin(), items.end());
      std::size_t at = 0;
      std::vector<float> x, y, v;
      const std::size_t nx = c.axis_points.empty() ? 1 : c.axis_points[0];
      const std::size_t ny = c.axis_points.size() < 2 ? 1 : c.axis_points[1];
      for (const auto& [pos, kind] : items) {
        std::vector<float>* dst = kind == "AXIS_PTS_X" ? &x : kind == "AXIS_PTS_Y" ? &y : &v;
        const std::size_t n = kind == "AXIS_PTS_X" ? nx : kind == "AXIS_PTS_Y" ? ny : nx * ny;
        for (std::size_t k = 0; k < n; ++k) dst->push_back(f32(bytes, at++));
        if (kind == "FNC_VALUES ROW_DIR" && ny > 1) {
          // ROW_DIR: X fastest -> value(iy, ix) = v[iy * nx + ix], which is TableSet order.
          EXPECT_EQ(c.type, "MAP");
        }
      }
      EXPECT_EQ(at * 4, bytes.size()) << "record size differs from the A2L layout";
      EXPECT_EQ(v, floats(t.values));
      if (t.axes.size() == 2) {
        EXPECT_EQ(c.type, "MAP");
        EXPECT_EQ(x, floats(t.axes[1].breakpoints));
        EXPECT_EQ(y, floats(t.axes[0].breakpoints));
      } else if (t.axes.size() == 1) {
        EXPECT_EQ(c.type, "CURVE");
        EXPECT_EQ(x, floats(t.axes[0].breakpoints));
      } else {
        EXPECT_EQ(c.type, "VALUE");
      }
    }
    // Lookups through the records (row 1, column 2 of the map; the curve at 0.1 degC).
    const auto l = out.find("lookup ");
    ASSERT_NE(l, std::string::npos);
    std::istringstream li(out.substr(l + 7));
    double a = 0, b = 0;
    li >> a >> b;
    // Float interpolation at a breakpoint: the stored value to a few ulp.
    const double ea = static_cast<float>(set_.tables[0].at(1, 2)), eb = static_cast<float>(set_.tables[1].at(1));
    CF_EXPECT_CLOSE(a, ea, 4 * 1.2e-7 * std::abs(ea));
    CF_EXPECT_CLOSE(b, eb, 4 * 1.2e-7 * std::abs(eb));
  }
};

TEST_F(CalibHeader, GccAndClangC99RecordsMatchTheA2l) {
  int built = 0;
  for (const std::string cc : {"/usr/bin/gcc", "/usr/bin/clang"}) {
    if (!fs::exists(cc)) continue;
    SCOPED_TRACE(cc);
    check_against_a2l(build_run(cc, fs::path(cc).filename().string()));
    ++built;
  }
  if (built == 0) check_against_a2l(build_run(CF_C_COMPILER, "cc"));
}

TEST_F(CalibHeader, RecordsLiveInTheNamedSectionWhichTheUserCanRedefine) {
  if (!fs::exists("/usr/bin/readelf")) GTEST_SKIP() << "readelf (binutils) not installed";
  const std::string cc = CF_C_COMPILER;
  const std::string flags = "-std=c99 -Wall -Wextra -Werror -pedantic -I" + q(dir_.path()) + " -I" + q(runtime());
  auto sections = [&](const std::string& extra, const std::string& obj) {
    const auto b = run_shell(shell_quote(cc) + " " + flags + " " + extra + " -c " + q(dir_ / "main.c") + " -o " + q(dir_ / obj));
    EXPECT_EQ(b.exit_code, 0) << b.err;
    return run_shell("/usr/bin/readelf -S -W " + q(dir_ / obj)).out;
  };
  EXPECT_NE(sections("", "a.o").find(".cf_calib"), std::string::npos);
  const std::string s = sections("'-DCF_CALIB_SECTION=__attribute__((section(\".my_caldata\")))'", "b.o");
  EXPECT_NE(s.find(".my_caldata"), std::string::npos) << s;
  EXPECT_EQ(s.find(".cf_calib"), std::string::npos) << s;
}

// ---- bad input -----------------------------------------------------------------

struct H5Edit {
  hid_t f;
  explicit H5Edit(const fs::path& p) : f(H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)) {}
  ~H5Edit() { H5Fclose(f); }
};

class ExportBadInput : public ExportFormats {
 protected:
  // Runs an export of the edited file: exit 1, one line naming `expected`, no output.
  void expect_rejected(const std::string& expected, const std::string& args = "--format dcm") {
    const auto r = run(args + " --out " + q(dir_ / "out.x"));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("HDF5-DIAG"), std::string::npos) << r.err;
    EXPECT_EQ(dir_entries(dir_.path()), std::vector<std::string>{"in.h5"});
  }
  void write_doubles(const char* path, const std::vector<double>& v) {
    H5Edit e(dir_ / "in.h5");
    const hid_t ds = H5Dopen2(e.f, path, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    H5Dclose(ds);
  }
};

TEST_F(ExportBadInput, MissingDataset) {
  {
    H5Edit e(dir_ / "in.h5");
    ASSERT_GE(H5Ldelete(e.f, "/demo/derate_pct", H5P_DEFAULT), 0);
  }
  expect_rejected("in.h5");
}

TEST_F(ExportBadInput, WrongDims) {
  {
    H5Edit e(dir_ / "in.h5");
    ASSERT_GE(H5Ldelete(e.f, "/demo/torque_Nm", H5P_DEFAULT), 0);
    const hsize_t dims[2] = {5, 3};  // transposed
    const hid_t sp = H5Screate_simple(2, dims, nullptr);
    const hid_t ds = H5Dcreate2(e.f, "/demo/torque_Nm", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    const std::vector<double> v(15, 1.0);
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(ds);
    H5Sclose(sp);
  }
  expect_rejected("torque_Nm");
}

TEST_F(ExportBadInput, NanValue) {
  std::vector<double> v = set_.tables[0].values;
  v[7] = NAN;
  write_doubles("/demo/torque_Nm", v);
  expect_rejected("finite", "--format a2l");
}

TEST_F(ExportBadInput, AxisNotIncreasing) {
  write_doubles("/demo/speed_rpm", {-100, 0, 250.25, 100, 7300});
  expect_rejected("strictly increasing", "--format cdfx");
}

TEST_F(ExportBadInput, FailedChecksum) {
  // Flip a byte inside the raw data chunk of the map (Fletcher-32 protected).
  haddr_t addr = HADDR_UNDEF;
  {
    const hid_t f = H5Fopen((dir_ / "in.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t ds = H5Dopen2(f, "/demo/torque_Nm", H5P_DEFAULT);
    const hid_t sp = H5Dget_space(ds);
    hsize_t origin[2];
    unsigned mask = 0;
    hsize_t size = 0;
    ASSERT_GE(H5Dget_chunk_info(ds, sp, 0, origin, &mask, &addr, &size), 0);
    H5Sclose(sp);
    H5Dclose(ds);
    H5Fclose(f);
  }
  {
    std::fstream io(dir_ / "in.h5", std::ios::in | std::ios::out | std::ios::binary);
    io.seekg(static_cast<std::streamoff>(addr + 8 * 6 + 2));
    char c = 0;
    io.read(&c, 1);
    c = static_cast<char>(c ^ 0x20);
    io.seekp(static_cast<std::streamoff>(addr + 8 * 6 + 2));
    io.write(&c, 1);
  }
  expect_rejected("checksum mismatch", "--format c");
}

TEST_F(ExportBadInput, OneSetFormatsNeedSetWithSeveralSets) {
  TableSet other = demo_set();
  other.name = "other";
  write_h5(dir_ / "in.h5", std::vector<TableSet>{set_, other});
  for (const char* f : {"dcm", "a2l", "cdfx"}) {
    SCOPED_TRACE(f);
    expect_rejected("holds 2 table sets (demo, other); a " + std::string(f) + " file holds one: pick it with --set",
                    std::string("--format ") + f);
  }
  const auto r = run("--format dcm --set other --out " + q(dir_ / "o.dcm"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::read_text(dir_ / "o.dcm"), dcm_text(other));
}

TEST_F(ExportBadInput, SelectionThatLeavesNoTable) {
  TableSet unmarked = demo_set();
  for (Table& t : unmarked.tables) t.attributes.clear();
  write_h5(dir_ / "in.h5", unmarked);
  const std::string hint = "--tables: table set demo marks no table for the ECU (attribute ecu = yes): --tables "
                           "computed or all exports its other tables";
  for (const char* f : {"dcm", "a2l", "cdfx", "c"}) expect_rejected(hint, std::string("--format ") + f);
  expect_rejected(hint, "--format csv --tables ecu");
  // In a file of several sets (c and csv take them all) the one without ECU tables is named.
  unmarked.name = "other";
  write_h5(dir_ / "in.h5", std::vector<TableSet>{set_, unmarked});
  expect_rejected("--tables: table set other marks no table for the ECU", "--format c");
  TableSet plant_only = demo_set();
  for (Table& t : plant_only.tables) t.attributes = {{"plant", "yes"}};
  write_h5(dir_ / "in.h5", plant_only);
  expect_rejected("--tables: table set demo holds only plant tables: --tables all exports them", "--format csv");
}

TEST_F(ExportBadInput, UnknownFormatAndStorageMisuse) {
  expect_rejected("--tables: tables = everything: must be one of ecu, computed, all", "--format dcm --tables everything");
  expect_rejected("--format", "--format fll");
  expect_rejected("--storage", "--format csv --storage calib");
  expect_rejected("--storage", "--format c --storage flash");
}

}  // namespace
}  // namespace cf
