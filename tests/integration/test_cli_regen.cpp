// The real calforge binary: regen build, the main job (determinism against
// the committed tables/), and every bad input of issue 2 (exit 1, one line
// per problem, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>

#include "core/hdf5_io.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;
using test::run_calforge;
using test::shell_quote;

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// A copy of calib/ (configs + components) in a temp folder, to break.
struct CalibCopy {
  test::TempDir dir;
  CalibCopy() { fs::copy(test::calib_dir(), dir.path(), fs::copy_options::recursive); }
  fs::path config() const { return dir / "ev_thesis.toml"; }
  void replace(const fs::path& file, const std::string& from, const std::string& to) const {
    std::string t = test::read_text(file);
    auto pos = t.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    t.replace(pos, from.size(), to);
    test::write_text(file, t);
  }
};

TEST(CliRegen, BuildWritesTablesAndHeader) {
  test::TempDir out;
  auto r = run_calforge("regen build --config " + shell_quote((test::calib_dir() / "ev_thesis.toml").string()) +
                        " --out " + shell_quote(out.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tau* range: 0 .. 255 N*m"), std::string::npos) << r.out;
  TableSet set = read_h5_single(out / "ev_thesis.h5");
  EXPECT_EQ(set.name, "ev_thesis");
  EXPECT_EQ(set.table("regen_torque_opt_Nm").values.size(), 21u * 171u);
  EXPECT_EQ(set.provenance.config_name, "ev_thesis.toml");
  EXPECT_EQ(set.provenance.inputs.size(), 3u);  // config + motor map + cells
  EXPECT_TRUE(fs::exists(out / "ev_thesis.h"));
  // Only the final files, no temporaries left behind.
  std::size_t n = 0;
  for (auto& e : fs::directory_iterator(out.path())) n += e.is_regular_file();
  EXPECT_EQ(n, 4u);  // .h5 (with the plant), .h, _summary.txt, _plant.h
  EXPECT_TRUE(fs::exists(out / "ev_thesis_plant.h"));
  EXPECT_NO_THROW(set.table("plant_vehicle_mass_kg"));  // calforge-rt's plant travels in the file
}

TEST(CliRun, MainJobMatchesCommittedTablesByteForByte) {
  test::TempDir a, b;
  // The HTML report step (scripts/report.py) is not what this compares and costs
  // seconds per run under the sanitizers; tests/integration/test_report.cpp covers it.
  ::setenv("CALFORGE_NO_REPORT", "1", 1);
  // The scooter's tuned fuzzy system is reused from its committed FLL (a tune
  // under the sanitizers is far too slow); scripts/test.sh runs the real tune
  // once in Release and compares all of tables/.
  std::string tuned = " --tuned-fuzzy";
  for (const char* f : {"scooter_paper_fuzzy.fll", "scooter_paper_fuzzy_state.fll", "scooter_rex_fuzzy.fll",
                        "scooter_rex_fuzzy_state.fll"})
    tuned += " " + shell_quote((test::source_dir() / "tables" / f).string());
  auto r1 = run_calforge("run --out " + shell_quote(a.path().string()) + tuned);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  // The second run asks for progress lines (stderr is a pipe here): they go
  // to stderr only, so the outputs must still be the same bytes.
  auto r2 = run_calforge("run --progress --out " + shell_quote(b.path().string()) + tuned);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  ::unsetenv("CALFORGE_NO_REPORT");
  EXPECT_EQ(r1.err.find("run: "), std::string::npos) << "progress off a terminal without --progress:\n" << r1.err;
  EXPECT_NE(r2.err.find("run: 7/7, "), std::string::npos) << r2.err;
  EXPECT_NE(r2.err.find("study ev_mass_charge.toml: 12/12, "), std::string::npos) << r2.err;
  for (const char* f : {"ev_thesis.h", "ev_thesis_summary.txt", "scooter_rex.h", "scooter_rex_summary.txt",
                        "scooter_rex_experiments.json", "ev_thesis_experiments.json", "ev_thesis_experiments.txt",
                        "ev_realistic.h", "ev_realistic_summary.txt", "ev_realistic_experiments.json",
                        "ev_realistic_experiments.txt", "ev_thesis_plant.h", "ev_realistic_plant.h",
                        // ECU exports (export/ecu_exports.hpp) of every set
                        "ev_thesis.dcm", "ev_thesis.a2l", "ev_thesis.cdfx", "ev_thesis_calib.h", "ev_thesis.csv",
                        "ev_realistic.dcm", "ev_realistic.a2l", "ev_realistic.cdfx", "ev_realistic_calib.h",
                        "ev_realistic.csv", "scooter_rex.dcm", "scooter_rex.a2l", "scooter_rex.cdfx",
                        "scooter_rex_calib.h", "scooter_rex.csv",
                        // the tuned scooter fuzzy system, its exports and the strategy comparison (issue 6)
                        "scooter_rex_fuzzy.h", "scooter_rex_fuzzy.fll", "scooter_rex_fuzzy.fis",
                        "scooter_rex_fuzzy_default.fll", "scooter_rex_fuzzy_default.fis", "scooter_rex_comparison.txt",
                        "scooter_rex_comparison.json", "scooter_rex_fuzzy_plant.h",
                        // the paper's plant (SPEC B.5), the same outputs
                        "scooter_paper.h", "scooter_paper_summary.txt", "scooter_paper_experiments.json",
                        "scooter_paper.dcm", "scooter_paper.a2l", "scooter_paper.cdfx", "scooter_paper_calib.h",
                        "scooter_paper.csv", "scooter_paper_fuzzy.h", "scooter_paper_fuzzy.fll",
                        "scooter_paper_fuzzy.fis", "scooter_paper_fuzzy_default.fll", "scooter_paper_fuzzy_default.fis",
                        "scooter_paper_comparison.txt", "scooter_paper_comparison.json", "scooter_paper_fuzzy_plant.h",
                        // the stateful manager as one fuzzy engine (SPEC C.2)
                        "scooter_paper_fuzzy_state.fll", "scooter_paper_fuzzy_state.fis",
                        "scooter_rex_fuzzy_state.fll", "scooter_rex_fuzzy_state.fis",
                        "scooter_paper_fuzzy_state_default.fll", "scooter_paper_fuzzy_state_default.fis",
                        "scooter_rex_fuzzy_state_default.fll", "scooter_rex_fuzzy_state_default.fis",
                        // the shipped example studies (calib/studies/)
                        "ev_mass_charge.csv", "scooter_battery_grade.csv"}) {
    SCOPED_TRACE(f);
    const std::string text = test::read_text(a / f);
    EXPECT_EQ(text, test::read_text(b / f));
    // The committed text outputs are what the code produces now. To refresh
    // them after a deliberate model change: scripts/run.sh (then review the diff).
    EXPECT_EQ(text, test::read_text(test::source_dir() / "tables" / f))
        << "tables/" << f << " is stale: run scripts/run.sh and commit the diff";
  }
  // `calforge export` of a written table file, with its default --tables,
  // gives the files the main job wrote beside it: the ECU formats hold the
  // ECU's tables, the CSV all but the calforge-rt plant.
  for (const char* set : {"ev_thesis", "scooter_rex"}) {
    struct Case {
      std::string args, file;
    };
    const std::string s = set;
    for (const Case& c : {Case{"--format dcm", s + ".dcm"}, Case{"--format a2l", s + ".a2l"},
                          Case{"--format cdfx", s + ".cdfx"}, Case{"--format csv", s + ".csv"},
                          Case{"--format c", s + ".h"}, Case{"--format c --storage calib", s + "_calib.h"}}) {
      SCOPED_TRACE(c.file);
      const fs::path out = a / ("export_" + c.file);
      const auto e = run_calforge("export --in " + shell_quote((a / (s + ".h5")).string()) + " " + c.args +
                                  " --out " + shell_quote(out.string()));
      ASSERT_EQ(e.exit_code, 0) << e.err;
      EXPECT_EQ(test::read_text(out), test::read_text(a / c.file));
    }
  }
  // The HDF5 file is deterministic too (same inputs, same bytes).
  EXPECT_EQ(test::read_text(a / "ev_thesis.h5"), test::read_text(b / "ev_thesis.h5"));
  EXPECT_EQ(test::read_text(a / "scooter_rex.h5"), test::read_text(b / "scooter_rex.h5"));
  EXPECT_EQ(test::read_text(a / "ev_mass_charge.h5"), test::read_text(b / "ev_mass_charge.h5"));
  EXPECT_FALSE(std::filesystem::exists(a / "ev_mass_charge.cases")) << "the main job removes a finished study's journal";
  EXPECT_EQ(test::read_text(a / "scooter_battery_grade.h5"), test::read_text(b / "scooter_battery_grade.h5"));
}

struct BadInput {
  std::string name;
  std::function<void(const CalibCopy&)> mutate;
  std::string expected;  // regex on stderr
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsOneWithOneLinePerProblemAndWritesNothing) {
  CalibCopy calib;
  GetParam().mutate(calib);
  test::TempDir out;
  const fs::path outdir = out / "tables";
  auto r = run_calforge("regen build --config " + shell_quote(calib.config().string()) + " --out " +
                        shell_quote(outdir.string()));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(GetParam().expected))) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(outdir)) << "output written despite the error";
  // validate reports the same problem.
  auto v = run_calforge("validate " + shell_quote(calib.config().string()));
  EXPECT_EQ(v.exit_code, 1);
  EXPECT_TRUE(std::regex_search(v.err, std::regex(GetParam().expected))) << v.err;
}

INSTANTIATE_TEST_SUITE_P(
    Issue2, CliBadInput,
    ::testing::Values(
        BadInput{"misspelt_key", [](const CalibCopy& c) { c.replace(c.config(), "mass_kg = 1400.0", "mas_kg = 1400.0"); },
                 "ev_thesis\\.toml:[0-9]+:1: vehicle\\.mas_kg: unknown key; did you mean vehicle\\.mass_kg\\?"},
        BadInput{"unknown_key", [](const CalibCopy& c) { c.replace(c.config(), "[drivetrain]", "[drivetrain]\nturbo = true"); },
                 "ev_thesis\\.toml:[0-9]+:1: drivetrain\\.turbo: unknown key"},
        BadInput{"wrong_type", [](const CalibCopy& c) { c.replace(c.config(), "cells_series = 96", "cells_series = \"96\""); },
                 "ev_thesis\\.toml:[0-9]+:16: battery\\.cells_series = \"96\": must be an integer"},
        BadInput{"negative_mass", [](const CalibCopy& c) { c.replace(c.config(), "mass_kg = 1400.0", "mass_kg = -1400.0"); },
                 "ev_thesis\\.toml:[0-9]+:11: vehicle\\.mass_kg = -1400: must be > 0"},
        BadInput{"nan", [](const CalibCopy& c) { c.replace(c.config(), "drag_coefficient = 0.4", "drag_coefficient = nan"); },
                 "vehicle\\.drag_coefficient = nan: must be finite"},
        BadInput{"missing_component", [](const CalibCopy& c) { fs::remove(c.dir / "components/motor_pm49_honda.toml"); },
                 "ev_thesis\\.toml:[0-9]+:7: motor\\.map = \"components/motor_pm49_honda\\.toml\": file not found"},
        BadInput{"non_increasing_axis",
                 [](const CalibCopy& c) {
                   c.replace(c.dir / "components/motor_pm49_honda.toml", "1500.0, 2000.0, 2500.0", "1500.0, 1500.0, 2500.0");
                 },
                 "motor_pm49_honda\\.toml:[0-9]+:[0-9]+: grid\\.speed_rpm: .*strictly increasing"},
        BadInput{"missing_key", [](const CalibCopy& c) { c.replace(c.config(), "gear_ratio = 7.5", ""); },
                 "drivetrain\\.gear_ratio: missing required key"}),
    [](const auto& info) { return info.param.name; });

TEST(CliBadInput, SeveralProblemsAllReported) {
  CalibCopy c;
  c.replace(c.config(), "mass_kg = 1400.0", "mass_kg = -1.0");
  c.replace(c.config(), "gear_ratio = 7.5", "gear_ratio = \"high\"");
  c.replace(c.config(), "cells_parallel = 10", "cells_paralel = 10");
  auto r = run_calforge("regen build --config " + shell_quote(c.config().string()) + " --out " +
                        shell_quote((c.dir / "out").string()));
  EXPECT_EQ(r.exit_code, 1);
  // negative mass, wrong type, misspelt key, and the now-missing cells_parallel.
  EXPECT_EQ(lines(r.err), 4u) << r.err;
}

TEST(CliBadInput, UnwritableOutputFolder) {
  test::TempDir dir;
  test::write_text(dir / "a_file", "x");
  auto r = run_calforge("regen build --config " + shell_quote((test::calib_dir() / "ev_thesis.toml").string()) +
                        " --out " + shell_quote((dir / "a_file" / "sub").string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot create output folder"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  auto r2 = run_calforge("run --out " + shell_quote((dir / "a_file").string()));
  EXPECT_EQ(r2.exit_code, 1) << r2.err;
  EXPECT_NE(r2.err.find("not a folder"), std::string::npos) << r2.err;
}

TEST(CliBadInput, BadCycleFilesViaValidate) {
  test::TempDir dir;
  struct Case {
    const char* text;
    const char* expected;
  } cases[] = {
      {"time_s,speed_kmh\n0,0\n2,5\n1,3\n", "bad\\.csv:4:1: .*strictly increasing"},
      {"time_s,speed_kmh\n0,0\n1,-5\n", "bad\\.csv:3:3: .*-5.*>= 0"},
      {"time_s,speed_kmh\n0,0\n1,abc\n", "bad\\.csv:3:3: .*abc.*not a number"},
      {"0,0\n1,5\n", "bad\\.csv:1:.*header"},
  };
  for (const auto& c : cases) {
    test::write_text(dir / "bad.csv", c.text);
    auto r = run_calforge("validate " + shell_quote((dir / "bad.csv").string()));
    EXPECT_EQ(r.exit_code, 1) << c.text;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(c.expected))) << c.text << " -> " << r.err;
  }
}

TEST(CliValidate, ShippedFilesAreValid) {
  for (const char* f : {"ev_thesis.toml", "components/motor_pm49_honda.toml", "components/battery_li7_saft6ah.toml",
                        "components/engine_si41_geo1l.toml", "cycles/ftp75.csv"}) {
    auto r = run_calforge("validate " + shell_quote((test::calib_dir() / f).string()));
    EXPECT_EQ(r.exit_code, 0) << f << ": " << r.err;
    EXPECT_NE(r.out.find(": ok ("), std::string::npos) << r.out;
  }
}

// Issue 22 item 4: the build's memory estimate is checked before the sweep,
// and a large grid shows its progress.
TEST(CliRegenLimits, RefusedOverTheMemoryBoundBeforeAnyWork) {
  test::TempDir out;
  auto r = run_calforge("regen build --config " + shell_quote((test::calib_dir() / "ev_thesis.toml").string()) +
                        " --max-memory-GB 0.001 --out " + shell_quote((out / "t").string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("ev_thesis.toml: regen build (smooth) needs about "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("motor P_e table (171 speeds x 511 torques x 8 B)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("over the bound of 1 MB (--max-memory-GB)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "t"));
  // The same build under a bound it fits: runs.
  r = run_calforge("regen build --quiet --config " + shell_quote((test::calib_dir() / "ev_thesis.toml").string()) +
                   " --max-memory-GB 0.1 --out " + shell_quote((out / "t").string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliRegenLimits, LargeGridShowsProgressLines) {
  // 5 SOC x 851 speeds x 25501 torques = 1.09e8 points (over the progress
  // threshold of 1e8), cheap to sweep: every SOC is above soc_max_regen, so
  // each cell evaluates tau = 0 only (the motor table is still 2.2e7 points).
  CalibCopy calib;
  calib.replace(calib.config(), "soc_min_pct = 0.0", "soc_min_pct = 96.0");
  calib.replace(calib.config(), "soc_step_pct = 5.0", "soc_step_pct = 1.0");
  calib.replace(calib.config(), "speed_step_rpm = 50.0", "speed_step_rpm = 10.0");
  calib.replace(calib.config(), "torque_step_Nm = 0.5", "torque_step_Nm = 0.01");
  test::TempDir out;
  auto r = run_calforge("regen build --quiet --progress --config " + shell_quote(calib.config().string()) +
                        " --out " + shell_quote(out.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 5 x 851 = 4255 cells in blocks of 32: 133 blocks; the last line is the end.
  EXPECT_NE(r.err.find("regen sweep (blocks of 32 cells): 133/133"), std::string::npos) << r.err;
  // The shipped grid (1.8e6 points) stays silent even with --progress.
  r = run_calforge("regen build --quiet --progress --config " +
                   shell_quote((test::calib_dir() / "ev_thesis.toml").string()) + " --out " +
                   shell_quote((out / "s").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

}  // namespace
}  // namespace cf

namespace cf {
namespace {

// Issue 4: the three methods from the command line, and infeasible settings.
TEST(CliRegenMethods, RefinedAndSmoothBuildAndReport) {
  for (const char* method : {"refined", "smooth"}) {
    SCOPED_TRACE(method);
    test::TempDir out;
    auto r = run_calforge(std::string("regen build --method ") + method + " --config " +
                          shell_quote((test::calib_dir() / "ev_thesis.toml").string()) + " --out " +
                          shell_quote(out.path().string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find(std::string("method: ") + method), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("refined cells that kept the grid value: 0"), std::string::npos) << r.out;
    EXPECT_TRUE(r.err.empty()) << "solver output must be captured: " << r.err;
    TableSet set = read_h5_single(out / "ev_thesis.h5");
    EXPECT_EQ(set.provenance.settings.at("regen.method"), method);
    EXPECT_NE(set.find("regen_torque_grid_Nm"), nullptr);  // the grid table kept beside it
    EXPECT_EQ(set.table("regen_torque_opt_Nm").attributes.at("method"), method);
  }
}

TEST(CliRegenMethods, InfeasibleSettingsExitOne) {
  struct Case {
    const char* from;
    const char* to;
    const char* expected;
  } cases[] = {
      {"charge_current_max_A = 150.0", "charge_current_max_A = 0.0", "battery.charge_current_max_A = 0: must be > 0"},
      {"cell_voltage_max_V = 3.9 ", "cell_voltage_max_V = 3.0 ", "no regen is possible"},
      {"torque_step_Nm = 0.5", "torque_step_Nm = 0.0", "regen.torque_step_Nm = 0: must be > 0"},
      {"torque_step_Nm = 0.5", "torque_step_Nm = 300.0", "regen.torque_step_Nm = 300: larger than the torque range"},
      {"speed_step_rpm = 50.0", "speed_step_rpm = 0.01", "exceeds the bound"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.to);
    CalibCopy calib;
    calib.replace(calib.config(), c.from, c.to);
    test::TempDir out;
    auto r = run_calforge("regen build --method grid --config " + shell_quote(calib.config().string()) + " --out " +
                          shell_quote((out / "t").string()));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "t"));
  }
}
}  // namespace
}  // namespace cf
