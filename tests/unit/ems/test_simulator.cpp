// The scooter simulator: the energy balance against closed forms, SOC by
// coulomb counting, thermostat hysteresis, follower correction sign, generator
// limits, shortfall counting, and the paper's qualitative claims on the
// 300-cycle run.
#include "ems/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ems/report.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const ScooterModel& model() {
  static const ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_rex.toml");
  return m;
}

EmsDemandProfile profile(int repeat, double grade_pct, const ScooterModel& m = model()) {
  return make_ems_profile(m, EmsRunSpec{"ece15", repeat, grade_pct, 0.65, 1.0});
}

// Fuel x engine efficiency along the line x generator efficiency + battery
// chemical energy out - in = wheel work (closed forms) + losses, to 0.1 %.
void expect_energy_balance(const ScooterModel& m, const EmsDemandProfile& p, StrategyKind k, double soc0) {
  EmsTrace t;
  const EmsResult r = simulate_ems(m, p, k, soc0, &t);
  const Genset& g = m.genset;
  double fuel_to_bus = 0;  // sum fuel_rate dt LHV eta_engine(P) eta_gen
  for (std::size_t i = 0; i < t.time_s.size(); ++i) {
    if (t.genset_on[i] == 0) continue;
    const double P = t.genset_power_W[i];
    const double fuel = t.fuel_rate_g_per_s[i] * p.dt_s;
    const double eta_engine = (P / g.efficiency) / (g.fuel_rate_g_per_s.clamped(P) * g.fuel_lhv_J_per_g);
    fuel_to_bus += fuel * g.fuel_lhv_J_per_g * eta_engine * g.efficiency;
  }
  const double battery = battery_energy_between_J(m.battery, soc0, r.soc_end);  // from SOC alone
  const double wheel = p.kinetic_J + p.grade_J + p.rolling_J + p.aero_J;      // closed forms
  const auto& e = r.energy;
  const double losses = e.transmission_loss_J + e.motor_loss_J + e.brake_J + e.battery_loss_J + e.genset_curtailed_J;
  const double sources = fuel_to_bus + battery + e.unmet_J + e.envelope_shortfall_J;
  const double sinks = wheel + losses;
  SCOPED_TRACE(strategy_name(k));
  EXPECT_GT(sinks, 0);
  EXPECT_LE(std::fabs(sources - sinks), 1e-3 * sinks) << "sources " << sources << " J, sinks " << sinks << " J";
  // The wheel work the simulator summed equals the closed forms.
  CF_EXPECT_CLOSE_REL(e.wheel_traction_J - e.wheel_braking_J, wheel, 1e-9);
  // The chemical energy it summed (V_oc at each step's start x I dt) equals the
  // SOC change: exactly for a constant V_oc, to the step's resolution on the curve.
  CF_EXPECT_CLOSE(e.battery_chemical_J, battery, (m.battery.voc_constant ? 1e-9 : 1e-3) * std::fabs(sinks));
}

TEST(ScooterSim, EnergyBalanceClosesForEveryStrategy) {
  const EmsDemandProfile p = profile(20, 5.0);
  for (StrategyKind k : {StrategyKind::electric, StrategyKind::thermostat, StrategyKind::follower, StrategyKind::fuzzy})
    expect_energy_balance(model(), p, k, k == StrategyKind::thermostat ? 0.505 : 0.65);
}

// WMTC part 1 on 2 % needs more torque than the envelope at a few steps: an
// error by default; capped, those steps run at the envelope torque, are
// counted, and the missing wheel work closes the energy balance as a source.
TEST(ScooterSim, MotorEnvelopeCappedStepsAreFlaggedAndTheBalanceCloses) {
  const std::string wmtc = (test::calib_dir() / "cycles" / "wmtc_part1.csv").string();
  EXPECT_THROW(make_ems_profile(model(), EmsRunSpec{wmtc, 1, 2.0, 0.65, 1.0}), UserError);
  const EmsDemandProfile p = make_ems_profile(model(), EmsRunSpec{wmtc, 1, 2.0, 0.65, 1.0, true});
  EXPECT_EQ(p.envelope_capped_steps, 5);  // measured: 5 of 600 steps, worst at t = 223 s
  CF_EXPECT_CLOSE(p.envelope_worst_time_s, 223.0, 1e-9);
  EXPECT_GT(p.envelope_torque_excess_max, 0.0);
  double traction = 0, shortfall = 0;
  int flagged = 0;
  for (const auto& s : p.steps) {
    traction += s.wheel_W > 0 ? s.wheel_W * p.dt_s : 0.0;
    shortfall += s.envelope_shortfall_W * p.dt_s;
    if (s.envelope_shortfall_W > 0) {
      ++flagged;
      // At the envelope: the drive's shaft power is the envelope's at that speed.
      EXPECT_LT(s.envelope_shortfall_W, s.wheel_W);
    }
  }
  EXPECT_EQ(flagged, p.envelope_capped_steps);
  CF_EXPECT_CLOSE_REL(shortfall, p.envelope_shortfall_J, 1e-12);
  EXPECT_GT(shortfall, 0.0);
  EXPECT_LT(shortfall, 0.01 * traction);  // a small share of the wheel work
  for (StrategyKind k : {StrategyKind::electric, StrategyKind::fuzzy}) {
    expect_energy_balance(model(), p, k, 0.65);
    const EmsResult r = simulate_ems(model(), p, k, 0.65);
    EXPECT_EQ(r.envelope_capped_steps, p.envelope_capped_steps);
    EXPECT_EQ(r.energy.envelope_shortfall_J, p.envelope_shortfall_J);
  }
  // A trace the envelope can follow is the same profile with or without capping.
  const EmsDemandProfile a = profile(2, 5.0);
  const EmsDemandProfile b = make_ems_profile(model(), EmsRunSpec{"ece15", 2, 5.0, 0.65, 1.0, true});
  EXPECT_EQ(b.envelope_capped_steps, 0);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) EXPECT_EQ(a.steps[i].motor_W, b.steps[i].motor_W);
}

TEST(ScooterSim, EnergyBalanceClosesWithTheLifepoCurve) {
  const auto file = test::calib_dir() / "scooter_rex.toml";
  test::TempDir dir;
  std::string text = test::read_text(file);
  text.replace(text.find("voc_model = \"constant\""), 22, "voc_model = \"curve\"   ");
  std::filesystem::copy(test::calib_dir() / "components", dir / "components");
  std::filesystem::copy(test::calib_dir() / "cycles", dir / "cycles");  // the tuner's WMTC validation run
  test::write_text(dir / "scooter_rex.toml", text);
  const ScooterModel m = load_scooter_config(dir / "scooter_rex.toml");
  ASSERT_FALSE(m.battery.voc_constant);
  expect_energy_balance(m, profile(10, 5.0, m), StrategyKind::fuzzy, 0.65);
}

TEST(ScooterSim, SocIsCoulombCountingOfTheCurrent) {
  const EmsDemandProfile p = profile(10, 5.0);
  EmsTrace t;
  const EmsResult r = simulate_ems(model(), p, StrategyKind::follower, 0.65, &t);
  double soc = 0.65;
  for (std::size_t i = 0; i < t.time_s.size(); ++i) {
    // I from the recorded terminal power and voltage (P = V I), not the current column.
    const double I = t.battery_power_W[i] == 0 ? 0.0 : t.battery_power_W[i] / t.battery_voltage_V[i];
    soc -= I * p.dt_s / (3600 * 31.5);
    ASSERT_NEAR(100 * soc, t.soc_pct[i], 1e-9) << "step " << i;
  }
  CF_EXPECT_CLOSE(soc, r.soc_end, 1e-11);
}

TEST(ScooterSim, ThermostatSwitchesExactlyAtItsThresholds) {
  ThermostatStrategy s{0.5, 0.8, 2500};
  s.reset(0.65);
  EXPECT_FALSE(s({0.65, 0, {}}).on);
  EXPECT_FALSE(s({0.5, 0, {}}).on);      // at the threshold: not below it
  EXPECT_TRUE(s({0.4999999, 0, {}}).on);  // below: on
  EXPECT_TRUE(s({0.79, 0, {}}).on);       // inside: stays on (hysteresis)
  EXPECT_TRUE(s({0.8, 0, {}}).on);
  EXPECT_FALSE(s({0.8000001, 0, {}}).on);  // above: off
  EXPECT_FALSE(s({0.6, 0, {}}).on);        // inside: stays off
  // In a run: every switch happens on the step after SOC crossed a threshold.
  const EmsDemandProfile p = profile(60, 5.0);
  EmsTrace t;
  const EmsResult r = simulate_ems(model(), p, StrategyKind::thermostat, 0.65, &t);
  EXPECT_GE(r.genset_starts, 2);
  int switches = 0;
  for (std::size_t i = 1; i < t.time_s.size(); ++i) {
    const double soc_prev = t.soc_pct[i - 1];
    const bool on = t.genset_on[i] != 0, was = t.genset_on[i - 1] != 0;
    if (soc_prev < 50) EXPECT_TRUE(on) << i;
    else if (soc_prev > 80) EXPECT_FALSE(on) << i;
    else EXPECT_EQ(on, was) << i;
    switches += on != was;
  }
  EXPECT_GE(switches, 3);
  EXPECT_GT(r.soc_min, 0.49);
  EXPECT_LT(r.soc_max, 0.81);
}

TEST(ScooterSim, FollowerCorrectionSteersToMidWindow) {
  FollowerStrategy f{0.5, 0.8, 1000, 1000, 5500};
  EXPECT_EQ(f.correction_W(0.65), 0.0);
  EXPECT_GT(f.correction_W(0.6), 0.0);  // below the middle: more generator power
  EXPECT_LT(f.correction_W(0.7), 0.0);  // above: less
  CF_EXPECT_CLOSE(f.correction_W(0.5), 1000, 1e-9);
  CF_EXPECT_CLOSE(f.correction_W(0.8), -1000, 1e-9);
  EXPECT_EQ(f.correction_W(0.1), 1000.0);  // clamped outside the window
  EXPECT_GT(f({0.6, 2000, {}}).power_W, f({0.7, 2000, {}}).power_W);
  EXPECT_FALSE(f({0.75, 1200, {}}).on);  // 1200 - 667 < 1 kW minimum: off
}

TEST(ScooterSim, GeneratorNeverBreaksItsRateLimitOrMinimum) {
  const EmsDemandProfile p = profile(30, 5.0);
  const Genset& g = model().genset;
  for (StrategyKind k : {StrategyKind::thermostat, StrategyKind::follower, StrategyKind::fuzzy}) {
    EmsTrace t;
    simulate_ems(model(), p, k, 0.55, &t);
    SCOPED_TRACE(strategy_name(k));
    for (std::size_t i = 0; i < t.time_s.size(); ++i) {
      if (t.genset_on[i] == 0) {
        ASSERT_EQ(t.genset_power_W[i], 0.0);
        continue;
      }
      ASSERT_GE(t.genset_power_W[i], g.power_min_W) << i;
      ASSERT_LE(t.genset_power_W[i], g.power_max_W) << i;
      if (i > 0 && t.genset_on[i - 1] != 0)
        ASSERT_LE(std::fabs(t.genset_power_W[i] - t.genset_power_W[i - 1]), g.rate_limit_W_per_s * p.dt_s * (1 + 1e-12)) << i;
    }
  }
}

TEST(ScooterSim, ShortfallIsCountedNeverNaN) {
  // Battery only from 5 % SOC on a 5 % grade: it empties, demand goes unmet.
  const EmsDemandProfile p = profile(10, 5.0);
  EmsTrace t;
  const EmsResult r = simulate_ems(model(), p, StrategyKind::electric, 0.05, &t);
  EXPECT_GT(r.unmet_steps, 0);
  EXPECT_GT(r.energy.unmet_J, 0);
  EXPECT_GE(r.soc_end, 0.0);
  double unmet = 0;
  for (std::size_t i = 0; i < t.time_s.size(); ++i) {
    ASSERT_TRUE(std::isfinite(t.battery_current_A[i]) && std::isfinite(t.soc_pct[i]));
    ASSERT_GE(t.soc_pct[i], 0.0);
    unmet += t.unmet_power_W[i] * p.dt_s;
  }
  CF_EXPECT_CLOSE_REL(unmet, r.energy.unmet_J, 1e-12);
  // The battery never exceeds its current limits.
  EXPECT_LE(r.battery_current_max_A, 150 * (1 + 1e-9));
  EXPECT_GE(r.battery_current_min_A, -60 * (1 + 1e-9));
}

TEST(ScooterSim, SteepGradeIsRejectedWithWhere) {
  try {
    profile(1, 30.0);
    FAIL() << "no error";
  } catch (const UserError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].where, "--grade-pct");
    EXPECT_NE(e.problems()[0].message.find("at t = "), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_soc0(model(), 1.2), UserError);
  EXPECT_THROW(check_soc0(model(), -0.01), UserError);
}

// SPEC B.4 (2) and the paper's qualitative claims; our numbers are in the closing note.
TEST(ScooterSim, PaperClaimsOnThe300CycleRun) {
  const EmsDemandProfile p = profile(300, 5.0);
  ASSERT_EQ(p.steps.size(), 58500u);
  const EmsResult fz = simulate_ems(model(), p, StrategyKind::fuzzy, 0.65);
  const EmsResult th = simulate_ems(model(), p, StrategyKind::thermostat, 0.65);
  EXPECT_GE(fz.soc_min, 0.50);
  EXPECT_LE(fz.soc_max, 0.80);
  EXPECT_LT(fz.battery_current_max_A - fz.battery_current_min_A, th.battery_current_max_A - th.battery_current_min_A);
  EXPECT_EQ(fz.unmet_steps, 0);
  EXPECT_EQ(th.unmet_steps, 0);
  EXPECT_NEAR(p.distance_m / 1000, 304.4, 0.1);  // the shipped ECE-15 trace: 1.0146 km per cycle
}

}  // namespace
}  // namespace cf
