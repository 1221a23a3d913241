// Faults of issue 22 in the report step of `calforge run`: Ctrl-C (SIGINT)
// during the report ends the job with exit 130, every table kept, the report
// stopped too; kill -9 of calforge does not leave the report running. The
// report is a stand-in script (CALFORGE_SCRIPTS_DIR) that waits until stopped,
// so the tests do not need matplotlib; the main job reuses the shipped tuned
// fuzzy system (no tuning).
#include <gtest/gtest.h>

#include <thread>

#include "core/hdf5_io.hpp"
#include "integration/faults_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;

// report.py stand-in: --check passes; a report run writes its pid to
// <tables>/report-started, waits, and on SIGINT (KeyboardInterrupt) writes
// <tables>/report-interrupted and exits 130.
const char* kStandIn = R"(import os, sys, time
if "--check" in sys.argv:
    sys.exit(0)
out = sys.argv[sys.argv.index("--tables") + 1]
with open(os.path.join(out, "report-started.tmp"), "w") as f:
    f.write(str(os.getpid()))
os.rename(os.path.join(out, "report-started.tmp"), os.path.join(out, "report-started"))
try:
    time.sleep(120)
except KeyboardInterrupt:
    open(os.path.join(out, "report-interrupted"), "w").close()
    sys.exit(130)
)";

struct ReportRun {
  test::TempDir scripts, logs, out;
  test::Child c;
  pid_t report = -1;
  ReportRun() {
    test::write_text(scripts / "report.py", kStandIn);
    c = test::start_calforge({"run", "--out", out.path().string(), "--tuned-fuzzy",
                              (test::source_dir() / "tables" / "scooter_paper_fuzzy.fll").string(),
                              (test::source_dir() / "tables" / "scooter_paper_fuzzy_state.fll").string(),
                              (test::source_dir() / "tables" / "scooter_rex_fuzzy.fll").string(),
                              (test::source_dir() / "tables" / "scooter_rex_fuzzy_state.fll").string()},
                             logs.path(),
                             {"CALFORGE_SCRIPTS_DIR=" + scripts.path().string(), "CALFORGE_PYTHON=python3"});
  }
  // Waits (up to 10 min, the main job comes first) until the report runs.
  bool wait_report() {
    for (int i = 0; i < 6000; ++i) {
      if (fs::exists(out / "report-started")) {
        report = std::stoi(test::read_text(out / "report-started"));
        return true;
      }
      int st = 0;
      if (::waitpid(c.pid, &st, WNOHANG) != 0) {  // ended (or not our child): no report to wait for
        c.pid = -1;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  bool report_alive_after(std::chrono::seconds limit) const {
    const auto end = std::chrono::steady_clock::now() + limit;
    do {  // at least once
      if (::kill(report, 0) != 0) return false;
      // An orphan that ended stays a zombie until some reaper waits for it.
      const std::string stat = test::read_text("/proc/" + std::to_string(report) + "/stat");
      const auto paren = stat.rfind(')');
      if (paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z') return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    } while (std::chrono::steady_clock::now() < end);
    return true;
  }
};

TEST(FaultsSignals, CtrlCDuringTheReportIsExit130WithTheTablesKept) {
  ReportRun run;
  ASSERT_TRUE(run.wait_report()) << test::read_text(run.c.err);
  ::kill(run.c.pid, SIGINT);
  const int st = run.c.wait();
  ASSERT_TRUE(WIFEXITED(st)) << st;
  EXPECT_EQ(WEXITSTATUS(st), 130) << test::read_text(run.c.err);  // was exit 0 ("report failed (exit -1)")
  const std::string err = test::read_text(run.c.err);
  EXPECT_NE(err.find("interrupted: report stopped (SIGINT); every table is written, " + run.out.path().string() +
                     "/report.html is not"),
            std::string::npos)
      << err;
  EXPECT_TRUE(fs::exists(run.out / "report-interrupted"));  // the signal reached the report
  EXPECT_FALSE(run.report_alive_after(std::chrono::seconds(0)));
  EXPECT_NO_THROW(read_h5(run.out / "ev_thesis.h5"));         // the finished tables stay
  EXPECT_NO_THROW(read_h5(run.out / "scooter_rex_fuzzy.h5"));
  EXPECT_TRUE(test::temp_files(run.out.path()).empty());
}

TEST(FaultsSignals, KillNineOfCalforgeStopsTheReport) {
  ReportRun run;
  ASSERT_TRUE(run.wait_report()) << test::read_text(run.c.err);
  ::kill(run.c.pid, SIGKILL);
  run.c.wait();
  EXPECT_FALSE(run.report_alive_after(std::chrono::seconds(10))) << "the report kept running on its own";
  EXPECT_TRUE(fs::exists(run.out / "report-interrupted"));  // stopped by SIGINT (PR_SET_PDEATHSIG)
}

}  // namespace
}  // namespace cf
