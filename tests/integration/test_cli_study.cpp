// calforge study: results independent of --jobs, every bad override reported
// with its case before anything runs, resume after Ctrl-C and after kill -9
// (finished cases kept, outputs identical to an uninterrupted run).
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;
using test::run_calforge;
using test::shell_quote;

// A small study on the thesis car: 2 masses x 2 charge limits, ECE-15 (short).
std::string spec_text(const std::string& extra_param = "", const std::string& cycles = "[\"ece15\"]") {
  return "kind = \"study\"\n"
         "base = " + std::string("\"") + (test::calib_dir() / "ev_thesis.toml").generic_string() + "\"\n"
         "pipeline = \"ev\"\n[ev]\nregen_method = \"grid\"\ncycles = " + cycles + "\nbraking = [\"active\"]\n"
         "[[parameter]]\nkey = \"vehicle.mass_kg\"\nvalues = [1200, 1800]\n"
         "[[parameter]]\nkey = \"battery.charge_current_max_A\"\nfrom = 100\nto = 250\ncount = 2\n" + extra_param;
}

std::size_t journal_entries(const fs::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") ++n;
  return n;
}

TEST(CliStudy, ResultsDoNotDependOnJobsAndTheTableHasEveryColumn) {
  test::TempDir d;
  test::write_text(d / "s.toml", spec_text());
  auto r1 = run_calforge("study --spec " + shell_quote((d / "s.toml").string()) + " --out " +
                         shell_quote((d / "one.h5").string()) + " --jobs 1");
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_NE(r1.out.find("4 cases (4 run, 0 resumed)"), std::string::npos) << r1.out;
  auto r2 = run_calforge("study --spec " + shell_quote((d / "s.toml").string()) + " --out " +
                         shell_quote((d / "two.h5").string()) + " --jobs 2");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(test::read_text(d / "one.h5"), test::read_text(d / "two.h5"));
  const std::string csv = test::read_text(d / "one.csv");
  EXPECT_EQ(csv, test::read_text(d / "two.csv"));
  EXPECT_NE(csv.find("case_id,vehicle_mass_kg,battery_charge_current_max_A,regen_torque_mean_Nm,ece15_active_err_pct,"
                     "ece15_active_e_reg_J,ece15_active_e_dis_J"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("vehicle_mass_kg [kg], battery_charge_current_max_A [A]"), std::string::npos) << csv;
  // Physics sanity across cases: more mass -> more energy to drive ECE-15.
  std::istringstream in(csv);
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("case_id", 0) == 0) continue;
    std::vector<double> row;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][1], 1200);
  EXPECT_EQ(rows[0][2], 100);
  EXPECT_EQ(rows[1][2], 250);
  EXPECT_EQ(rows[2][1], 1800);
  EXPECT_GT(rows[2][6], rows[0][6]) << "E_dis grows with mass";
  // A higher charge limit never lowers the regen table (column 3, the mean torque).
  EXPECT_GE(rows[1][3], rows[0][3]);
}

TEST(CliStudy, BadOverridesAreReportedWithTheirCaseAndNothingRuns) {
  test::TempDir d;
  test::write_text(d / "s.toml", spec_text("[[parameter]]\nkey = \"vehicle.drag_coefficent\"\nvalues = [0.3]\n")
                                     .replace(spec_text().find("[1200, 1800]"), 12, "[-5, 1800]"));
  auto r = run_calforge("study --spec " + shell_quote((d / "s.toml").string()) + " --out " +
                        shell_quote((d / "o.h5").string()));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("case 0 (vehicle.mass_kg = -5, battery.charge_current_max_A = 100, vehicle.drag_coefficent = 0.3)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("vehicle.mass_kg = -5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("drag_coefficent"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "o.h5"));
  EXPECT_FALSE(fs::exists(d / "o.csv"));
  EXPECT_EQ(journal_entries(d / "o.cases"), 0u);
}

// Starts calforge in the background; returns its pid. Its exit code lands in
// rc_file when it ends (through a waiting shell).
pid_t start_background(const std::string& args, const fs::path& pid_file, const fs::path& rc_file) {
  const std::string cmd = "( '" + std::string(CF_CALFORGE_EXE) + "' " + args + " >/dev/null 2>&1 & p=$!; echo $p > " +
                          shell_quote(pid_file.string()) + ".tmp; mv " + shell_quote(pid_file.string()) + ".tmp " +
                          shell_quote(pid_file.string()) + "; wait $p; echo $? > " + shell_quote(rc_file.string()) +
                          " ) >/dev/null 2>&1 &";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fs::exists(pid_file) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return static_cast<pid_t>(std::stol(test::read_text(pid_file)));
}

bool alive(pid_t pid) { return kill(pid, 0) == 0; }

void wait_for(const std::function<bool()>& cond, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!cond() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

// 8 cases, each driving FTP-75, UDDS and HWFET both ways: long enough to be
// stopped in the middle (~0.1 s a case in Release, ~1 s under ASan).
// Reruns an interrupted study (out <stem>.h5, its journal holding `kept`
// cases) and runs it cleanly into c.h5: the rerun resumes exactly those
// cases, and both write the same files.
void expect_rerun_resumes_and_matches_clean(const fs::path& d, const std::string& spec, const std::string& stem,
                                            std::size_t kept) {
  auto r = run_calforge("study --spec " + spec + " --out " + shell_quote((d / (stem + ".h5")).string()) + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(kept) + " resumed"), std::string::npos) << r.out;
  auto clean = run_calforge("study --spec " + spec + " --out " + shell_quote((d / "c.h5").string()) + " --jobs 2");
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  EXPECT_EQ(test::read_text(d / (stem + ".h5")), test::read_text(d / "c.h5"));
  EXPECT_EQ(test::read_text(d / (stem + ".csv")), test::read_text(d / "c.csv"));
}

std::string long_spec() {
  std::string s = spec_text("", "[\"ftp75\", \"udds\", \"hwfet\"]");
  s.replace(s.find("count = 2"), 9, "count = 4");
  s.replace(s.find("braking = [\"active\"]"), 20, "braking = [\"active\", \"passive\"]");
  return s;
}

TEST(CliStudy, KillNineMidStudyKeepsFinishedCasesAndTheRerunMatchesACleanRun) {
  test::TempDir d;
  test::write_text(d / "s.toml", long_spec());
  const std::string spec = shell_quote((d / "s.toml").string());
  const pid_t pid = start_background("study --spec " + spec + " --out " + shell_quote((d / "k.h5").string()) + " --jobs 1",
                                     d / "pid", d / "rc");
  wait_for([&] { return journal_entries(d / "k.cases") >= 1 || !alive(pid); }, 300);
  ASSERT_TRUE(alive(pid)) << "the study ended before it could be killed";
  kill(pid, SIGKILL);
  wait_for([&] { return fs::exists(d / "rc"); }, 30);
  const std::size_t kept = journal_entries(d / "k.cases");
  EXPECT_GE(kept, 1u);
  EXPECT_LT(kept, 8u);
  EXPECT_FALSE(fs::exists(d / "k.h5")) << "no study file before the study finished";
  for (const auto& e : fs::directory_iterator(d / "k.cases")) {
    if (e.path().extension() != ".json") continue;
    EXPECT_NO_THROW({
      const nlohmann::json j = nlohmann::json::parse(test::read_text(e.path()));
      EXPECT_TRUE(j.contains("metrics"));
    }) << e.path();  // whole, never torn
  }
  expect_rerun_resumes_and_matches_clean(d.path(), spec, "k", kept);
}

TEST(CliStudy, CtrlCStopsCleanlyWithExit130AndARunContinues) {
  test::TempDir d;
  test::write_text(d / "s.toml", long_spec());
  const std::string spec = shell_quote((d / "s.toml").string());
  const pid_t pid = start_background("study --spec " + spec + " --out " + shell_quote((d / "i.h5").string()) + " --jobs 1",
                                     d / "pid", d / "rc");
  wait_for([&] { return journal_entries(d / "i.cases") >= 1 || !alive(pid); }, 300);
  ASSERT_TRUE(alive(pid));
  kill(pid, SIGINT);
  wait_for([&] { return fs::exists(d / "rc"); }, 120);
  EXPECT_EQ(test::read_text(d / "rc"), "130\n") << "Ctrl-C exits with 128 + SIGINT";
  EXPECT_FALSE(fs::exists(d / "i.h5"));
  const std::size_t kept = journal_entries(d / "i.cases");
  EXPECT_GE(kept, 1u);
  auto r = run_calforge("study --spec " + spec + " --out " + shell_quote((d / "i.h5").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(kept) + " resumed"), std::string::npos) << r.out;
}

// ---- the scooter pipelines ---------------------------------------------------

// The CSV's rows as numbers, and its column names.
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& column) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == column) return rows.at(row).at(k);
    ADD_FAILURE() << "no column " << column;
    return 0;
  }
};
Csv read_csv(const fs::path& file) {
  Csv c;
  std::istringstream in(test::read_text(file));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ls(line);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    if (c.columns.empty()) {
      c.columns = cells;
      continue;
    }
    std::vector<double> row;
    for (const auto& x : cells) row.push_back(std::stod(x));
    c.rows.push_back(row);
  }
  return c;
}

std::string scooter_spec(const std::string& pipeline, const std::string& set) {
  return "kind = \"study\"\nbase = \"" + (test::calib_dir() / "scooter_rex.toml").generic_string() +
         "\"\npipeline = \"" + pipeline + "\"\n[set]\n\"experiments.hybrid_repeat\" = 3\n\"dp.soc_step_pct\" = 0.2\n" + set +
         "[[parameter]]\nkey = \"experiments.hybrid_grade_pct\"\nvalues = [0.0, 5.0]\n";
}

TEST(CliStudy, EmsCompareGivesEveryStrategysFuelAndItsGapToDp) {
  test::TempDir d;
  test::write_text(d / "s.toml", scooter_spec("ems_compare", ""));
  auto r = run_calforge("study --spec " + shell_quote((d / "s.toml").string()) + " --out " +
                        shell_quote((d / "c.h5").string()) + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = read_csv(d / "c.csv");
  ASSERT_EQ(c.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const double dp = c.at(i, "dp_fuel_corr_g");
    EXPECT_GT(dp, 0);
    for (const char* s : {"electric", "thermostat", "follower", "fuzzy", "ecms"}) {
      SCOPED_TRACE(s);
      // The gap column is the fuel column against DP's. (On a run this short
      // the SOC correction of a strategy that ends off SOC0 can put its
      // corrected fuel below DP's, so no ordering is asserted here.)
      const double fuel = c.at(i, std::string(s) + "_fuel_corr_g");
      CF_EXPECT_CLOSE_REL(c.at(i, std::string(s) + "_gap_to_dp_pct"), 100 * (fuel - dp) / dp, 1e-12);
    }
  }
  // Each case is the same run as `calforge ems simulate` with the same keys
  // on the command line: the overrides reach the model.
  auto sim = run_calforge("ems simulate --config " + shell_quote((test::calib_dir() / "scooter_rex.toml").string()) +
                          " --strategy fuzzy --cycle ece15 --repeat 3 --grade-pct 5 --json");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const double fuel_sim = nlohmann::json::parse(sim.out).at("fuel_soc_corrected_g").get<double>();
  CF_EXPECT_CLOSE_REL(c.at(1, "fuzzy_fuel_corr_g"), fuel_sim, 1e-15);
  // Physics across cases: the 5 % grade needs more fuel than the flat, for DP and for every strategy.
  EXPECT_GT(c.at(1, "dp_fuel_corr_g"), 1.2 * c.at(0, "dp_fuel_corr_g"));
  EXPECT_GT(c.at(1, "fuzzy_fuel_corr_g"), c.at(0, "fuzzy_fuel_corr_g"));
  CF_EXPECT_CLOSE(c.at(0, "distance_km"), c.at(1, "distance_km"), 1e-12);
}

TEST(CliStudy, EmsTuneNeverEndsWorseThanTheConfigsSystemAndStaysAboveDp) {
  test::TempDir d;
  test::write_text(d / "s.toml", scooter_spec("ems_tune", "\"tune.starts\" = 1\n\"tune.global_evaluations\" = 30\n"
                                                          "\"tune.local_evaluations\" = 20\n\"tune.rule_sweeps\" = 0\n"));
  auto r1 = run_calforge("study --spec " + shell_quote((d / "s.toml").string()) + " --out " +
                         shell_quote((d / "t1.h5").string()) + " --jobs 1");
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  auto r2 = run_calforge("study --spec " + shell_quote((d / "s.toml").string()) + " --out " +
                         shell_quote((d / "t2.h5").string()) + " --jobs 2");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(test::read_text(d / "t1.csv"), test::read_text(d / "t2.csv")) << "seeded tune: independent of --jobs";
  const Csv c = read_csv(d / "t1.csv");
  ASSERT_EQ(c.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    // Start 0 is the config's system: the tuned objective cannot be worse.
    EXPECT_LE(c.at(i, "tune_objective_tuned"), c.at(i, "tune_objective_default"));
    EXPECT_GT(c.at(i, "tune_evaluations"), 0);
    EXPECT_LE(c.at(i, "tune_evaluations"), 50);  // the [set] budget, not the config's
    EXPECT_GT(c.at(i, "tuned_fuel_corr_g"), c.at(i, "dp_fuel_corr_g") * (1 - 0.005));
    CF_EXPECT_CLOSE_REL(c.at(i, "tuned_gap_to_dp_pct"),
                        100 * (c.at(i, "tuned_fuel_corr_g") / c.at(i, "dp_fuel_corr_g") - 1), 1e-9);
  }
}

TEST(CliStudy, ABadScooterOverrideIsReportedWithItsCase) {
  test::TempDir d;
  std::string spec = scooter_spec("ems_compare", "");
  spec.replace(spec.find("[0.0, 5.0]"), 10, "[0.0, 5.0]\n[[parameter]]\nkey = \"battery.capacity_Ah\"\nvalues = [31.5, -1]");
  test::write_text(d / "s.toml", spec);
  auto r = run_calforge("study --spec " + shell_quote((d / "s.toml").string()) + " --out " +
                        shell_quote((d / "o.h5").string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("case 1 (experiments.hybrid_grade_pct = 0, battery.capacity_Ah = -1)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("battery.capacity_Ah = -1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "o.h5"));
}

// A damaged journal entry (issue 22): a case's tables file truncated (a bad
// disk, a copy cut short) does not block the study: the rerun sets it aside
// with one line naming it, runs that case again and writes what a clean run
// writes.
TEST(CliStudy, ADamagedJournalEntryIsSetAsideAndItsCaseRunsAgain) {
  test::TempDir d;
  test::write_text(d / "s.toml", "keep_tables = true\n" + spec_text());
  const std::string spec = shell_quote((d / "s.toml").string());
  auto r = run_calforge("study --spec " + spec + " --out " + shell_quote((d / "b.h5").string()) + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path entry = d / "b.cases" / "case_000002.h5";
  std::string bytes = test::read_text(entry);
  bytes.resize(bytes.size() / 3);
  test::write_text(entry, bytes);
  auto again = run_calforge("study --spec " + spec + " --out " + shell_quote((d / "b.h5").string()) + " --jobs 2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("4 cases (1 run, 3 resumed)"), std::string::npos) << again.out;
  EXPECT_NE(again.err.find("note: study journal: " + entry.generic_string() + " is damaged ("), std::string::npos)
      << again.err;
  EXPECT_NE(again.err.find("set aside as case_000002.h5.broken, case 2 runs again\n"), std::string::npos) << again.err;
  EXPECT_TRUE(fs::exists(d / "b.cases" / "case_000002.h5.broken"));
  auto clean = run_calforge("study --spec " + spec + " --out " + shell_quote((d / "c.h5").string()) + " --jobs 2");
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  EXPECT_EQ(test::read_text(d / "b.h5"), test::read_text(d / "c.h5"));
  EXPECT_EQ(test::read_text(d / "b.csv"), test::read_text(d / "c.csv"));
}

#if defined(CALFORGE_HAVE_MPI)
// ---- under mpirun (built with CALFORGE_MPI) ---------------------------------

// `mpirun -np <ranks>` in front of calforge, with the flags this machine
// needs: --allow-run-as-root when root (CI containers), --oversubscribe on
// small machines (OpenMPI counts physical cores as slots; a 2-vCPU runner
// may have one). Under the sanitizers, LeakSanitizer would report OpenMPI's
// own allocations that it never frees at MPI_Finalize, so leak detection is
// off for these runs only (ASan and UBSan still check calforge).
test::RunResult run_mpi(int ranks, const std::string& args) {
  std::string cmd = "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" mpirun -np " + std::to_string(ranks);
  if (geteuid() == 0) cmd += " --allow-run-as-root";
  if (std::thread::hardware_concurrency() <= 2) cmd += " --oversubscribe";
  return test::run_shell(cmd + " '" + std::string(CF_CALFORGE_EXE) + "' " + args);
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(CliStudyMpi, TwoRanksWriteTheSameFilesAsThreadsAndResume) {
  test::TempDir d;
  // Tables kept: every case's TableSet travels from its rank to rank 0 too.
  std::string spec = spec_text();
  spec.replace(spec.find("pipeline = \"ev\"\n"), 16, "pipeline = \"ev\"\nkeep_tables = true\n");
  test::write_text(d / "s.toml", spec);
  const std::string s = shell_quote((d / "s.toml").string());
  auto t = run_calforge("study --spec " + s + " --out " + shell_quote((d / "t.h5").string()) + " --jobs 2");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  auto m = run_mpi(2, "study --spec " + s + " --out " + shell_quote((d / "m.h5").string()));
  ASSERT_EQ(m.exit_code, 0) << m.out << m.err;
  EXPECT_EQ(count_of(m.out, "4 cases (4 run, 0 resumed, 2 MPI ranks)"), 1u) << "rank 0 alone reports: " << m.out;
  EXPECT_EQ(test::read_text(d / "t.h5"), test::read_text(d / "m.h5")) << "HDF5 byte for byte";
  EXPECT_EQ(test::read_text(d / "t.csv"), test::read_text(d / "m.csv"));
  EXPECT_EQ(journal_entries(d / "m.cases"), 4u) << "rank 0 journaled every case";
  // A second run under mpirun resumes everything and rewrites the same bytes.
  auto again = run_mpi(2, "study --spec " + s + " --out " + shell_quote((d / "m.h5").string()) + " --jobs 2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("0 run, 4 resumed"), std::string::npos) << again.out;
  EXPECT_EQ(test::read_text(d / "t.h5"), test::read_text(d / "m.h5"));
}

TEST(CliStudyMpi, BadOverridesAreReportedOnceAndEveryRankExits1) {
  test::TempDir d;
  std::string spec = spec_text();
  spec.replace(spec.find("[1200, 1800]"), 12, "[1200, -5, 1800]");  // cases 2 and 3 bad: checked on ranks 0 and 1
  test::write_text(d / "s.toml", spec);
  auto r = run_mpi(2, "study --spec " + shell_quote((d / "s.toml").string()) + " --out " +
                          shell_quote((d / "o.h5").string()));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(count_of(r.err, "case 2 (vehicle.mass_kg = -5, battery.charge_current_max_A = 100)"), 1u) << r.err;
  EXPECT_EQ(count_of(r.err, "case 3 (vehicle.mass_kg = -5, battery.charge_current_max_A = 250)"), 1u) << r.err;
  EXPECT_EQ(count_of(r.err, "vehicle.mass_kg = -5: must be > 0"), 2u) << r.err;
  EXPECT_FALSE(fs::exists(d / "o.h5"));
  EXPECT_EQ(journal_entries(d / "o.cases"), 0u);
}
// What mpirun does when it is interrupted (Ctrl-C): SIGTERM to every rank
// (then SIGKILL a second later). The ranks stop after their running cases,
// rank 0 journals what came back and exits 130; the rerun (threads here)
// resumes and matches a clean run byte for byte.
TEST(CliStudyMpi, SigtermToTheRanksStopsCleanlyAndTheRunResumes) {
  test::TempDir d;
  test::write_text(d / "s.toml", long_spec());
  const std::string spec = shell_quote((d / "s.toml").string());
  std::string mpirun = "mpirun -np 2";
  if (geteuid() == 0) mpirun += " --allow-run-as-root";
  if (std::thread::hardware_concurrency() <= 2) mpirun += " --oversubscribe";
  const std::string cmd = "( ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" " + mpirun + " '" +
                          std::string(CF_CALFORGE_EXE) + "' study --spec " + spec + " --out " +
                          shell_quote((d / "m.h5").string()) + " >/dev/null 2>&1 & p=$!; echo $p > " +
                          shell_quote((d / "pid").string()) + "; wait $p; echo $? > " + shell_quote((d / "rc").string()) +
                          " ) >/dev/null 2>&1 &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  wait_for([&] { return fs::exists(d / "pid"); }, 30);
  wait_for([&] { return journal_entries(d / "m.cases") >= 1 || fs::exists(d / "rc"); }, 300);
  ASSERT_FALSE(fs::exists(d / "rc")) << "the study ended before it could be stopped";
  const std::string mpirun_pid = test::read_text(d / "pid");
  ASSERT_EQ(std::system(("pkill -TERM -P " + mpirun_pid.substr(0, mpirun_pid.find('\n'))).c_str()), 0)
      << "the ranks are mpirun's children";
  wait_for([&] { return fs::exists(d / "rc"); }, 120);
  EXPECT_NE(test::read_text(d / "rc"), "0\n");
  EXPECT_FALSE(fs::exists(d / "m.h5")) << "no study file before every case is done";
  const std::size_t kept = journal_entries(d / "m.cases");
  EXPECT_GE(kept, 1u);
  EXPECT_LT(kept, 8u);
  expect_rerun_resumes_and_matches_clean(d.path(), spec, "m", kept);
}
#endif  // CALFORGE_HAVE_MPI

}  // namespace
}  // namespace cf
