// The benchmarks beside the tuner: the DP optimum (a toy problem with a known
// optimum, a lower bound of every strategy, grid convergence, feasibility,
// the replay) and ECMS (charge-sustaining, close to DP).
#include "ems/dp.hpp"

#include <gtest/gtest.h>

#include "ems/fuzzy_io.hpp"

#include <cmath>

#include "ems/ecms.hpp"
#include "ems/report.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const ScooterModel& model() {
  static const ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_rex.toml");
  return m;
}

const EmsDemandProfile& short_run() {  // 10 x ECE-15 on 5 %: 1950 steps
  static const EmsDemandProfile p = make_ems_profile(model(), EmsRunSpec{"ece15", 10, 5.0, 0.65, 1.0});
  return p;
}

DpSettings defaults() { return {model().config.dp.soc_step, model().config.dp.power_step_W}; }

// Constant demand D, a strictly convex fuel curve f(P) = c P^2 sampled on the
// control grid (piecewise linear, kinks at the samples) and a start cost:
// start once, run at D all the way, the battery idle. Any other schedule
// either moves the battery (Rint losses) or mixes powers around D (convexity).
TEST(Dp, ToyProblemConstantDemandConvexFuel) {
  ScooterModel m = model();
  std::vector<double> p, f;
  const double c = 2e-8;  // g/s per W^2: 0.18 g/s at 3 kW
  for (double x = m.genset.power_min_W; x <= m.genset.power_max_W + 1e-9; x += 100) {
    p.push_back(x);
    f.push_back(c * x * x);
  }
  m.genset.fuel_rate_g_per_s = Lut1(Axis(p, "P"), f, "toy fuel");
  m.genset.start_fuel_g = 0.5;
  EmsDemandProfile prof;
  prof.cycle = "toy";
  prof.dt_s = 1;
  const double D = 3000;
  prof.steps.assign(200, EmsDemandStep{});
  for (auto& s : prof.steps) s.motor_W = D;
  const DpResult r = solve_dp(m, prof, 0.65, defaults());
  const double expected = 0.5 + 200 * c * D * D;
  // The schedule found is a real one: never below the optimum (SOC-corrected),
  // and within 3 % of it (measured 2.6 %: the value approximation next to the
  // terminal boundary); the recursion's value within 2 %.
  EXPECT_GE(r.run.fuel_soc_corrected_g, expected - 1e-9);
  CF_EXPECT_CLOSE_REL(r.run.fuel_soc_corrected_g, expected, 0.03);
  CF_EXPECT_CLOSE_REL(r.optimal_fuel_g, expected, 0.02);
  EXPECT_GE(r.run.soc_end, 0.65 - m.config.dp.soc_step);
}

TEST(Dp, LowerBoundOfEveryStrategyOnAShortCycle) {
  const DpResult d = solve_dp(model(), short_run(), 0.65, defaults());
  EXPECT_TRUE(d.fast_path);
  EXPECT_GE(d.run.soc_end, 0.65 - model().config.dp.soc_step);  // the terminal set to one grid step
  // The replay is close to the recursion's value (float cost-to-go, interpolation).
  CF_EXPECT_CLOSE_REL(d.run.fuel_g, d.optimal_fuel_g, 0.02);
  // The tuned systems are the committed ones of tables/ (the main job's).
  ScooterModel m = model();
  m.tuned_fuzzy = read_fuzzy_tables(test::source_dir() / "tables" / "scooter_rex_fuzzy.fll");
  m.tuned_fuzzy_state = read_fuzzy_state_tables(test::source_dir() / "tables" / "scooter_rex_fuzzy_state.fll");
  for (StrategyKind k : {StrategyKind::electric, StrategyKind::thermostat, StrategyKind::follower, StrategyKind::fuzzy,
                         StrategyKind::tuned, StrategyKind::fuzzy_state, StrategyKind::tuned_state, StrategyKind::ecms}) {
    const EmsResult r = simulate_ems(m, short_run(), k, 0.65);
    EXPECT_LE(d.run.fuel_soc_corrected_g, r.fuel_soc_corrected_g) << strategy_name(k);
  }
}

TEST(Dp, RefiningTheGridsChangesTheFuelByLessThanHalfAPercent) {
  // The shipped grids (0.05 % SOC, 0.1 kW) against both halved. Measured:
  // 189.333 g -> 189.299 g (0.02 %). On this 190 g run one generator start
  // (1 g) is 0.5 % of the fuel, so the figure moves in start-sized steps:
  // the SPEC's 0.1 % grid lands on 189.853 g (0.8 % away, the closing note's
  // figure), 0.0125 % / 25 W finds a schedule with one start less (188.279 g).
  EXPECT_EQ(model().config.dp.soc_step, 0.0005);
  const DpResult a = solve_dp(model(), short_run(), 0.65, defaults());
  const DpResult b = solve_dp(model(), short_run(), 0.65, {0.5 * defaults().soc_step, 0.5 * defaults().power_step_W});
  EXPECT_GT(b.soc_points, a.soc_points);
  EXPECT_GT(b.power_levels, a.power_levels);
  const double change = std::fabs(b.run.fuel_soc_corrected_g - a.run.fuel_soc_corrected_g) / a.run.fuel_soc_corrected_g;
  EXPECT_LT(change, 0.005) << a.run.fuel_soc_corrected_g << " g -> " << b.run.fuel_soc_corrected_g << " g";
  RecordProperty("dp_refinement_change_pct", std::to_string(100 * change));
}

TEST(Dp, GeneralPathAgreesWithTheFastPath) {
  // A V_oc curve defeats the fast path; with a flat curve at the same voltage
  // the two paths solve the same problem.
  ScooterModel m = model();
  m.battery.voc_constant = false;
  m.battery.voc_V = Lut1(Axis({0.0, 1.0}, "soc"), {m.battery.voc_const_V, m.battery.voc_const_V}, "flat");
  const EmsDemandProfile p = make_ems_profile(m, EmsRunSpec{"ece15", 2, 5.0, 0.65, 1.0});
  const DpResult a = solve_dp(model(), p, 0.65, defaults());
  const DpResult b = solve_dp(m, p, 0.65, defaults());
  EXPECT_TRUE(a.fast_path);
  EXPECT_FALSE(b.fast_path);
  CF_EXPECT_CLOSE_REL(a.optimal_fuel_g, b.optimal_fuel_g, 1e-9);
}

TEST(Dp, InfeasibleSettingsAndRunsAreErrors) {
  EXPECT_THROW(solve_dp(model(), short_run(), 0.45, defaults()), UserError);  // outside the window
  EXPECT_THROW(solve_dp(model(), short_run(), 0.65, {0.0, 100.0}), UserError);
  // A demand above battery + generator for a long time: no schedule.
  EmsDemandProfile prof;
  prof.cycle = "impossible";
  prof.steps.assign(50, EmsDemandStep{});
  for (auto& s : prof.steps) s.motor_W = 20000;
  try {
    solve_dp(model(), prof, 0.65, defaults());
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("no generator schedule"), std::string::npos) << e.what();
  }
}

TEST(Ecms, ChargeSustainingAndCloseToDp) {
  const auto& c = model().config.ecms;
  const EcmsSettings set{c.power_step_W, c.soc_tolerance, c.iterations_max, c.switch_horizon_s, c.soc_gain};
  const EcmsResult e = run_ecms(model(), short_run(), 0.65, set);
  EXPECT_GE(e.run.soc_end, 0.65);
  EXPECT_LE(e.run.soc_end - 0.65, set.soc_tolerance + 1e-3);  // within the tolerance, or the bracket's jump
  EXPECT_GT(e.s_g_per_J, 0);
  const DpResult d = solve_dp(model(), short_run(), 0.65, defaults());
  const double gap = (e.run.fuel_soc_corrected_g - d.run.fuel_soc_corrected_g) / d.run.fuel_soc_corrected_g;
  EXPECT_GE(gap, 0.0);
  EXPECT_LT(gap, 0.05) << "ECMS " << e.run.fuel_soc_corrected_g << " g, DP " << d.run.fuel_soc_corrected_g << " g";
  RecordProperty("ecms_gap_to_dp_pct", std::to_string(100 * gap));
}

TEST(Ecms, LargerEquivalenceFactorChargesMore) {
  const EcmsSettings set{100.0, 1e-4, 60, 30.0, 1.0};
  const double s0 = model().genset.best_fuel_per_elec_g_per_J;
  EcmsStrategy lo = make_ecms_strategy(model(), 1.0, 0.5 * s0, set), hi = make_ecms_strategy(model(), 1.0, 2 * s0, set);
  const EmsResult a = simulate_ems_with(model(), short_run(), lo, 0.65);
  const EmsResult b = simulate_ems_with(model(), short_run(), hi, 0.65);
  EXPECT_LT(a.soc_end, b.soc_end);
}

}  // namespace
}  // namespace cf
