// The EV forward simulator against closed forms and its own ledger (issue 3):
// constant-deceleration stops, energy balances on the shipped cycles, the
// battery's stored energy, the regen table as a hard limit, speed tracking,
// and convergence in dt.
#include "ev/ev_sim.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "ev/experiments.hpp"
#include "models/longitudinal.hpp"
#include "pipeline/regen_build.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

constexpr double kKmh = 3.6;

struct Fixture {
  RegenBuild build;
  RegenLimit limit;
};
const Fixture& fixture() {
  static const Fixture f = [] {
    // The grid method: the thesis's sweep, fast enough for every test process
    // (ctest runs each test alone); any valid tau* table serves these tests.
    RegenBuildOptions o;
    o.method = "grid";
    Fixture x{build_regen(test::calib_dir() / "ev_thesis.toml", o), {}};
    x.limit = regen_limit_from_tables(x.build.tables, "test", 25.0);
    return x;
  }();
  return f;
}
const EvModel& model() { return fixture().build.model; }

// The thesis car with a lower gear and a harder brake pedal, for US06: 129
// km/h is beyond the shipped gear's top speed (115 km/h, a bad input of the
// CLI), and US06 brakes at up to 3.1 m/s^2, more than G_brk = 4000 N asks.
const EvModel& us06_model() {
  static const EvModel m = [] {
    EvModel x = model();
    x.config.drivetrain.gear_ratio = 6.5;
    x.config.driver.brake_gain_N = 6000.0;
    return x;
  }();
  return m;
}

SimResult run(const EvModel& m, const Cycle& c, Braking b, std::optional<double> dt = std::nullopt,
              bool trace = false) {
  SimOptions o;
  o.braking = b;
  o.dt_s = dt;
  o.trace = trace;
  return simulate_ev(m, fixture().limit, c, o);
}

// Cached runs of the shipped cycles (each is used by several tests).
const SimResult& cycle_run(const std::string& name, Braking b) {
  static std::map<std::pair<std::string, Braking>, SimResult> cache;
  auto key = std::make_pair(name, b);
  auto it = cache.find(key);
  if (it == cache.end()) {
    // Cycles faster than the shipped gear's 115 km/h run on the lower gear.
    const bool fast = name == "us06" || name == "nedc" || name == "eudc" || name == "wltc3" || name == "wltc3a" ||
                      name == "wmtc";
    const EvModel& m = fast ? us06_model() : model();
    it = cache.emplace(key, run(m, load_cycle(name), b, std::nullopt, name == "ftp75")).first;
  }
  return it->second;
}

TEST(EvSim, ConstantDecelerationStopMatchesClosedForms) {
  const VehicleParams& v = model().config.vehicle;
  const double m_eq = equivalent_mass_kg(v);
  for (double v0_kmh : {30.0, 60.0, 90.0}) {
    for (double T : {10.0, 15.0, 20.0}) {
      const double v0 = v0_kmh / kKmh;
      for (Braking b : {Braking::kActive, Braking::kPassive}) {
        SCOPED_TRACE(std::to_string(v0_kmh) + " km/h in " + std::to_string(T) + " s, " + braking_name(b));
        const SimResult r = run(model(), constant_slope_stop(v0, T), b);
        ASSERT_EQ(r.stops.size(), 1u);
        const StopRecord& s = r.stops[0];
        EXPECT_EQ(s.t_start_s, 100.0 - T);
        const double aero = 0.5 * v.air_density_kg_m3 * v.drag_coefficient * v.frontal_area_m2 * v0 * v0 * v0 * T / 4;
        const double roll = v.rolling_resistance * v.mass_kg * v.gravity_mps2 * v0 * T / 2;
        CF_EXPECT_CLOSE_REL(s.e_kin_start_J, 0.5 * m_eq * v0 * v0, 0.005);
        // Both strategies follow the ramp (the friction brake makes up what
        // the motor does not give): the closed forms to 0.5 %.
        CF_EXPECT_CLOSE_REL(s.e_aero_J, aero, 0.005);
        CF_EXPECT_CLOSE_REL(s.e_roll_J, roll, 0.005);
        EXPECT_LT(r.speed_error_max_mps * kKmh, 0.1);
        EXPECT_LT(r.ledger.wheel_balance().rel_error, 1e-9);
      }
    }
  }
}

// SPEC A.1: the thesis car has no rotating mass (its table 4-5 kinetic
// energies are 1/2 1400 V^2), ev_realistic 4 x 9.525 kg: m_eq = m_v + m_rot.
TEST(EvSim, KineticEnergyUsesTheConfiguredRotatingMassOnly) {
  EXPECT_EQ(model().config.vehicle.rotating_mass_kg, 0.0);
  EXPECT_EQ(equivalent_mass_kg(model().config.vehicle), 1400.0);
  const SimResult r = run(model(), constant_slope_stop(90 / kKmh, 10), Braking::kActive);
  CF_EXPECT_CLOSE_REL(r.stops.at(0).e_kin_start_J, 0.5 * 1400.0 * 25.0 * 25.0, 1e-9);
  const EvModel real = load_ev_config(test::calib_dir() / "ev_realistic.toml");
  EXPECT_EQ(equivalent_mass_kg(real.config.vehicle), 1400.0 + 38.1);
}

TEST(EvSim, StopHarderThanTheBrakePedalAsksIsReportedAsTrackingError) {
  // 90 km/h in 5 s = 5 m/s^2 = 7000 N; a full pedal asks G_brk = 4000 N.
  const SimResult r = run(model(), constant_slope_stop(90 / kKmh, 5), Braking::kActive);
  EXPECT_GT(r.speed_error_max_mps * kKmh, 10.0);
  EXPECT_LT(r.ledger.wheel_balance().rel_error, 1e-9);
}

// SPEC A.6 passive share, in closed form: a car with no road load, a motor of
// constant efficiency and a regen limit that never binds, stopping at a
// constant a from v0. The driver asks F_cmd = m a, the motor gives BPR_p F_cmd
// at the wheel, the drivetrain passes eta_t of it to the shaft and the motor
// eta_m of that to the inverter: E_reg = BPR_p eta_t eta_m 1/2 m v0^2.
TEST(EvSim, PassiveShareStopRecoversTheClosedForm) {
  EvModel m = model();
  VehicleParams& v = m.config.vehicle;
  v.rolling_resistance = 0.0;
  v.air_density_kg_m3 = 0.0;
  m.config.blending.sample_time_s = m.config.simulation.dt_s;  // no hold lag at the start of the stop
  const double eta_m = 0.9;
  // A constant efficiency as a loss map: loss = (1 - eta) tau w at every
  // node, which bilinear interpolation reproduces exactly (tau w is bilinear).
  const Lut2& g = m.motor.gen_loss_W;
  std::vector<double> loss;
  for (double w : g.x().values())
    for (double tau : g.y().values()) loss.push_back((1 - eta_m) * tau * w);
  m.motor.gen_loss_W = Lut2(g.x(), g.y(), loss);
  RegenLimit wide = fixture().limit;
  const Axis& x = wide.torque_Nm.x();
  const Axis& y = wide.torque_Nm.y();
  wide.torque_Nm = Lut2(x, y, std::vector<double>(x.size() * y.size(), 200.0));
  const double share = m.config.blending.passive_regen_share;
  ASSERT_EQ(share, 0.0575);
  for (double v0_kmh : {30.0, 60.0, 90.0}) {
    for (double T : {10.0, 20.0}) {
      SCOPED_TRACE(std::to_string(v0_kmh) + " km/h in " + std::to_string(T) + " s");
      const double v0 = v0_kmh / kKmh;
      SimOptions o;
      o.braking = Braking::kPassive;
      const SimResult r = simulate_ev(m, wide, constant_slope_stop(v0, T), o);
      const double expected = share * m.config.drivetrain.efficiency * eta_m * 0.5 * v.mass_kg * v0 * v0;
      CF_EXPECT_CLOSE_REL(r.stops.at(0).e_reg_J, expected, 0.01);
      // The rest of the braking is friction, and the car follows the ramp.
      CF_EXPECT_CLOSE_REL(r.stops.at(0).e_brake_friction_J, (1 - share) * 0.5 * v.mass_kg * v0 * v0, 0.01);
      EXPECT_LT(r.speed_error_max_mps * kKmh, 0.1);
    }
  }
}

// SPEC A.6 "curve": the friction force comes from the pedal curve and the
// motor fills the demand above it. With the thesis's curve (above the linear
// demand everywhere) it recovers nothing; with a curve at half that force it
// recovers the gap, and the friction force is the curve's.
TEST(EvSim, PassiveCurveModelRecoversOnlyAboveTheCurve) {
  EvModel m = model();
  m.config.blending.passive_model = "curve";
  m.config.driver.brake_gain_N = 2011.7;  // the first spec's G_brk: the curve lies above the line
  const SimResult none = run(m, load_cycle("ece15"), Braking::kPassive);
  EXPECT_EQ(none.ledger.e_reg_J, 0.0);
  m.config.driver.brake_gain_N = 4000.0;
  m.config.brake.friction_scale = 0.5;  // full pedal 1005.85 N of friction, 4000 N asked
  const SimResult some = run(m, load_cycle("ece15"), Braking::kPassive, std::nullopt, true);
  EXPECT_GT(some.ledger.e_reg_J, 0.0);
  EXPECT_LT(some.ledger.wheel_balance().rel_error, 1e-9);
  EXPECT_LT(some.speed_error_max_mps * kKmh, 0.5);
  // Friction stays on the scaled curve: never above its full-pedal force.
  for (double f : some.trace.friction_force_N) EXPECT_LE(f, 0.5 * 2011.7 + 1e-9);
  const SimResult active = run(m, load_cycle("ece15"), Braking::kActive);
  EXPECT_GT(active.ledger.e_reg_J, some.ledger.e_reg_J);
}

class EvBalance : public ::testing::TestWithParam<std::tuple<std::string, Braking>> {};

TEST_P(EvBalance, ClosesOnShippedCycle) {
  const auto& [name, b] = GetParam();
  const SimResult& r = cycle_run(name, b);
  const auto wheel = r.ledger.wheel_balance();
  const auto pt = r.ledger.powertrain_balance();
  EXPECT_LT(wheel.rel_error, 1e-3) << wheel.lhs_J << " vs " << wheel.rhs_J;
  EXPECT_LT(pt.rel_error, 1e-3) << pt.lhs_J << " vs " << pt.rhs_J;
  EXPECT_GT(r.ledger.e_traction_J, 1e5);
  EXPECT_EQ(r.ledger.flagged_steps, 0u);
  // Losses are losses.
  EXPECT_GT(r.ledger.e_drivetrain_loss_J, 0.0);
  EXPECT_GT(r.ledger.e_motor_loss_J, 0.0);
  EXPECT_GT(r.ledger.e_i2r_loss_J, 0.0);
  // Cycles start and end at rest: the traction work went into road and brakes.
  EXPECT_EQ(r.ledger.e_kin_start_J, 0.0);
  // Active recovers; passive asks the motor for a few N*m, where the PM49
  // loss map's no-load loss can exceed the shaft power (SPEC B.5): its E_reg
  // may be negative, and is always below the active run's.
  if (b == Braking::kActive) EXPECT_GT(r.ledger.e_reg_J, 0.0);
  else EXPECT_LT(r.ledger.e_reg_J, cycle_run(name, Braking::kActive).ledger.e_reg_J);
}

INSTANTIATE_TEST_SUITE_P(Issue3, EvBalance,
                         ::testing::Combine(::testing::Values("ftp75", "udds", "ece15", "ece_r40", "hwfet", "us06", "nedc",
                                                              "eudc", "wltc3", "wltc3a", "wmtc"),
                                            ::testing::Values(Braking::kPassive, Braking::kActive)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + braking_name(std::get<1>(info.param));
                         });

TEST(EvSim, StoredEnergyAgreesWithDeltaSoc) {
  const BatteryPack& p = model().pack;
  for (Braking b : {Braking::kPassive, Braking::kActive}) {
    const SimResult& r = cycle_run("ftp75", b);
    const double dsoc = r.soc_end - r.soc_start;
    ASSERT_LT(dsoc, -0.05);
    // V_oc is close to linear over 58..70 %: its value at the middle SOC.
    const double voc_mid = p.voc_V.clamped(0.5 * (r.soc_start + r.soc_end));
    const double from_soc = dsoc * p.capacity_Ah * 3600.0 * voc_mid;
    CF_EXPECT_CLOSE_REL(from_soc, r.ledger.e_stored_change_J, 0.005);
    CF_EXPECT_CLOSE_REL(-from_soc, r.ledger.e_chemical_J, 0.005);
  }
}

TEST(EvSim, ActiveNeverExceedsTheRegenTableAndNothingAtStandstill) {
  const SimResult& r = cycle_run("ftp75", Braking::kActive);
  const SimTrace& t = r.trace;
  ASSERT_EQ(t.time_s.size(), r.steps);
  // The table itself, looked up independently of the simulator's RegenLimit.
  const Table& tab = fixture().build.tables.table("regen_torque_opt_Nm");
  const Lut2 lut(Axis(tab.axes[0].breakpoints), Axis(tab.axes[1].breakpoints), tab.values);
  std::size_t regen_steps = 0, standstill = 0;
  double worst = -1e300;
  for (std::size_t k = 0; k < r.steps; ++k) {
    const double regen = t.motor_torque_Nm[k] < 0 ? -t.motor_torque_Nm[k] : 0.0;
    const double table = lut.clamped(t.soc_pct[k], t.motor_speed_rpm[k]);
    worst = std::max(worst, regen - table);
    regen_steps += regen > 0;
    if (t.speed_kmh[k] == 0.0) {
      ++standstill;
      EXPECT_EQ(regen, 0.0) << k;
      EXPECT_EQ(t.regen_force_N[k], 0.0) << k;
    }
    if (table == 0.0) EXPECT_EQ(regen, 0.0) << k;
  }
  EXPECT_LE(worst, 1e-9);
  EXPECT_GT(regen_steps, 10000u);
  EXPECT_GT(standstill, 10000u);
}

TEST(EvSim, NoRegenWhereTheTableSaysZero) {
  // A full battery (SOC above SOC_max,regen everywhere): a table of zeros.
  RegenLimit zero = fixture().limit;
  const Axis& x = zero.torque_Nm.x();
  const Axis& y = zero.torque_Nm.y();
  zero.torque_Nm = Lut2(x, y, std::vector<double>(x.size() * y.size(), 0.0));
  SimOptions o;
  o.braking = Braking::kActive;
  const SimResult r = simulate_ev(model(), zero, load_cycle("ece15"), o);
  EXPECT_EQ(r.ledger.e_reg_J, 0.0);
  EXPECT_EQ(r.ledger.e_brake_regen_wheel_J, 0.0);
  EXPECT_GT(r.ledger.e_brake_friction_J, 1e5);
  EXPECT_LT(r.ledger.wheel_balance().rel_error, 1e-9);
}

TEST(EvSim, Ftp75TrackingWithShippedGains) {
  for (Braking b : {Braking::kPassive, Braking::kActive}) {
    const SimResult& r = cycle_run("ftp75", b);
    EXPECT_LT(r.speed_error_rms_mps * kKmh, 1.0) << braking_name(b);
    CF_EXPECT_CLOSE_REL(r.distance_m, 17769.4, 0.002);
  }
  // The thesis's pure PI (feed-forward off) lags but stays within 1 km/h RMS.
  EvModel pi = model();
  pi.config.driver.feed_forward = false;
  const SimResult r = run(pi, load_cycle("ftp75"), Braking::kActive);
  EXPECT_LT(r.speed_error_rms_mps * kKmh, 1.0);
  EXPECT_GT(r.speed_error_rms_mps * kKmh, cycle_run("ftp75", Braking::kActive).speed_error_rms_mps * kKmh);
}

TEST(EvSim, HalvingDtChangesErrLessThanHalfAPercent) {
  const SimResult& a = cycle_run("ftp75", Braking::kActive);
  const SimResult b = run(model(), load_cycle("ftp75"), Braking::kActive, 0.005);
  EXPECT_EQ(b.steps, 2 * a.steps);
  ASSERT_GT(a.ledger.err_pct(), 5.0);
  CF_EXPECT_CLOSE_REL(b.ledger.err_pct(), a.ledger.err_pct(), 0.005);
  CF_EXPECT_CLOSE_REL(b.ledger.e_dis_J, a.ledger.e_dis_J, 0.005);
}

TEST(EvSim, ActiveRecoversAtLeastPassiveInEveryExperimentRow) {
  const EvExperiments e = run_ev_experiments(model(), fixture().limit);
  ASSERT_EQ(e.stops.size(), 18u);
  for (std::size_t i = 0; i < e.stops.size(); i += 2) {
    const EvStopExperiment& p = e.stops[i];
    const EvStopExperiment& a = e.stops[i + 1];
    SCOPED_TRACE(std::to_string(a.v0_kmh) + " km/h in " + std::to_string(a.stop_s) + " s");
    ASSERT_EQ(p.braking, Braking::kPassive);
    ASSERT_EQ(a.braking, Braking::kActive);
    EXPECT_GT(a.e_reg_stop_J, 0.0);
    EXPECT_GT(a.e_reg_stop_J, p.e_reg_stop_J);
    // What regen recovers over a stop cannot exceed what was recoverable.
    EXPECT_LT(a.e_reg_stop_J, a.e_recoverable_J);
    // The ratio is on both rows when the passive run recovers, and is the
    // stop energies' ratio; a passive run that recovers nothing or less has none.
    EXPECT_EQ(p.e_reg_ratio.has_value(), p.e_reg_stop_J > 0.0);
    EXPECT_EQ(a.e_reg_ratio.has_value(), p.e_reg_stop_J > 0.0);
    if (a.e_reg_ratio) {
      EXPECT_EQ(*p.e_reg_ratio, *a.e_reg_ratio);
      EXPECT_EQ(*a.e_reg_ratio, a.e_reg_stop_J / p.e_reg_stop_J);
    }
  }
  ASSERT_EQ(e.cycles.size(), 3u);
  EXPECT_EQ(e.cycles[2].cycle, "ece_r40");
  for (const auto& c : e.cycles) {
    EXPECT_GT(c.active.ledger.e_reg_J, c.passive.ledger.e_reg_J) << c.cycle;
    EXPECT_EQ(c.e_reg_ratio().has_value(), c.passive.ledger.e_reg_J > 0.0) << c.cycle;
    if (c.e_reg_ratio()) EXPECT_GT(*c.e_reg_ratio(), 1.0) << c.cycle;
  }
  // ECE-40 is six ECE-15s: six times the energies, to the SOC's small drift.
  CF_EXPECT_CLOSE_REL(e.cycles[2].active.ledger.e_dis_J, 6 * e.cycles[1].active.ledger.e_dis_J, 0.01);
  // UDDS passive: the same car on the same cycle as a direct run; the
  // braking energy at the wheels is friction plus the passive share's regen.
  const SimResult& u = cycle_run("udds", Braking::kPassive);
  EXPECT_EQ(e.udds.e_brake_friction_J, u.ledger.e_brake_friction_J);
  EXPECT_EQ(e.udds.e_brake_regen_wheel_J, u.ledger.e_brake_regen_wheel_J);
  EXPECT_GT(e.udds.e_brake_regen_wheel_J, 0.0);
  EXPECT_EQ(e.udds.stops, 17u);
}

// SPEC A.11 item 1 on both shipped configs: every stop followed within
// 0.5 km/h by both strategies, with G_brk = 4000 N.
TEST(EvSim, EveryStopOfTheMatrixIsFollowedOnBothConfigs) {
  for (const char* name : {"ev_thesis.toml", "ev_realistic.toml"}) {
    SCOPED_TRACE(name);
    RegenBuildOptions o;
    o.method = "grid";
    const RegenBuild b = build_regen(test::calib_dir() / name, o);
    const EvExperiments e = run_ev_experiments(b.model, regen_limit_from_tables(b.tables, "test", b.model.config.battery.temperature_C));
    ASSERT_EQ(e.stops.size(), 18u);
    for (const auto& s : e.stops) {
      EXPECT_LE(s.speed_error_max_kmh, 0.5) << s.v0_kmh << " km/h in " << s.stop_s << " s " << braking_name(s.braking);
      EXPECT_TRUE(s.followed());
    }
  }
}

// SPEC A.11 item 4: the generating-torque curve alone is the motor's curve;
// where the table's charge-current limit binds (90 km/h in 10 s) the curve
// recovers more only by charging above the limit, and the table never does.
TEST(EvSim, GeneratingCurveAloneRecoversMoreOnlyByBreakingTheCurrentLimit) {
  const RegenLimit curve = regen_limit_generating_curve(model().motor);
  for (double rpm : {0.0, 250.0, 1000.0, 4321.0, 8500.0}) {
    const double w = rpm * config::kRpmToRadPerS;
    CF_EXPECT_CLOSE(curve.at(0.3, w), model().motor.gen_torque_max_Nm.clamped(w), 1e-9);
    EXPECT_EQ(curve.at(0.3, w), curve.at(0.9, w));
  }
  const EvExperiments e = run_ev_experiments(model(), fixture().limit);
  ASSERT_EQ(e.table_value.size(), 5u);
  EXPECT_EQ(e.table_value[1].run, "us06_capped_115kmh");
  bool some_binds = false;
  for (const auto& tv : e.table_value) {
    SCOPED_TRACE(tv.run);
    const BatteryExtremes& t = tv.table.battery;
    const BatteryExtremes& c = tv.curve.battery;
    EXPECT_EQ(t.over_charge_current_s, 0.0);
    EXPECT_EQ(t.over_voltage_s, 0.0);
    EXPECT_LE(t.charge_current_max_A, e.charge_current_limit_A * (1 + kBatteryLimitTolerance));
    EXPECT_GE(tv.curve.ledger.e_reg_J, tv.table.ledger.e_reg_J * (1 - 1e-9));
    if (c.over_charge_current_s > 0) {
      some_binds = true;
      EXPECT_GT(c.charge_current_max_A, e.charge_current_limit_A);
      EXPECT_GT(tv.curve.ledger.e_reg_J, tv.table.ledger.e_reg_J);
    } else {
      // Where the curve breaks no limit the two runs recover the same (the
      // grid table sits up to one 0.5 N*m torque step below the curve).
      CF_EXPECT_CLOSE_REL(tv.curve.ledger.e_reg_J, tv.table.ledger.e_reg_J, 1e-3);
    }
  }
  EXPECT_TRUE(some_binds);
  EXPECT_GT(e.table_value[2].curve.battery.over_charge_current_s, 0.0);  // 90 km/h in 10 s
}

TEST(EvSim, ExperimentsAreDeterministic) {
  const EvExperiments a = run_ev_experiments(model(), fixture().limit);
  const EvExperiments b = run_ev_experiments(model(), fixture().limit);
  EXPECT_EQ(ev_experiments_json(a).dump(), ev_experiments_json(b).dump());
  EXPECT_EQ(ev_experiments_text(a), ev_experiments_text(b));
}

TEST(EvSim, CycleFasterThanTheMotorIsAUserError) {
  CF_EXPECT_CLOSE(top_speed_mps(model()) * kKmh, 8500 * 2 * M_PI / 60 / 7.5 * 0.27 * 3.6, 1e-9);
  EXPECT_THROW(check_cycle_reachable(model(), load_cycle("us06"), "--cycle"), UserError);
  EXPECT_NO_THROW(check_cycle_reachable(model(), load_cycle("ftp75"), "--cycle"));
  EXPECT_NO_THROW(check_cycle_reachable(us06_model(), load_cycle("us06"), "--cycle"));
}

TEST(EvSim, FindsTheStopsOfACycle) {
  Cycle c;
  c.name = "t";
  c.time_s = {0, 1, 2, 3, 4, 5, 6, 7};
  c.speed_mps = {0, 5, 5, 4, 2, 0, 3, 0};
  c.grade_rad.assign(8, 0.0);
  const auto s = find_stops(c);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].t_start_s, 2.0);
  EXPECT_EQ(s[0].t_end_s, 5.0);
  EXPECT_EQ(s[1].t_start_s, 6.0);
  EXPECT_EQ(s[1].t_end_s, 7.0);
  EXPECT_EQ(find_stops(load_cycle("ftp75")).size(), 22u);
}

// Standing steps take a short path when no trace is recorded (ev_sim.cpp);
// a traced run takes the full step every time. Both must agree bit for bit.
TEST(EvSim, StandingShortcutChangesNothing) {
  for (const char* name : {"ftp75", "ece15", "udds"}) {
    for (Braking b : {Braking::kActive, Braking::kPassive}) {
      SCOPED_TRACE(std::string(name) + ", " + braking_name(b));
      const Cycle c = load_cycle(name);
      const SimResult fast = run(model(), c, b, std::nullopt, false);
      const SimResult full = run(model(), c, b, std::nullopt, true);
      std::size_t standing = 0;
      for (std::size_t k = 0; k + 1 < full.steps; ++k)
        standing += full.trace.speed_kmh[k] == 0.0 && full.trace.speed_ref_kmh[k] == 0.0 &&
                    full.trace.speed_ref_kmh[k + 1] == 0.0;
      EXPECT_GT(standing, full.steps / 20) << "the cycle stands still for a while";
      const EnergyLedger &x = fast.ledger, &y = full.ledger;
      for (auto [a, e] : {std::pair{x.e_traction_J, y.e_traction_J}, {x.e_roll_J, y.e_roll_J}, {x.e_aero_J, y.e_aero_J},
                          {x.e_brake_friction_J, y.e_brake_friction_J}, {x.e_brake_regen_wheel_J, y.e_brake_regen_wheel_J},
                          {x.e_dis_J, y.e_dis_J}, {x.e_reg_J, y.e_reg_J}, {x.e_motor_loss_J, y.e_motor_loss_J},
                          {x.e_drivetrain_loss_J, y.e_drivetrain_loss_J}, {x.e_chemical_J, y.e_chemical_J},
                          {x.e_battery_out_J, y.e_battery_out_J}, {x.e_battery_in_J, y.e_battery_in_J},
                          {x.e_i2r_loss_J, y.e_i2r_loss_J}, {x.e_stored_change_J, y.e_stored_change_J},
                          {x.e_kin_end_J, y.e_kin_end_J}})
        EXPECT_EQ(a, e);
      EXPECT_EQ(fast.soc_end, full.soc_end);
      EXPECT_EQ(fast.distance_m, full.distance_m);
      EXPECT_EQ(fast.speed_error_rms_mps, full.speed_error_rms_mps);
      EXPECT_EQ(fast.speed_error_max_mps, full.speed_error_max_mps);
      ASSERT_EQ(fast.stops.size(), full.stops.size());
      for (std::size_t i = 0; i < fast.stops.size(); ++i) {
        EXPECT_EQ(fast.stops[i].e_kin_start_J, full.stops[i].e_kin_start_J);
        EXPECT_EQ(fast.stops[i].e_reg_J, full.stops[i].e_reg_J);
        EXPECT_EQ(fast.stops[i].e_roll_J, full.stops[i].e_roll_J);
      }
    }
  }
}

// The stops' energies are the run's sums over the steps that start inside
// [t_start, t_end): recomputed here from the trace, step by step (work of a
// force = F * V_mean * dt, V_mean from this step's and the next step's speed),
// also at steps that do not divide the stops' times and at a stop that lasts
// to the end of the run.
TEST(EvSim, StopEnergiesAreTheirStepsSummedFromTheTrace) {
  for (double dt : {0.01, 0.03, 0.07}) {
    for (const Cycle& c : {load_cycle("ece15"), constant_slope_stop(50 / kKmh, 15)}) {
      SCOPED_TRACE(c.name + ", dt " + std::to_string(dt));
      const SimResult r = run(model(), c, Braking::kActive, dt, true);
      const SimTrace& tr = r.trace;
      ASSERT_EQ(tr.time_s.size(), r.steps);
      ASSERT_FALSE(r.stops.empty());
      const double snap = 1e-9 * dt;
      for (const StopRecord& s : r.stops) {
        double regen = 0.0, friction = 0.0;
        bool first = true;
        for (std::size_t k = 0; k < r.steps; ++k) {
          const double t = tr.time_s[k];
          if (t < s.t_start_s - snap || t >= s.t_end_s - snap) continue;
          if (first) EXPECT_EQ(s.speed_start_mps * kKmh, tr.speed_kmh[k]);
          first = false;
          const double v_next = k + 1 < r.steps ? tr.speed_kmh[k + 1] / kKmh : std::sqrt(2 * r.ledger.e_kin_end_J / equivalent_mass_kg(model().config.vehicle));
          const double v_mean = 0.5 * (tr.speed_kmh[k] / kKmh + v_next);
          regen += tr.regen_force_N[k] * v_mean * dt;
          friction += tr.friction_force_N[k] * v_mean * dt;
        }
        ASSERT_FALSE(first) << "no step inside the stop from " << s.t_start_s << " s";
        ASSERT_GT(regen, 1000.0);
        CF_EXPECT_CLOSE_REL(s.e_brake_regen_wheel_J, regen, 1e-9);
        EXPECT_NEAR(s.e_brake_friction_J, friction, 1e-9 * regen);
      }
    }
  }
}

}  // namespace
}  // namespace cf
