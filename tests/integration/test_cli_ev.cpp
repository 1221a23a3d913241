// The real calforge binary: `ev simulate` and `ev experiments` (issue 3), their
// JSON and trace outputs, and every bad input of the issue (exit 1, one line,
// nothing written).
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "support/rt_support.hpp"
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

std::string config(const char* name = "ev_thesis.toml") { return shell_quote((test::calib_dir() / name).string()); }

// A regen table file of a shipped config, built once per test process with
// the fast grid method (the checks of --tables do not depend on the method).
fs::path grid_tables(const char* config_name) {
  static test::TempDir dir;
  const fs::path sub = dir / config_name;
  const fs::path file = sub / (fs::path(config_name).stem().string() + ".h5");
  if (!fs::exists(file)) {
    auto r = run_calforge("regen build --config " + config(config_name) + " --method grid --quiet --out " +
                          shell_quote(sub.string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  return file;
}

TEST(CliEv, SimulateJsonIsOneObjectWithTheIssuesKeys) {
  auto r = run_calforge("ev simulate --config " + config() + " --cycle ece15 --braking active --json --tables " +
                        shell_quote(grid_tables("ev_thesis.toml").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // throws unless stdout is exactly one JSON value
  ASSERT_TRUE(j.is_object());
  for (const char* k : {"cycle", "braking", "duration_s", "distance_km", "e_dis_J", "e_reg_J", "err_pct", "e_aero_J",
                        "e_roll_J", "e_grade_J", "e_brake_friction_J", "e_brake_regen_wheel_J", "e_battery_out_J",
                        "e_battery_in_J", "soc_start_pct", "soc_end_pct", "speed_error_rms_kmh",
                        "speed_error_max_kmh", "energy_balance_rel_error", "flagged_steps"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["cycle"], "ece15");
  EXPECT_EQ(j["braking"], "active");
  EXPECT_EQ(j["duration_s"].get<double>(), 195.0);
  EXPECT_EQ(j["steps"].get<int>(), 19500);
  EXPECT_NEAR(j["distance_km"].get<double>(), 1.0146, 0.002);
  EXPECT_EQ(j["soc_start_pct"].get<double>(), 70.0);  // [simulation] initial_soc_pct
  EXPECT_LT(j["soc_end_pct"].get<double>(), 70.0);
  EXPECT_GT(j["e_reg_J"].get<double>(), 0.0);
  EXPECT_NEAR(j["err_pct"].get<double>(), 100.0 * j["e_reg_J"].get<double>() / j["e_dis_J"].get<double>(), 1e-9);
  EXPECT_LT(j["energy_balance_rel_error"].get<double>(), 1e-3);
  EXPECT_EQ(j["flagged_steps"].get<int>(), 0);
  EXPECT_EQ(j["e_grade_J"].get<double>(), 0.0);
  // The battery took in what regen gave, less the connection loss.
  EXPECT_LT(j["e_battery_in_J"].get<double>(), j["e_reg_J"].get<double>());
  EXPECT_GT(j["e_battery_in_J"].get<double>(), 0.95 * j["e_reg_J"].get<double>());
}

TEST(CliEv, TablesComputedOnTheFlyEqualTheBuiltFile) {
  // Default method both ways: `regen build` to a file, and no --tables at all.
  test::TempDir out;
  auto b = run_calforge("regen build --config " + config() + " --quiet --out " + shell_quote(out.path().string()));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string args = "ev simulate --config " + config() + " --cycle ece15 --braking active --json";
  auto with = run_calforge(args + " --tables " + shell_quote((out / "ev_thesis.h5").string()));
  auto without = run_calforge(args);
  ASSERT_EQ(with.exit_code, 0) << with.err;
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_EQ(with.out, without.out);
}

// Tables over battery temperature (issue 21): a config with three
// temperatures builds a 3-D file; ev simulate on it runs the plane at the
// pack's temperature (25 C, a breakpoint), exactly as the 2-D build does;
// every export of the file works, DCM with one map per temperature;
// calforge-rt runs the file's cf_table3 at the pack's temperature alike.
TEST(CliEv, ThreeDimensionalTablesRunThePlaneAtThePacksTemperature) {
  test::TempDir d;
  fs::copy(test::calib_dir(), d / "calib", fs::copy_options::recursive);
  std::string text = test::read_text(d / "calib" / "ev_thesis.toml");
  const std::string one = "temperature_C = [25.0]";
  ASSERT_NE(text.find(one), std::string::npos);
  text.replace(text.find(one), one.size(), "temperature_C = [0.0, 25.0, 41.0]");
  test::write_text(d / "calib" / "ev_t3.toml", text);
  const std::string cfg = shell_quote((d / "calib" / "ev_t3.toml").string());
  auto b = run_calforge("regen build --config " + cfg + " --method grid --quiet --out " + shell_quote((d / "out").string()));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string h5 = shell_quote((d / "out" / "ev_t3.h5").string());
  const std::string run = " --cycle ece15 --braking active --json";
  auto t3 = run_calforge("ev simulate --config " + cfg + " --tables " + h5 + run);
  auto t2 = run_calforge("ev simulate --config " + config() + " --tables " +
                         shell_quote(grid_tables("ev_thesis.toml").string()) + run);
  ASSERT_EQ(t3.exit_code, 0) << t3.err;
  ASSERT_EQ(t2.exit_code, 0) << t2.err;
  const auto j3 = nlohmann::json::parse(t3.out), j2 = nlohmann::json::parse(t2.out);
  for (const char* k : {"e_dis_J", "e_reg_J", "err_pct", "e_traction_J"})  // the 25 C plane is the 2-D table
    EXPECT_EQ(j3.at(k), j2.at(k)) << k;
  for (const char* f : {"dcm", "a2l", "cdfx", "csv", "c"}) {
    const fs::path out = d / (std::string("x.") + f);
    auto e = run_calforge("export --in " + h5 + " --format " + f + " --out " + shell_quote(out.string()));
    ASSERT_EQ(e.exit_code, 0) << f << ": " << e.err;
  }
  EXPECT_NE(test::read_text(d / "x.dcm").find("regen_torque_opt_Nm_T41C"), std::string::npos);
  EXPECT_NE(test::read_text(d / "x.c").find("cf_lut3("), std::string::npos);
  auto rt = test::run_rt("--tables " + h5 + " --cycle " + shell_quote(test::cycle_file("ece15")) +
                         " --braking active --json");
  auto rt2 = test::run_rt("--tables " + shell_quote(grid_tables("ev_thesis.toml").string()) + " --cycle " +
                          shell_quote(test::cycle_file("ece15")) + " --braking active --json");
  ASSERT_EQ(rt.exit_code, 0) << rt.err;
  ASSERT_EQ(rt2.exit_code, 0) << rt2.err;
  const auto jr = nlohmann::json::parse(rt.out), jr2 = nlohmann::json::parse(rt2.out);
  for (const char* k : {"e_dis_J", "e_reg_J", "err_pct", "e_traction_J"}) {
    EXPECT_EQ(jr.at(k), jr2.at(k)) << k;  // cf_table3 at the 25 C node is cf_table2 on its plane, bit for bit
    // and the single-precision lookup agrees with the C++ double one (the existing rt cross-check's measure)
    EXPECT_TRUE(test::IsClose(jr.at(k).get<double>(), j2.at(k).get<double>(), 0.0, 1e-9)) << k;
  }
}

TEST(CliEv, TextReportAndTrace) {
  test::TempDir out;
  const fs::path trace = out / "trace.h5";
  auto r = run_calforge("ev simulate --config " + config() + " --cycle ece15 --braking passive --dt 0.05 --tables " +
                        shell_quote(grid_tables("ev_thesis.toml").string()) + " --trace " + shell_quote(trace.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("passive braking, dt 0.0500 s (3900 steps)"), std::string::npos) << r.out;
  // Passive braking asks the motor for its fixed share (SPEC A.6): a few
  // N*m on ECE-15, where the loss map's no-load loss may exceed the shaft
  // power, so E_reg may be negative; it is printed with its sign.
  EXPECT_TRUE(std::regex_search(r.out, std::regex("E_reg -?[0-9]+\\.[0-9] kJ, ERR -?[0-9]+\\.[0-9]+ %"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("speed error: RMS [0-9.]+ km/h, max [0-9.]+ km/h"))) << r.out;
  const TableSet t = read_h5_single(trace);
  EXPECT_EQ(t.name, "ev_trace");
  for (const char* name : {"speed_ref_kmh", "speed_kmh", "motor_torque_Nm", "motor_speed_rpm", "regen_force_N",
                           "friction_force_N", "battery_power_W", "battery_current_A", "battery_voltage_V", "soc_pct"}) {
    const Table& tb = t.table(name);
    EXPECT_EQ(tb.values.size(), 3900u) << name;
    ASSERT_EQ(tb.axes.size(), 1u);
    EXPECT_EQ(tb.axes[0].name, "time_s");
    EXPECT_EQ(tb.axes[0].unit, "s");
    EXPECT_FALSE(tb.unit.empty()) << name;
  }
  EXPECT_EQ(t.table("soc_pct").unit, "%");
  EXPECT_EQ(t.table("soc_pct").values.front(), 70.0);
  EXPECT_EQ(t.table("speed_kmh").unit, "km/h");
  // Only the trace, no temporaries.
  std::size_t n = 0;
  for (auto& e : fs::directory_iterator(out.path())) n += e.is_regular_file();
  EXPECT_EQ(n, 1u);
}

TEST(CliEv, ExperimentsJsonAndText) {
  const std::string args = "ev experiments --config " + config() + " --tables " +
                           shell_quote(grid_tables("ev_thesis.toml").string());
  auto r = run_calforge(args + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["config"], "ev_thesis");
  ASSERT_EQ(j["stops"].size(), 18u);
  ASSERT_EQ(j["cycles"].size(), 6u);  // ftp75, ece15, ece_r40 x passive, active
  for (const auto& row : j["stops"])
    for (const char* k : {"from_speed_kmh", "stop_duration_s", "braking", "e_kin_J", "e_aero_J", "e_roll_J",
                          "e_recoverable_J", "e_reg_J", "err_pct"})
      EXPECT_TRUE(row.contains(k)) << k;
  for (std::size_t i = 0; i < 18; i += 2) {
    EXPECT_GE(j["stops"][i + 1]["e_reg_J"].get<double>(), j["stops"][i]["e_reg_J"].get<double>());
    const auto& ratio = j["stops"][i + 1]["e_reg_active_over_passive"];
    EXPECT_EQ(ratio.is_null(), !(j["stops"][i]["e_reg_stop_J"].get<double>() > 0.0));
    if (!ratio.is_null()) EXPECT_GT(ratio.get<double>(), 1.0);
    EXPECT_EQ(ratio, j["stops"][i]["e_reg_active_over_passive"]);
    EXPECT_TRUE(j["stops"][i]["followed"].get<bool>());
  }
  EXPECT_EQ(j["cycles"][4]["cycle"], "ece_r40");
  for (const auto& row : j["cycles"])
    if (!row["e_reg_active_over_passive"].is_null()) EXPECT_GT(row["e_reg_active_over_passive"].get<double>(), 1.0);
  ASSERT_EQ(j["table_value"].size(), 10u);  // ftp75, us06 capped, 3 stops x table, curve
  for (const auto& row : j["table_value"])
    for (const char* k : {"run", "limit", "e_reg_J", "charge_current_max_A", "terminal_voltage_max_V",
                          "over_charge_current_s", "over_voltage_s"})
      EXPECT_TRUE(row.contains(k)) << k;
  EXPECT_EQ(j["table_value"][3]["run"], "us06_capped_115kmh");
  EXPECT_EQ(j["table_value"][3]["limit"], "generating_curve");
  EXPECT_EQ(j["cycles"][0]["cycle"], "ftp75");
  ASSERT_EQ(j["udds_braking"].size(), 1u);
  EXPECT_GT(j["udds_braking"][0]["e_brake_total_wheel_J"].get<double>(), 1e6);
  EXPECT_EQ(j["udds_braking"][0]["braking"], "passive");
  auto t = run_calforge(args);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("1. constant-slope stops"), std::string::npos);
  // E_kin = 1/2 1400 (30/3.6)^2: no rotating mass on ev_thesis (SPEC A.1).
  EXPECT_NE(t.out.find(" 30 km/h   10 s   active    48.61 kJ"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("every stop is followed within 0.5 km/h"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("3. UDDS, passive braking"), std::string::npos);
  EXPECT_NE(t.out.find("4. what the optimal table buys"), std::string::npos);
}

struct BadEv {
  std::string name;
  std::function<std::string(const fs::path& out)> args;  // command line, given an output folder
  std::string expected;                                   // regex on the single stderr line
};
void PrintTo(const BadEv& b, std::ostream* os) { *os << b.name; }

class CliEvBadInput : public ::testing::TestWithParam<BadEv> {};

TEST_P(CliEvBadInput, ExitsOneWithOneLineAndWritesNothing) {
  test::TempDir out;
  const fs::path trace = out / "sub" / "trace.h5";
  auto r = run_calforge(GetParam().args(out.path()) + " --trace " + shell_quote(trace.string()));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(GetParam().expected))) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(out / "sub")) << "output written despite the error";
  EXPECT_TRUE(fs::is_empty(out.path()));
}

INSTANTIATE_TEST_SUITE_P(
    Issue3, CliEvBadInput,
    ::testing::Values(
        BadEv{"tables_of_another_vehicle",
              [](const fs::path&) {
                return "ev simulate --config " + config() + " --cycle ece15 --braking active --tables " +
                       shell_quote(grid_tables("ev_realistic.toml").string());
              },
              "^error: --tables .*ev_realistic\\.h5: table set ev_realistic was built from inputs sha256 [0-9a-f]+\\.\\.\\. "
              "\\(config ev_realistic\\.toml\\), not from ev_thesis\\.toml"},
        BadEv{"cycle_faster_than_the_motor",
              [](const fs::path&) {
                return "ev simulate --config " + config() + " --cycle us06 --braking active --tables " +
                       shell_quote(grid_tables("ev_thesis.toml").string());
              },
              "^error: --cycle us06: cycle us06 reaches 129\\.23 km/h, above the 115\\.36 km/h"},
        BadEv{"missing_cycle",
              [](const fs::path& out) {
                return "ev simulate --config " + config() + " --cycle " + shell_quote((out / "nope.csv").string()) +
                       " --braking passive";
              },
              "^error: .*nope\\.csv: no such cycle file, and not a known cycle name"},
        BadEv{"tables_file_missing",
              [](const fs::path& out) {
                return "ev simulate --config " + config() + " --cycle ece15 --braking active --tables " +
                       shell_quote((out / "none.h5").string());
              },
              "^error: .*none\\.h5"}),
    [](const auto& info) { return info.param.name; });

TEST(CliEvBadInput, UnknownBrakingIsAUsageError) {
  auto r = run_calforge("ev simulate --config " + config() + " --cycle ece15 --braking regen");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--braking"), std::string::npos) << r.err;
}

// Issue 22 item 4: the trace's memory is estimated before the run and refused
// over the bound (naming --dt when the step came from it); without --trace the
// same run fits.
TEST(CliEvLimits, TraceOverTheMemoryBoundIsRefused) {
  test::TempDir d;
  const std::string base = "ev simulate --config " + shell_quote((test::calib_dir() / "ev_thesis.toml").string()) +
                           " --cycle ftp75 --braking active --dt 0.01 --max-memory-GB 0.02";
  // FTP-75: 1874 s at 0.01 s = 187401 steps; 12 series x 8 B x 3 copies = 54 MB.
  auto r = run_calforge(base + " --trace " + shell_quote((d / "t.h5").string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--dt: ev simulate needs about "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("series x 187401 steps, 3 copies)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("over the bound of 20 MB (--max-memory-GB)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "t.h5"));
  r = run_calforge(base + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace cf
