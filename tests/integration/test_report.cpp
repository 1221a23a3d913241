// scripts/report.py, the offline HTML report of calforge run: built from fresh
// outputs (an EV regen table and trace made by calforge here, the committed
// text tables, small HDF5 files in calforge's layouts for what a clean clone
// lacks: see report_inputs.py), checked to be well-formed, self-contained,
// complete (every figure drawn or visibly skipped) and byte-identical when run
// twice. Skipped when no python3 with matplotlib, h5py and numpy is found
// ($CALFORGE_PYTHON, python3, /usr/bin/python3: the same search as calforge run).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace fs = std::filesystem;
using cf::test::run_calforge;
using cf::test::run_shell;
using cf::test::shell_quote;

namespace {

const fs::path kScript = cf::test::source_dir() / "scripts" / "report.py";
const fs::path kInputs = cf::test::source_dir() / "tests" / "integration" / "report_inputs.py";
const fs::path kCheck = cf::test::source_dir() / "tests" / "integration" / "report_check.py";

// The first interpreter whose `report.py --check` passes, "" when none does.
std::string find_python() {
  std::vector<std::string> candidates;
  if (const char* py = std::getenv("CALFORGE_PYTHON"); py != nullptr && *py != '\0') {
    candidates.emplace_back(py);
  } else {
    candidates = {"python3", "/usr/bin/python3"};
  }
  for (const auto& c : candidates)
    if (run_shell(shell_quote(c) + " " + shell_quote(kScript.string()) + " --check").exit_code == 0) return c;
  return "";
}

cf::test::RunResult python(const std::string& py, const fs::path& script, const std::string& args) {
  return run_shell(shell_quote(py) + " " + shell_quote(script.string()) + " " + args);
}

// Every figure of the page for these outputs: fig id = drawn|skipped.
std::string figures(bool with_realistic) {
  const std::string realistic = with_realistic ? "drawn" : "skipped";
  return "regen-map-ev_thesis=drawn regen-map-ev_realistic=" + realistic +
         " regen-temperature-ev_thesis=skipped regen-temperature-ev_realistic=" + realistic +  // ev_thesis: 2-D
         " ev-trace=drawn ev-experiments-ev_thesis=drawn ev-experiments-ev_realistic=drawn"
         " ev-temperature-ev_thesis=drawn ev-temperature-ev_realistic=drawn"
         " scooter_paper-traces=drawn scooter_paper-traces-zoom=drawn scooter_paper-fuel=drawn"
         " scooter_paper-comparison-fuel=drawn scooter_paper-fuzzy=drawn"
         " scooter_rex-traces=drawn scooter_rex-traces-zoom=drawn scooter_rex-fuel=drawn"
         " scooter_rex-comparison-fuel=drawn"
         " scooter_rex-fuzzy=drawn study-study_small=drawn study-study_tableset=drawn";
}

}  // namespace

TEST(Report, FreshOutputsGiveACompleteSelfContainedDeterministicPage) {
  const std::string py = find_python();
  if (py.empty()) GTEST_SKIP() << "no python3 with matplotlib, h5py and numpy (scripts/install-deps.sh installs them)";
  cf::test::TempDir t;
  // The committed text outputs (summaries, experiment tables) ...
  for (const auto& e : fs::directory_iterator(cf::test::source_dir() / "tables")) {
    const std::string ext = e.path().extension().string();
    if (ext == ".txt" || ext == ".json") fs::copy_file(e.path(), t / e.path().filename().string());
  }
  // ... a fresh regen table of ev_thesis (grid method: quick) and the EV trace over it ...
  const std::string cfg = shell_quote((cf::test::calib_dir() / "ev_thesis.toml").string());
  auto r = run_calforge("regen build --config " + cfg + " --method grid --quiet --out " + shell_quote(t.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path trace = t / "ev_thesis_ftp75_active_trace.h5";
  r = run_calforge("ev simulate --config " + cfg + " --cycle ftp75 --braking active --tables " +
                   shell_quote((t / "ev_thesis.h5").string()) + " --trace " + shell_quote(trace.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // ... and the scooter, tuned-system and study files in calforge's layouts.
  r = python(py, kInputs, shell_quote(t.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // Once with the trace made here, once letting the script run calforge for it: the same page.
  const fs::path a = t / "a.html", b = t / "b.html";
  r = python(py, kScript, "--tables " + shell_quote(t.path().string()) + " --out " + shell_quote(a.string()) +
                              " --ev-trace " + shell_quote(trace.string()));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err.find("report:"), std::string::npos) << r.err;  // no figure lost to an unreadable input
  fs::remove(trace);  // the second run must simulate it itself
  r = python(py, kScript, "--tables " + shell_quote(t.path().string()) + " --out " + shell_quote(b.string()) +
                              " --calib " + shell_quote(cf::test::calib_dir().string()) + " --calforge " +
                              shell_quote(CF_CALFORGE_EXE));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err.find("report:"), std::string::npos) << r.err;

  const std::string page = cf::test::read_text(a);
  EXPECT_EQ(page, cf::test::read_text(b)) << "the report is not deterministic";
  r = python(py, kCheck, shell_quote(a.string()) + " " + figures(false));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  // Units reach the page: axis labels and the strategy table's unit row.
  for (const char* s : {"motor speed (rpm)", "battery SOC (%)", "braking force at wheels (N)", "fuel (g)",
                        "<span class=unit>g</span>", "vehicle.mass_kg (kg)", "tuned (", "DP optimum",
                        "E_reg active / passive (-)", "generating curve alone"})
    EXPECT_NE(page.find(s), std::string::npos) << s;
  // Every committed summary text is on the page.
  EXPECT_NE(page.find("ev_thesis_summary.txt"), std::string::npos);
  EXPECT_NE(page.find("scooter_rex_summary.txt"), std::string::npos);
}

TEST(Report, MissingInputsAreSkippedWithANoteNotACrash) {
  const std::string py = find_python();
  if (py.empty()) GTEST_SKIP() << "no python3 with matplotlib, h5py and numpy (scripts/install-deps.sh installs them)";
  cf::test::TempDir t;
  auto r = python(py, kScript, "--tables " + shell_quote(t.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path page = t / "report.html";
  ASSERT_TRUE(fs::exists(page));
  r = python(py, kCheck, shell_quote(page.string()) +
                             " regen-map-ev_thesis=skipped regen-map-ev_realistic=skipped"
                             " regen-temperature-ev_thesis=skipped regen-temperature-ev_realistic=skipped ev-trace=skipped"
                             " ev-experiments-ev_thesis=skipped ev-experiments-ev_realistic=skipped"
                             " ev-temperature-ev_thesis=skipped ev-temperature-ev_realistic=skipped"
                             " scooter_paper-traces=skipped scooter_paper-traces-zoom=skipped scooter_paper-fuel=skipped"
                             " scooter_paper-comparison-fuel=skipped scooter_paper-fuzzy=skipped"
                             " scooter_rex-traces=skipped scooter_rex-traces-zoom=skipped scooter_rex-fuel=skipped"
                             " scooter_rex-comparison-fuel=skipped"
                             " scooter_rex-fuzzy=skipped study=skipped");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(cf::test::read_text(page).find("No summary text files"), std::string::npos);
}

TEST(Report, NotAFolderIsExitTwoAndWritesNothing) {
  const std::string py = find_python();
  if (py.empty()) GTEST_SKIP() << "no python3 with matplotlib, h5py and numpy (scripts/install-deps.sh installs them)";
  cf::test::TempDir t;
  auto r = python(py, kScript, "--tables " + shell_quote((t / "absent").string()) + " --out " +
                                   shell_quote((t / "r.html").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is not a folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(t / "r.html"));
}
