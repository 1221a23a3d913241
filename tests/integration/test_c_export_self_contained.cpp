// The C export compiles on its own (issue 17): the folder `calforge run` writes
// (the committed tables/, which the main-job check keeps byte for byte equal to
// it) and the folder `calforge export --format c` writes are each copied ALONE
// into a fresh directory and compiled with only that directory on the include
// path: gcc and clang -std=c99 -pedantic -Wall -Wextra -Werror (linked and
// run), and arm-none-eabi-gcc for a Cortex-M4F (compiled). One translation
// unit includes every static header, another defines and includes every
// calibratable one; both link against the cf_lut.c written beside them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "core/hdf5_io.hpp"
#include "core/table_set.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;
using test::run_shell;
using test::shell_quote;

std::string q(const fs::path& p) { return shell_quote(p.string()); }

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return s;
}

// Copies the .h and .c files of `from` (nothing else) into `to`.
void copy_sources(const fs::path& from, const fs::path& to) {
  for (const auto& e : fs::directory_iterator(from)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".h" || ext == ".c") fs::copy_file(e.path(), to / e.path().filename());
  }
}

// Writes all_static.c (every header but the _calib.h ones, and main) and
// all_calib.c (every _calib.h with its <SET>_CALIB_DEFINE) into `dir`.
void write_programs(const fs::path& dir) {
  std::vector<std::string> headers;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (e.path().extension() == ".h" && n.rfind("cf_", 0) != 0) headers.push_back(n);
  }
  std::sort(headers.begin(), headers.end());
  ASSERT_FALSE(headers.empty());
  std::string st, cal;
  std::size_t n_calib = 0;
  for (const std::string& h : headers) {
    const bool calib = h.size() > 8 && h.compare(h.size() - 8, 8, "_calib.h") == 0;
    if (calib) {
      cal += "#define " + upper(h.substr(0, h.size() - 8)) + "_CALIB_DEFINE\n#include \"" + h + "\"\n";
      ++n_calib;
    } else {
      st += "#include \"" + h + "\"\n";
    }
  }
  ASSERT_GT(n_calib, 0u);
  st += "int main(void);\nint main(void) { return cf_lut1((const float *)0, 0u, (const float *)0, 0.0f) == 0.0f ? 0 : 1; }\n";
  cal += "int cf_calib_probe(void);\nint cf_calib_probe(void) { return 0; }\n";
  test::write_text(dir / "all_static.c", st);
  test::write_text(dir / "all_calib.c", cal);
}

// Compiles the folder alone: only `-I dir`, nothing of the source tree.
void compile_alone(const fs::path& dir) {
  write_programs(dir);
  const std::string strict = " -std=c99 -pedantic -Wall -Wextra -Werror -I" + q(dir) + " ";
  const std::string srcs = q(dir / "all_static.c") + " " + q(dir / "all_calib.c") + " " + q(dir / "cf_lut.c");
  int compilers = 0;
  for (const char* cc : {"/usr/bin/gcc", "/usr/bin/clang"}) {
    if (!fs::exists(cc)) continue;
    ++compilers;
    SCOPED_TRACE(cc);
    const fs::path exe = dir / ("prog_" + fs::path(cc).filename().string());
    const std::string cmd = std::string(cc) + strict + srcs + " -lm -o " + q(exe);
    const auto r = run_shell(cmd);
    ASSERT_EQ(r.exit_code, 0) << cmd << "\n" << r.err;
    EXPECT_EQ(r.err, "") << cmd;
    EXPECT_EQ(run_shell(q(exe)).exit_code, 0);
  }
  EXPECT_EQ(compilers, 2) << "gcc and clang are both expected (scripts/install-deps.sh)";
  if (!fs::exists("/usr/bin/arm-none-eabi-gcc")) {
    ADD_FAILURE() << "arm-none-eabi-gcc not installed (scripts/install-deps.sh)";
    return;
  }
  for (const char* tu : {"all_static.c", "all_calib.c", "cf_lut.c"}) {
    SCOPED_TRACE(tu);
    const std::string cmd = "arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Os" +
                            strict + "-c " + q(dir / tu) + " -o " + q(dir / (std::string(tu) + ".o"));
    const auto r = run_shell(cmd);
    ASSERT_EQ(r.exit_code, 0) << cmd << "\n" << r.err;
    EXPECT_EQ(r.err, "") << cmd;
  }
}

TEST(CExportSelfContained, ShippedTablesFolderCompilesAlone) {
  test::TempDir dir;
  copy_sources(test::source_dir() / "tables", dir.path());
  ASSERT_TRUE(fs::exists(dir / "cf_real.h"));
  ASSERT_TRUE(fs::exists(dir / "cf_lut.h"));
  ASSERT_TRUE(fs::exists(dir / "cf_lut.c"));
  compile_alone(dir.path());
}

TEST(CExportSelfContained, ExportFolderCompilesAlone) {
  TableAxis soc{"soc_pct", "%", "state of charge", {0, 50, 100}};
  TableAxis rpm{"speed_rpm", "rpm", "motor speed", {0, 1000, 2000, 4000}};
  TableSet s;
  s.name = "demo";
  s.provenance.tool_version = "0.1.0";
  Table map{"torque_Nm", "N*m", "torque", {soc, rpm}, {}, {{"ecu", "yes"}}};
  for (int k = 0; k < 12; ++k) map.values.push_back(1.5 * k);
  Table curve{"limit_Nm", "N*m", "limit", {rpm}, {1, 2, 3, 4}, {{"ecu", "yes"}}};
  s.tables = {map, curve};
  test::TempDir work, alone;
  write_h5(work / "in.h5", s);
  fs::create_directories(work / "out");
  for (const std::string& args : {"--format c --out " + q(work / "out" / "demo.h"),
                                  "--format c --storage calib --out " + q(work / "out" / "demo_calib.h")}) {
    const auto r = test::run_calforge("export --in " + q(work / "in.h5") + " " + args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  // The export wrote the runtime files the headers include beside them, as in src/runtime.
  for (const char* f : {"cf_real.h", "cf_lut.h", "cf_lut.c"}) {
    ASSERT_TRUE(fs::exists(work / "out" / f)) << f;
    EXPECT_EQ(test::read_text(work / "out" / f), test::read_text(test::source_dir() / "src/runtime" / f)) << f;
  }
  copy_sources(work / "out", alone.path());
  compile_alone(alone.path());
}

}  // namespace
}  // namespace cf
