// The stateful fuzzy energy manager `fuzzy_state` (SPEC C.2, issue 20):
// the state machine (start, stop, minimum on-time) on hand-made traces, the
// runtime's map form against the 84-rule form to 1e-12 along long runs, the
// runtime's refusals, the config's rule tables, and the shipped system on
// the paper's 300-cycle run against the baselines and DP.
#include "ems/fuzzy_state.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "cf_table.h"
#include "ems/report.hpp"
#include "ems/scooter_config.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

// The hand-built default (calib/scooter_rex.toml [fuzzy_state]): off, it asks
// for 2.5 kW up to 50 % SOC and -0.5 kW from 52 %; on, 2.5 kW up to 52 %,
// 1.5 kW at 78 %, -0.5 kW from 80 %; thresholds 1 kW, minimum on-time 120 s.
const FuzzyStateSystem& hand() {
  static const FuzzyStateSystem f = FuzzyStateSystem::hand_default();
  return f;
}

struct Step {
  bool on;
  double on_time_s, p_re_kW;
};
Step runtime_step(const cf_fuzzy_state& s, cf_fuzzy_state_mem& g, double soc, double pm, double dt) {
  double p = -1;
  EXPECT_EQ(cf_fuzzy_state_step(&s, &g, soc, pm, dt, &p), CF_OK);
  return {g.on != 0, g.on_time_s, p};
}

TEST(FuzzyState, StartsBelowTheThresholdStopsAboveItAfterTheMinimumOnTime) {
  const cf_fuzzy_state s = fuzzy_state_runtime(hand());
  cf_fuzzy_state_mem g;
  cf_fuzzy_state_reset(&g, 0);
  // Off at 60 % SOC: the off-table asks for -0.5 kW, below p_start: stays off.
  for (int k = 0; k < 10; ++k) {
    const Step st = runtime_step(s, g, 60.0, 2.0, 1.0);
    EXPECT_FALSE(st.on);
    EXPECT_EQ(st.p_re_kW, 0.0);
  }
  // At 45 % the off-table asks for 2.5 kW: it starts, and asks for it.
  Step st = runtime_step(s, g, 45.0, 2.0, 1.0);
  EXPECT_TRUE(st.on);
  CF_EXPECT_CLOSE(st.p_re_kW, 2.5, 1e-12);
  EXPECT_EQ(st.on_time_s, 1.0);
  // At 90 % the on-table asks for -0.5 kW < p_stop, but the minimum on-time
  // (120 s) holds it on: it stops at the first step that begins with 120 s run.
  int on_steps = 1;
  while (true) {
    st = runtime_step(s, g, 90.0, 2.0, 1.0);
    if (!st.on) break;
    ++on_steps;
    CF_EXPECT_CLOSE(st.p_re_kW, -0.5, 1e-12);  // the request; the plant clamps it into its range
    ASSERT_LT(on_steps, 1000);
  }
  EXPECT_EQ(on_steps, 120);
  EXPECT_EQ(st.p_re_kW, 0.0);
  EXPECT_EQ(st.on_time_s, 0.0);
  // Running at 70 %: 2.5 kW falling towards 1.5 kW at 78 % (on-table), never stops.
  cf_fuzzy_state_reset(&g, 1);
  for (int k = 0; k < 500; ++k) EXPECT_TRUE(runtime_step(s, g, 70.0, 3.0, 1.0).on);
  CF_EXPECT_CLOSE(runtime_step(s, g, 78.0, 3.0, 1.0).p_re_kW, 1.5, 1e-12);
}

// The ECU's map form (two bilinear maps + the state machine) is the rule
// form (84 rules, product inference, centre average) to 1e-12, decision for
// decision, along 200 000 steps of a random walk that crosses every
// threshold, and for a moved (tuned-like) system as well.
TEST(FuzzyState, MapFormEqualsRuleFormAlongLongRuns) {
  FuzzyStateSystem moved = hand();
  for (auto& c : moved.singletons_kW) c *= 0.93;
  moved.singletons_kW[0] -= 0.2;
  moved.pm_peaks_kW = {-0.7, 0.9, 2.2, 2.9, 4.1, 5.3};
  moved.p_start_kW = 0.7;
  moved.p_stop_kW = 1.3;
  moved.min_on_time_s = 37.0;
  for (const FuzzyStateSystem* f : {&hand(), static_cast<const FuzzyStateSystem*>(&moved)}) {
    const cf_fuzzy_state s = fuzzy_state_runtime(*f);
    cf_fuzzy_state_mem g;
    cf_fuzzy_state_reset(&g, 0);
    FuzzyStateDecision r{false, 0.0, 0.0};
    std::mt19937 rng(7);
    std::normal_distribution<double> dsoc(0.0, 0.4), dpm(0.0, 0.6);
    double soc = 65.0, pm = 1.0;
    int starts = 0;
    for (int k = 0; k < 200000; ++k) {
      // Beyond the end sets too, reflected at the walk's bounds (a clamp would
      // sit on a bound for many steps, and at P_m = 7 kW the default asks for
      // exactly p_start: a knife edge where round-off decides).
      auto reflect = [](double x, double lo, double hi) { return x > hi ? 2 * hi - x : (x < lo ? 2 * lo - x : x); };
      soc = reflect(soc + dsoc(rng), -4.9, 104.9);
      pm = reflect(pm + dpm(rng), -2.9, 6.9);
      const bool was_on = r.on;
      r = fuzzy_state_step_rules(*f, r.on, r.on_time_s, soc, pm, 1.0);
      const Step m = runtime_step(s, g, soc, pm, 1.0);
      ASSERT_EQ(m.on, r.on) << k << ": SOC " << soc << " %, P_m " << pm << " kW";
      ASSERT_EQ(m.on_time_s, r.on_time_s) << k;
      ASSERT_NEAR(m.p_re_kW, r.p_re_kW, 1e-12) << k;
      starts += !was_on && r.on;
    }
    EXPECT_GT(starts, 10);
  }
}

TEST(FuzzyState, RuntimeRefusesBadCalibrationsAndInputsAndChangesNothing) {
  const FuzzyStateSystem& f = hand();
  cf_fuzzy_state s = fuzzy_state_runtime(f);
  const cf_fuzzy_state before = s;
  std::array<double, kFuzzyRules> map{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cf_fuzzy_state_bind(&s, f.soc_peaks_pct.data(), f.pm_peaks_kW.data(), map.data(), map.data(), nan, 1.0,
                                10.0),
            CF_ERR_BADPARAM);
  EXPECT_EQ(cf_fuzzy_state_bind(&s, f.soc_peaks_pct.data(), f.pm_peaks_kW.data(), map.data(), map.data(), 1.0, 1.0,
                                -1.0),
            CF_ERR_BADPARAM);
  EXPECT_EQ(cf_fuzzy_state_bind(&s, f.soc_peaks_pct.data(), f.pm_peaks_kW.data(), map.data(), nullptr, 1.0, 1.0, 1.0),
            CF_ERR_NULL);
  std::array<double, kFuzzySocSets> disorder = f.soc_peaks_pct;
  std::swap(disorder[2], disorder[3]);
  EXPECT_EQ(cf_fuzzy_state_bind(&s, disorder.data(), f.pm_peaks_kW.data(), map.data(), map.data(), 1.0, 1.0, 1.0),
            CF_ERR_AXIS_ORDER);
  EXPECT_EQ(std::memcmp(&s, &before, sizeof s), 0);
  cf_fuzzy_state_mem g;
  cf_fuzzy_state_reset(&g, 1);
  g.on_time_s = 5.0;
  double p = 3.0;
  EXPECT_EQ(cf_fuzzy_state_step(&s, &g, nan, 1.0, 1.0, &p), CF_ERR_BADINPUT);
  EXPECT_EQ(cf_fuzzy_state_step(&s, &g, 50.0, 1.0, 0.0, &p), CF_ERR_BADINPUT);
  EXPECT_EQ(p, 0.0);
  EXPECT_EQ(g.on, 1);
  EXPECT_EQ(g.on_time_s, 5.0);
  EXPECT_EQ(cf_fuzzy_state_step(nullptr, &g, 50.0, 1.0, 1.0, &p), CF_ERR_NULL);
}

TEST(FuzzyState, ConfigReadsBothTablesAndNamesABadEntry) {
  const ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_rex.toml");
  EXPECT_EQ(m.fuzzy_state.rules_off, hand().rules_off);
  EXPECT_EQ(m.fuzzy_state.rules_on, hand().rules_on);
  EXPECT_EQ(m.fuzzy_state.min_on_time_s, 120.0);
  test::TempDir d;
  std::filesystem::copy(test::calib_dir(), d.path(), std::filesystem::copy_options::recursive);
  std::string text = test::read_text(d / "scooter_rex.toml");
  const std::string row = "  [5, 6, 7, 8, 9, 10],      # FI  (78 %): P_re 1.5 kW";
  const auto at = text.find(row);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, row.size(), "  [5, 6, 7, 8, 9, 13],");
  test::write_text(d / "scooter_rex.toml", text);
  try {
    load_scooter_config(d / "scooter_rex.toml");
    FAIL() << "not refused";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("fuzzy_state.rules_on[4]"), std::string::npos) << e.what();
  }
}

// The calibration in the scooter's TableSet (and so in its HDF5 file, C
// header, DCM, A2L, CDFX and CSV): the two maps on the system's own set
// centres are the engines' consequents exactly, the thresholds are there,
// and the runtime's float 2-D lookup of an exported map agrees with the
// double cf_fuzzy_state map to float precision.
TEST(FuzzyState, TheScooterTableSetCarriesBothMapsAndTheThresholds) {
  const ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_rex.toml");
  const TableSet t = scooter_table_set(m);
  const FuzzyStateSystem& z = m.fuzzy_state;
  const cf_fuzzy_state rt = fuzzy_state_runtime(z);
  for (const bool running : {false, true}) {
    SCOPED_TRACE(running ? "on" : "off");
    const Table& map = t.table(std::string("fuzzy_state_") + (running ? "on" : "off") + "_battery_power_kW");
    ASSERT_EQ(map.axes.size(), 2u);
    EXPECT_EQ(map.axes[0].breakpoints, std::vector<double>(z.soc_peaks_pct.begin(), z.soc_peaks_pct.end()));
    EXPECT_EQ(map.axes[1].breakpoints, std::vector<double>(z.pm_peaks_kW.begin(), z.pm_peaks_kW.end()));
    const FuzzySystem e = z.engine(running);
    for (std::size_t i = 0; i < kFuzzySocSets; ++i)
      for (std::size_t j = 0; j < kFuzzyPmSets; ++j) EXPECT_EQ(map.values[i * kFuzzyPmSets + j], e.consequent_kW(i, j));
    std::vector<float> x(map.axes[0].breakpoints.begin(), map.axes[0].breakpoints.end());
    std::vector<float> y(map.axes[1].breakpoints.begin(), map.axes[1].breakpoints.end());
    std::vector<float> v(map.values.begin(), map.values.end());
    cf_table2 tab;
    ASSERT_EQ(cf_table2_bind(&tab, x.data(), x.size(), y.data(), y.size(), v.data(), v.size()), CF_OK);
    const cf_fuzzy_map& fm = running ? rt.on : rt.off;
    for (double soc : {-3.0, 10.0, 45.0, 51.0, 65.0, 79.0, 99.0, 104.0})
      for (double pm : {-1.0, 0.3, 2.5, 4.9, 6.5})
        EXPECT_NEAR(cf_table2_lookup(&tab, static_cast<float>(soc), static_cast<float>(pm)),
                    cf_fuzzy_map_eval(&fm, soc, pm), 2e-5 * 6.0)
            << soc << " " << pm;
  }
  EXPECT_EQ(t.table("fuzzy_state_p_start_kW").values.at(0), z.p_start_kW);
  EXPECT_EQ(t.table("fuzzy_state_p_stop_kW").values.at(0), z.p_stop_kW);
  EXPECT_EQ(t.table("fuzzy_state_min_on_time_s").values.at(0), z.min_on_time_s);
}

// The shipped hand-built system on the paper's run (300 x ECE-15 at 5 %,
// scooter_rex): long on/off episodes like DP's, above DP (a lower bound) and
// below the memoryless default.
TEST(FuzzyState, ShippedSystemRunsLongEpisodesAboveDp) {
  const ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_rex.toml");
  const EmsDemandProfile p = make_ems_profile(m, EmsRunSpec{"ece15", 300, 5.0, 0.65, 1.0});
  const EmsResult st = simulate_ems(m, p, StrategyKind::fuzzy_state, 0.65);
  const EmsResult fz = simulate_ems(m, p, StrategyKind::fuzzy, 0.65);
  const EmsResult dp = simulate_ems(m, p, StrategyKind::dp, 0.65);
  EXPECT_LT(st.genset_starts, 50);
  EXPECT_GT(st.genset_starts, 1);
  EXPECT_LT(st.fuel_soc_corrected_g, fz.fuel_soc_corrected_g);
  EXPECT_GE(st.fuel_soc_corrected_g, dp.fuel_soc_corrected_g);
  EXPECT_EQ(st.unmet_steps, 0);
}

}  // namespace
}  // namespace cf
