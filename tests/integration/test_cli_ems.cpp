// The real calforge binary: ems simulate / compare / experiments, --json and
// --trace, validate of the scooter config, and the bad inputs of issue 5
// (exit 1, one clear line each, nothing written).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "core/hdf5_io.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;
using test::run_calforge;
using test::shell_quote;

std::string config() { return shell_quote((test::calib_dir() / "scooter_rex.toml").string()); }

struct CalibCopy {
  test::TempDir dir;
  CalibCopy() { fs::copy(test::calib_dir(), dir.path(), fs::copy_options::recursive); }
  fs::path config() const { return dir / "scooter_rex.toml"; }
  void replace(const std::string& from, const std::string& to) const {
    std::string t = test::read_text(config());
    auto pos = t.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    t.replace(pos, from.size(), to);
    test::write_text(config(), t);
  }
};

TEST(CliEms, SimulateJsonHasEveryKeyAndNothingElse) {
  test::TempDir out;
  const fs::path trace = out / "t.h5";
  auto r = run_calforge("ems simulate --config " + config() +
                        " --strategy fuzzy --cycle ece15 --repeat 3 --grade-pct 5 --soc0-pct 60 --json --trace " +
                        shell_quote(trace.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // stdout is exactly one JSON object
  for (const char* k : {"strategy", "cycle", "repeat", "grade_pct", "duration_s", "distance_km", "fuel_g",
                        "fuel_soc_corrected_g", "soc_start_pct", "soc_end_pct", "soc_mean_pct", "soc_std_pct",
                        "soc_min_pct", "soc_max_pct", "battery_current_min_A", "battery_current_max_A",
                        "battery_current_rms_A", "genset_energy_kWh", "genset_power_std_kW",
                        "genset_power_rate_mean_kW_s", "genset_starts", "genset_on_time_s", "bsfc_mean_g_kWh",
                        "unmet_energy_J", "unmet_steps", "battery_power_max_kW"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["strategy"], "fuzzy");
  EXPECT_EQ(j["repeat"], 3);
  EXPECT_DOUBLE_EQ(j["soc_start_pct"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 585.0);
  const TableSet t = read_h5_single(trace);
  EXPECT_EQ(t.table("soc_pct").unit, "%");
  EXPECT_EQ(t.table("battery_current_A").values.size(), 585u);
  EXPECT_EQ(t.table("genset_power_W").axes.at(0).name, "time_s");
}

TEST(CliEms, CompareListsEveryStrategyWithTheGapToDp) {
  auto r = run_calforge("ems compare --config " + config() + " --cycle ece15 --repeat 5 --grade-pct 5 --json --tables " +
                        shell_quote((test::source_dir() / "tables" / "scooter_rex_fuzzy.fll").string()) + " --tables " +
                        shell_quote((test::source_dir() / "tables" / "scooter_rex_fuzzy_state.fll").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 9u);
  const char* names[] = {"electric", "thermostat", "follower", "fuzzy", "tuned", "fuzzy_state", "tuned_state", "ecms", "dp"};
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(j[i]["strategy"], names[i]);
    ASSERT_TRUE(j[i].contains("gap_to_dp_pct"));
    if (i > 0) EXPECT_GE(j[i]["gap_to_dp_pct"].get<double>(), 0.0) << names[i];  // DP is the lower bound
  }
  EXPECT_EQ(j[8]["gap_to_dp_pct"].get<double>(), 0.0);
  auto t = run_calforge("ems compare --config " + config() + " --repeat 5");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("gap_dp_%"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("ecms"), std::string::npos);
}

// The tuner's WMTC runs are capped at the motor's envelope: ems compare can
// run them the same way (--cap-motor-envelope), and refuses them without.
TEST(CliEms, CompareCapsTheMotorEnvelopeOnRequest) {
  const std::string run = "ems compare --config " + config() + " --cycle " +
                          shell_quote((test::calib_dir() / "cycles" / "wmtc_part1.csv").string()) +
                          " --repeat 1 --grade-pct 2";
  auto refused = run_calforge(run);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("the motor cannot follow cycle wmtc_part1"), std::string::npos) << refused.err;
  auto capped = run_calforge(run + " --cap-motor-envelope");
  ASSERT_EQ(capped.exit_code, 0) << capped.err;
  EXPECT_NE(capped.out.find("motor envelope: 5 steps capped at the envelope torque"), std::string::npos) << capped.out;
}

TEST(CliEms, DpEcmsAndTunedSimulate) {
  for (const char* s : {"tuned", "tuned_state", "ecms", "dp"}) {
    auto r = run_calforge("ems simulate --config " + config() + " --strategy " + s + " --cycle ece15 --repeat 4 --json");
    ASSERT_EQ(r.exit_code, 0) << s << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["strategy"], s);
    if (std::string(s) == "tuned_state") {
      // A hysteresis manager: on 4 cycles it may not have started yet (SOC
      // falls from 65 % towards its start region); it keeps the window.
      EXPECT_GE(j["soc_min_pct"].get<double>(), 50.0) << s;
      EXPECT_LE(j["soc_max_pct"].get<double>(), 80.0) << s;
    } else {
      EXPECT_GE(j["soc_end_pct"].get<double>(), 65.0 - 0.1) << s;  // charge-sustaining (DP: to one 0.1 % grid step)
    }
  }
}

TEST(CliEms, TunedWithoutASystemOrWithABadOneIsAnError) {
  test::TempDir d;
  test::write_text(d / "bad.fll", "Engine: x\nInputVariable: SOC\n  term: ON Triangle 0 0 nope\n");
  auto r = run_calforge("ems simulate --config " + config() + " --strategy tuned --cycle ece15 --tables " +
                        shell_quote((d / "bad.fll").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.fll:3: "), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  auto m = run_calforge("ems simulate --config " + config() + " --strategy tuned --cycle ece15 --tables " +
                        shell_quote((d / "missing.h5").string()));
  EXPECT_EQ(m.exit_code, 1) << m.err;
}

TEST(CliEms, ExportFllAndFisOfBothSystemsReadBack) {
  test::TempDir d;
  for (const char* sys : {"default", "tuned"}) {
    const fs::path fll = d / (std::string(sys) + ".fll");
    auto r = run_calforge("ems export --config " + config() + " --format fll --system " + sys + " --out " +
                          shell_quote(fll.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // The exported FLL drives the tuned strategy: same result as the shipped system.
    auto a = run_calforge("ems simulate --config " + config() + " --strategy tuned --cycle ece15 --repeat 2 --json --tables " +
                          shell_quote(fll.string()));
    ASSERT_EQ(a.exit_code, 0) << a.err;
    if (std::string(sys) == "default") {
      auto b = run_calforge("ems simulate --config " + config() + " --strategy fuzzy --cycle ece15 --repeat 2 --json");
      auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
      EXPECT_EQ(ja["fuel_g"], jb["fuel_g"]);  // exact numbers: the same system
    }
    auto f = run_calforge("ems export --config " + config() + " --format fis --system " + sys);
    ASSERT_EQ(f.exit_code, 0) << f.err;
    EXPECT_NE(f.out.find("Type='sugeno'"), std::string::npos);
  }
}

TEST(CliEms, TuneWritesTheTableSetAndIsReproducible) {
  CalibCopy c;
  c.replace("starts = 4\nglobal_evaluations = 3000\nlocal_evaluations = 1500",
            "starts = 2\nglobal_evaluations = 30\nlocal_evaluations = 20");
  c.replace("[[tune.training]]\ncycle = \"ece15\"\nrepeat = 300", "[[tune.training]]\ncycle = \"ece15\"\nrepeat = 4");
  test::TempDir out1, out2;
  auto a = run_calforge("ems tune --config " + shell_quote(c.config().string()) + " --seed 3 --jobs 1 --out " +
                        shell_quote(out1.path().string()));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("evaluations, seed 3"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("validation 300 x ece15"), std::string::npos) << a.out;
  EXPECT_TRUE(a.err.empty()) << a.err;  // progress only on a terminal
  // With --progress (stderr is a pipe): lines on stderr, the same files.
  auto b = run_calforge("ems tune --progress --config " + shell_quote(c.config().string()) + " --seed 3 --jobs 2 --out " +
                        shell_quote(out2.path().string()));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.err.find("tune: "), std::string::npos) << b.err;
  EXPECT_NE(b.err.find(", best objective "), std::string::npos) << b.err;
  for (const char* f : {"scooter_rex_fuzzy.fll", "scooter_rex_fuzzy.h"}) {
    EXPECT_EQ(test::read_text(out1 / f), test::read_text(out2 / f)) << f;
  }
  const TableSet t = read_h5_single(out1 / "scooter_rex_fuzzy.h5");
  EXPECT_EQ(t.table("fuzzy_battery_power_dense_kW").values.size(), 101u * 61u);
  EXPECT_EQ(t.table("fuzzy_battery_power_kW").values.size(), 42u);
}

TEST(CliEms, ValidateAcceptsTheScooterConfig) {
  auto r = run_calforge("validate " + config());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ok (scooter_rex config"), std::string::npos) << r.out;
}


struct Bad {
  std::string name, edit_from, edit_to, args, expected;
};
void PrintTo(const Bad& b, std::ostream* os) { *os << b.name; }
class CliEmsBadInput : public ::testing::TestWithParam<Bad> {};

TEST_P(CliEmsBadInput, ExitsOneWithOneLineAndWritesNothing) {
  const Bad& b = GetParam();
  CalibCopy c;
  if (!b.edit_from.empty()) c.replace(b.edit_from, b.edit_to);
  const fs::path trace = c.dir / "trace.h5";
  auto r = run_calforge("ems simulate --config " + shell_quote(c.config().string()) + " --strategy fuzzy " +
                        (b.args.find("--cycle") == std::string::npos ? "--cycle ece15 " : "") + b.args + " --trace " + shell_quote(trace.string()));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(b.expected))) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(trace));
}

INSTANTIATE_TEST_SUITE_P(
    Issue5, CliEmsBadInput,
    ::testing::Values(
        Bad{"soc0_above_100", "", "", "--soc0-pct 120", "--soc0-pct: 120: must be in \\[0, 100\\] %"},
        Bad{"soc0_below_0", "", "", "--soc0-pct -5", "--soc0-pct: -5: must be in \\[0, 100\\] %"},
        Bad{"grade_too_steep", "", "", "--grade-pct 30",
            "--grade-pct: the motor cannot follow cycle ece15 at grade 30 %: at t = [0-9.]+ \\.\\. [0-9.]+ s .* needs "
            "[0-9.]+ N\\*m, its envelope gives 16\\.5 N\\*m"},
        Bad{"rules_wrong_shape", "  [3, 3, 3, 4, 4, 4],       # TW", "  [3, 3, 3, 4, 4],       # TW", "",
            "scooter_rex\\.toml:[0-9]+:3: fuzzy\\.rules\\[1\\]: must have 6 output indices \\(one per P_m set\\), has 5"},
        Bad{"rules_too_few_rows", "  [7, 8, 9, 10, 11, 11],    # SE  (100 %)\n", "", "",
            "scooter_rex\\.toml:[0-9]+:[0-9]+: fuzzy\\.rules: must be an array of 7 rows \\(one per SOC set\\), has 6 rows"},
        Bad{"rule_index_out_of_range", "[5, 5, 5, 6, 6, 6],", "[5, 5, 5, 13, 6, 6],", "",
            "scooter_rex\\.toml:[0-9]+:[0-9]+: fuzzy\\.rules\\[3\\]\\[3\\] = 13: output index out of range 0 \\.\\. 12"},
        Bad{"centres_not_increasing", "pm_peaks_kW = [0.0, 1.0, 2.0, 3.0", "pm_peaks_kW = [0.0, 1.0, 2.0, 2.0", "",
            "scooter_rex\\.toml:[0-9]+:[0-9]+: fuzzy\\.pm_peaks_kW\\[3\\] = 2(\\.0)?: must be greater than the previous "
            "value \\(strictly increasing\\)"},
        Bad{"wrong_number_of_sets", "pm_peaks_kW = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]", "pm_peaks_kW = [0.0, 1.0, 2.0, 3.0, 4.0]", "",
            "scooter_rex\\.toml:[0-9]+:[0-9]+: fuzzy\\.pm_peaks_kW: has 5 values, must have 6"},
        Bad{"above_top_speed", "", "", "--repeat 1 --cycle wmtc", "--cycle: cycle wmtc at t = [0-9]+ s: .* beyond the scooter's top speed 65\\.01 km/h"}),
    [](const auto& info) { return info.param.name; });

TEST(CliEms, DpProgressLinesOnlyWhenAsked) {
  const std::string run = "ems simulate --config " + config() + " --strategy dp --cycle ece15 --repeat 5 --grade-pct 5";
  auto quiet = run_calforge(run);
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;  // stderr is a pipe: nothing by default
  auto lines = run_calforge(run + " --progress");
  ASSERT_EQ(lines.exit_code, 0) << lines.err;
  EXPECT_NE(lines.err.find("dp: 975/975, "), std::string::npos) << lines.err;  // 5 x 195 one-second stages
  EXPECT_EQ(quiet.out, lines.out);  // results never depend on it
}

}  // namespace
}  // namespace cf
