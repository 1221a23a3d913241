// calforge-rt's scooter mode (the tuned fuzzy map of <name>_fuzzy.h5 through
// the runtime's cf_fuzzy_map, over the C port of the scooter's backward
// plant) against `calforge ems simulate --strategy tuned --tables` on the
// same file, and against broken table files and options.
//
// The table files come from `calforge ems tune` with its budget cut to a few
// evaluations: which map the tuner finds does not matter here, only that both
// simulators run the same one. Three configs: the shipped scooter (constant
// V_oc, lagged and rate-limited genset), one with the LiFePO4 V_oc(SOC)
// curve, a measured fuel curve and an ideal genset, and one without
// regeneration. The C port follows the C++ formula for formula, so the two
// print the same doubles; the test allows 1e-12 relative.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "support/rt_support.hpp"
#include "support/test_support.hpp"

#ifdef CF_CALFORGE_RT_EXE

namespace {

namespace fs = std::filesystem;
using cf::test::cycle_file;
using cf::test::expect_rejected;
using cf::test::expect_validate_rejects;
using cf::test::H5Edit;
using cf::test::run_calforge;
using cf::test::run_rt;
using cf::test::shell_quote;
using cf::test::TempDir;

// Replaces the first `from` in `text` (which must hold it).
void edit(std::string& text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  ASSERT_NE(pos, std::string::npos) << from;
  text.replace(pos, from.size(), to);
}

class CalforgeRtScooter : public ::testing::Test {
 protected:
  // calib/ copied (the configs name their components and cycles relatively),
  // the three configs written beside scooter_rex.toml, each tuned once.
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const fs::path calib = dir_->path() / "calib";
    fs::copy(cf::test::calib_dir(), calib, fs::copy_options::recursive);
    std::string base = cf::test::read_text(calib / "scooter_rex.toml");
    edit(base, "starts = 4\nglobal_evaluations = 3000\nlocal_evaluations = 1500\nrule_sweeps = 1",
         "starts = 1\nglobal_evaluations = 5\nlocal_evaluations = 5\nrule_sweeps = 0");
    edit(base, "[[tune.training]]\ncycle = \"ece15\"\nrepeat = 300", "[[tune.training]]\ncycle = \"ece15\"\nrepeat = 2");
    std::string curve = base;
    edit(curve, "voc_model = \"constant\"", "voc_model = \"curve\"");
    edit(curve, "rate_limit_kW_per_s = 1.0", "rate_limit_kW_per_s = 0.0");
    edit(curve, "time_constant_s = 1.0", "time_constant_s = 0.0");
    edit(curve, "# fuel_curve_power_kW = [1.0, 2.0, 3.0, 4.0, 5.0]", "fuel_curve_power_kW = [1.0, 2.0, 3.0, 4.0, 6.0]");
    edit(curve, "# fuel_curve_g_per_s", "fuel_curve_g_per_s");
    std::string noregen = base;
    edit(noregen, "regen = true", "regen = false");
    // The paper's plant (SPEC B.5): the ideal drive travels in the plant tables.
    std::string paper = cf::test::read_text(calib / "scooter_paper.toml");
    edit(paper, "starts = 4\nglobal_evaluations = 3000\nlocal_evaluations = 1500\nrule_sweeps = 1",
         "starts = 1\nglobal_evaluations = 5\nlocal_evaluations = 5\nrule_sweeps = 0");
    edit(paper, "[[tune.training]]\ncycle = \"ece15\"\nrepeat = 300", "[[tune.training]]\ncycle = \"ece15\"\nrepeat = 2");
    for (const auto& [name, text] : {std::pair<std::string, std::string>{"scooter_rex", base},
                                     {"scooter_curve", curve}, {"scooter_noregen", noregen},
                                     {"scooter_paper", paper}}) {
      cf::test::write_text(calib / (name + ".toml"), text);
      const auto r = run_calforge("ems tune --jobs 1 --config " + shell_quote((calib / (name + ".toml")).string()) +
                                  " --out " + shell_quote(dir_->path().string()));
      ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path config(const std::string& name) { return dir_->path() / "calib" / (name + ".toml"); }
  static fs::path tables(const std::string& name) { return dir_->path() / (name + "_fuzzy.h5"); }
  static TempDir* dir_;
};
TempDir* CalforgeRtScooter::dir_ = nullptr;

// Both simulators on one run: the cycle file of `cycle`, `args` the rest.
// `state`: the stateful manager (calforge-rt --manager fuzzy_state on the
// tuned file's stateful tables, against ems simulate --strategy tuned_state
// on the same file) instead of the tuned map.
std::pair<cf::test::RunResult, cf::test::RunResult> both(const std::string& cfg, const fs::path& tables,
                                                         const std::string& cycle, const std::string& args,
                                                         bool state = false) {
  const std::string common =
      " --tables " + shell_quote(tables.string()) + " --cycle " + shell_quote(cycle_file(cycle)) + " " + args + " --json";
  return {run_rt(common + (state ? " --manager fuzzy_state" : "")),
          run_calforge(std::string("ems simulate --strategy ") + (state ? "tuned_state" : "tuned") + " --config " +
                       shell_quote(cfg) + common)};
}

TEST_F(CalforgeRtScooter, AgreesWithTheCppSimulatorOnEveryKey) {
  struct Run {
    const char* config;
    const char* cycle;
    const char* args;
    bool state = false;  // the stateful manager, tuned_state (SPEC C.2)
  };
  for (const Run& run : {
           Run{"scooter_rex", "ece15", "--repeat 300 --grade-pct 5 --soc0-pct 65"},  // SPEC B.4 experiment 2
           Run{"scooter_rex", "ece15", "--repeat 31 --soc0-pct 100"},  // from the SOC max
           Run{"scooter_rex", "ece15", "--repeat 5 --grade-pct -2 --soc0-pct 5"},  // charge limit: regen cut
           Run{"scooter_rex", "ece15", "--repeat 3 --grade-pct 2 --dt 0.5"},
           Run{"scooter_curve", "ece15", "--repeat 300 --grade-pct 5"},
           Run{"scooter_curve", "ece15", "--repeat 20 --grade-pct 3 --soc0-pct 3"},  // genset output curtailed
           Run{"scooter_noregen", "ece15", "--repeat 10"},
           Run{"scooter_paper", "ece15", "--repeat 300 --grade-pct 5 --soc0-pct 65"},  // the paper's plant
           Run{"scooter_paper", "ece15", "--repeat 31 --soc0-pct 100"},
           Run{"scooter_rex", "ece15", "--repeat 300 --grade-pct 5 --soc0-pct 65", true},
           Run{"scooter_rex", "ece15", "--repeat 31 --soc0-pct 100", true},
           Run{"scooter_curve", "ece15", "--repeat 20 --grade-pct 3 --soc0-pct 45", true},
           Run{"scooter_paper", "ece15", "--repeat 300 --grade-pct 5 --soc0-pct 65", true},
       }) {
    SCOPED_TRACE(std::string(run.config) + " " + run.cycle + " " + run.args + (run.state ? " fuzzy_state" : ""));
    const auto [rt_run, cpp_run] =
        both(config(run.config).string(), tables(run.config), run.cycle, run.args, run.state);
    ASSERT_EQ(rt_run.exit_code, 0) << rt_run.err;
    ASSERT_EQ(cpp_run.exit_code, 0) << cpp_run.err;
    const auto rt = nlohmann::ordered_json::parse(rt_run.out);
    const auto cpp = nlohmann::ordered_json::parse(cpp_run.out);
    std::vector<std::string> kr, kc;
    for (auto it = rt.begin(); it != rt.end(); ++it) kr.push_back(it.key());
    for (auto it = cpp.begin(); it != cpp.end(); ++it) kc.push_back(it.key());
    EXPECT_EQ(kr, kc);  // same keys, same order
    for (auto it = cpp.begin(); it != cpp.end(); ++it) {
      const auto& a = rt[it.key()];
      if (it->is_number()) {
        const double c = it->get<double>(), r = a.get<double>();
        EXPECT_NEAR(r, c, 1e-12 * std::max(1.0, std::fabs(c))) << it.key();
      } else {
        EXPECT_EQ(a, *it) << it.key();
      }
    }
    EXPECT_GT(rt["fuel_g"].get<double>(), 0.0);
  }
  // The cases are what they say: regeneration cut by the charge limit, curtailed output, no regeneration.
  EXPECT_GT(nlohmann::json::parse(both(config("scooter_rex").string(), tables("scooter_rex"), "ece15",
                                       "--repeat 5 --grade-pct -2 --soc0-pct 5").first.out)["regen_cut_energy_J"].get<double>(), 0);
  EXPECT_GT(nlohmann::json::parse(both(config("scooter_curve").string(), tables("scooter_curve"), "ece15",
                                       "--repeat 20 --grade-pct 3 --soc0-pct 3").first.out)["curtailed_steps"].get<int>(), 0);
  EXPECT_EQ(nlohmann::json::parse(both(config("scooter_noregen").string(), tables("scooter_noregen"), "ece15",
                                       "--repeat 10").first.out)["regen_energy_kWh"].get<double>(), 0.0);
}

TEST_F(CalforgeRtScooter, RefusesATraceTheMotorCannotFollowAsTheCppDoes) {
  // WMTC part 1 needs more torque than the envelope at 47.65 km/h; ECE-15 on
  // 8 % too. Neither simulator clips: both refuse, with the same sentence.
  for (const auto& [cycle, args] : {std::pair<const char*, const char*>{"wmtc_part1", ""}, {"ece15", "--grade-pct 8"}}) {
    SCOPED_TRACE(cycle);
    const auto [rt, cpp] = both(config("scooter_rex").string(), tables("scooter_rex"), cycle, args);
    EXPECT_EQ(rt.exit_code, 1);
    EXPECT_EQ(cpp.exit_code, 1);
    EXPECT_TRUE(rt.out.empty()) << rt.out;
    const auto tail = [](const std::string& e) { return e.substr(e.find("the motor cannot follow")); };
    ASSERT_NE(rt.err.find("the motor cannot follow"), std::string::npos) << rt.err;
    EXPECT_EQ(tail(rt.err), tail(cpp.err));
    EXPECT_EQ(rt.err.find('\n'), rt.err.size() - 1) << rt.err;
  }
}

TEST_F(CalforgeRtScooter, TextOutputNamesTheRun) {
  const auto r = run_rt("--tables " + shell_quote(tables("scooter_rex").string()) + " --cycle " +
                        shell_quote(cycle_file("ece15")) + " --repeat 2 --grade-pct 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("calforge-rt: scooter_rex_fuzzy, 2 x ece15, grade 5 %, SOC0 65 %, dt 1 s"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("SOC-corrected"), std::string::npos) << r.out;
}

#ifdef CF_CALFORGE_RT_EMBEDDED_SCOOTER_EXE
TEST(CalforgeRtScooterEmbedded, AgreesWithTheCppSimulatorOnTheShippedSystem) {
  // The embedded build compiles in the committed tables/scooter_rex_fuzzy.h and
  // scooter_rex_fuzzy_plant.h, the main job's: the tuned system of the
  // committed FLL and the shipped config. Their floats differ from the
  // doubles by ~6e-8 relative, and so do the results, unless the run meets
  // a knife edge: the tuned system of the 300-cycle run holds the
  // generator's command at its off threshold at a few instants, where the
  // float-rounded map turns it off for a second (3 more starts of 58,500 s
  // on the shipped system; the double map in calforge-rt and the C++
  // simulator agree to every digit). There the starts and their fuel may
  // differ, and every continuous quantity still agrees within 1e-4.
  const std::string fll = shell_quote((cf::test::source_dir() / "tables" / "scooter_rex_fuzzy.fll").string());
  const std::string cfg = shell_quote((cf::test::calib_dir() / "scooter_rex.toml").string());
  struct Case {
    const char* args;
    bool knife_edge;  // starts may differ (at most kMaxExtraStarts), tolerance 1e-4
  };
  constexpr int kMaxExtraStarts = 5;
  for (const Case& run : {Case{"--repeat 300 --grade-pct 5", true}, Case{"--repeat 31 --soc0-pct 100", false}}) {
    SCOPED_TRACE(run.args);
    const std::string common = " --cycle " + shell_quote(cycle_file("ece15")) + " " + run.args + " --json";
    const auto emb = run_rt(common, CF_CALFORGE_RT_EMBEDDED_SCOOTER_EXE);
    const auto cpp = run_calforge("ems simulate --strategy tuned --config " + cfg + " --tables " + fll + common);
    ASSERT_EQ(emb.exit_code, 0) << emb.err;
    ASSERT_EQ(cpp.exit_code, 0) << cpp.err;
    const auto e = nlohmann::json::parse(emb.out), c = nlohmann::json::parse(cpp.out);
    const double tol = run.knife_edge ? 1e-4 : 1e-5;
    for (const char* k : {"soc_end_pct", "soc_std_pct", "genset_energy_kWh", "battery_current_rms_A", "traction_energy_kWh"})
      EXPECT_NEAR(e[k].get<double>(), c[k].get<double>(), tol * std::fabs(c[k].get<double>())) << k;
    // Fuel without the start fuel: the running engine's, which the starts do not decide.
    const double run_fuel_e = e["fuel_g"].get<double>() - e["fuel_start_g"].get<double>();
    const double run_fuel_c = c["fuel_g"].get<double>() - c["fuel_start_g"].get<double>();
    EXPECT_NEAR(run_fuel_e, run_fuel_c, tol * run_fuel_c);
    if (run.knife_edge) {
      EXPECT_LE(std::abs(e["genset_starts"].get<int>() - c["genset_starts"].get<int>()), kMaxExtraStarts);
    } else {
      EXPECT_EQ(e["genset_starts"], c["genset_starts"]);
      EXPECT_NEAR(e["fuel_g"].get<double>(), c["fuel_g"].get<double>(), tol * std::fabs(c["fuel_g"].get<double>()));
    }
  }
  const auto r = run_rt("--tables x.h5 --cycle " + shell_quote(cycle_file("ece15")), CF_CALFORGE_RT_EMBEDDED_SCOOTER_EXE);
  EXPECT_EQ(r.exit_code, 1);
  const auto b = run_rt("--braking active --cycle " + shell_quote(cycle_file("ece15")), CF_CALFORGE_RT_EMBEDDED_SCOOTER_EXE);
  EXPECT_EQ(b.exit_code, 1);
  EXPECT_NE(b.err.find("--braking: only for an EV table file"), std::string::npos) << b.err;
  // The compiled-in set carries the tuned stateful manager too (tuned_state,
  // SPEC C.2): --manager fuzzy_state agrees with the C++ simulator on the
  // committed FLL within the float rounding of the header (its thresholds
  // and maps are floats; a decision at a threshold may move by a step).
  const std::string zfll = shell_quote((cf::test::source_dir() / "tables" / "scooter_rex_fuzzy_state.fll").string());
  for (const char* args : {"--repeat 300 --grade-pct 5", "--repeat 31 --soc0-pct 100"}) {
    SCOPED_TRACE(std::string("fuzzy_state ") + args);
    const std::string common = " --cycle " + shell_quote(cycle_file("ece15")) + " " + args + " --json";
    const auto emb = run_rt(common + " --manager fuzzy_state", CF_CALFORGE_RT_EMBEDDED_SCOOTER_EXE);
    const auto cpp = run_calforge("ems simulate --strategy tuned_state --config " + cfg + " --tables " + zfll + common);
    ASSERT_EQ(emb.exit_code, 0) << emb.err;
    ASSERT_EQ(cpp.exit_code, 0) << cpp.err;
    const auto e = nlohmann::json::parse(emb.out), c = nlohmann::json::parse(cpp.out);
    EXPECT_EQ(e["strategy"], "tuned_state");
    for (const char* k : {"soc_end_pct", "genset_energy_kWh", "battery_current_rms_A", "traction_energy_kWh"})
      EXPECT_NEAR(e[k].get<double>(), c[k].get<double>(), 1e-4 * std::fabs(c[k].get<double>())) << k;
    EXPECT_LE(std::abs(e["genset_starts"].get<int>() - c["genset_starts"].get<int>()), kMaxExtraStarts);
  }
}
#endif

class CalforgeRtScooterBadTables : public CalforgeRtScooter {
 protected:
  fs::path copy(const std::string& name) {
    const fs::path p = tmp_ / (name + ".h5");
    fs::copy_file(tables("scooter_rex"), p);
    return p;
  }
  void set_scalar(const fs::path& f, const char* name, double v) { H5Edit(f).write(name, {v}); }
  TempDir tmp_;
};

const std::string kEce = " --cycle " + shell_quote(cycle_file("ece15")) + " --json";

TEST_F(CalforgeRtScooterBadTables, MissingDatasetOrNoPlant) {
  const fs::path f = copy("missing");
  H5Edit(f).remove("plant_genset_fuel_rate_g_per_s");
  expect_rejected(f, "missing dataset scooter_rex_fuzzy/plant_genset_fuel_rate_g_per_s", kEce);
  const fs::path g = copy("noplant");
  H5Edit(g).remove("plant_scooter_mass_kg");
  expect_rejected(g, "scooter_rex_fuzzy is a fuzzy energy manager without the scooter's plant_* tables", kEce);
  const fs::path h = copy("nomap");
  H5Edit(h).remove("fuzzy_battery_power_kW");
  expect_rejected(h, "missing dataset scooter_rex_fuzzy/fuzzy_battery_power_kW", kEce);
  // The stateful manager is optional in a file, but once its map is there
  // the rest of it must be: a missing threshold is refused.
  const fs::path k = copy("nostop");
  H5Edit(k).remove("fuzzy_state_p_stop_kW");
  expect_rejected(k, "missing dataset scooter_rex_fuzzy/fuzzy_state_p_stop_kW", kEce);
}

TEST_F(CalforgeRtScooterBadTables, NaNOrDisorderInTheFuzzyMap) {
  const fs::path f = copy("nan");
  {
    H5Edit e(f);
    auto v = e.read("fuzzy_battery_power_kW");
    v[5] = std::numeric_limits<double>::quiet_NaN();
    e.write("fuzzy_battery_power_kW", v);
  }
  expect_rejected(f, "fuzzy_battery_power_kW holds nan at index 5: every value must be finite", kEce);
  const fs::path g = copy("order");
  {
    H5Edit e(g);
    auto v = e.read("fuzzy_soc_pct");
    std::swap(v[2], v[3]);
    e.write("fuzzy_soc_pct", v);
  }
  expect_rejected(g, "axis scooter_rex_fuzzy/fuzzy_soc_pct is not strictly increasing: [3]", kEce);
}

TEST_F(CalforgeRtScooterBadTables, UnitOrPlantOutOfRange) {
  const fs::path f = copy("unit");
  H5Edit(f).set_unit("plant_road_load_B_N_per_kmh2", "N/(m/s)^2");
  expect_rejected(f, "plant_road_load_B_N_per_kmh2 has unit \"N/(m/s)^2\": calforge-rt expects \"N/(km/h)^2\"", kEce);
  const fs::path g = copy("soc_range");
  set_scalar(g, "plant_battery_soc_max_frac", 1.5);
  expect_rejected(g, "plant of scooter_rex_fuzzy: plant_battery_soc_max_frac = 1.5: must be in 0 .. 1", kEce);
  const fs::path h = copy("genset");
  set_scalar(h, "plant_genset_power_max_W", 500.0);
  expect_rejected(h, "genset power range must satisfy 0 < min < max", kEce);
  expect_validate_rejects(h, "plant of scooter_rex_fuzzy: genset power range must satisfy 0 < min < max");
  const fs::path i = copy("regen_flag");
  set_scalar(i, "plant_motor_regen", 0.5);
  expect_rejected(i, "plant_motor_regen = 0.5: must be 0 or 1", kEce);
}

// calforge validate loads the scooter's set with calforge-rt's loader too.
TEST_F(CalforgeRtScooterBadTables, ValidateRunsTheRuntimesLoader) {
  const auto r = run_calforge("validate " + shell_quote(tables("scooter_rex").string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("checksums verified; calforge-rt runs scooter_rex_fuzzy (scooter))"), std::string::npos) << r.out;
  // A unit the table file's reader takes but the runtime does not.
  const fs::path f = copy("unit_for_validate");
  H5Edit(f).set_unit("plant_road_load_B_N_per_kmh2", "N/(m/s)^2");
  expect_validate_rejects(f, "plant_road_load_B_N_per_kmh2 has unit \"N/(m/s)^2\": calforge-rt expects \"N/(km/h)^2\"");
}

TEST_F(CalforgeRtScooterBadTables, BadOptionsAndCycles) {
  const fs::path t = tables("scooter_rex");
  const std::string ece = shell_quote(cycle_file("ece15"));
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : {
           Case{"--cycle " + ece + " --braking active", "--braking: only for an EV table file"},
           Case{"--cycle " + ece + " --repeat 0", "--repeat = 0: must be a number in 1 .. 100000"},
           Case{"--cycle " + ece + " --repeat 2.5", "--repeat = 2.5: must be a whole number of cycles"},
           Case{"--cycle " + ece + " --soc0-pct 150", "--soc0-pct = 150: must be a number in 0 .. 100 %"},
           Case{"--cycle " + ece + " --grade-pct nan", "--grade-pct = nan: must be a number in -100 .. 100 %"},
           Case{"--cycle " + ece + " --dt 2", "--dt = 2: must be a number in 0.0001 .. 1 s"},
           Case{"--cycle " + shell_quote(cycle_file("udds")), "km/h is beyond the scooter's top speed 65"},
           Case{"--cycle " + ece + " --manager thermostat", "--manager = thermostat: must be fuzzy or fuzzy_state"},
       }) {
    SCOPED_TRACE(c.args);
    const auto r = run_rt("--tables " + shell_quote(t.string()) + " " + c.args);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
}

}  // namespace

#endif  // CF_CALFORGE_RT_EXE
