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
    x.limit = regen_limit_from_tables(x.build.tables, "test");
    return x;
  }();
  return f;
}
const EvModel& model() { return fixture().build.model; }

// The thesis car with a lower gear and stronger friction brakes, for US06:
// 129 km/h is beyond the shipped gear's top speed (115 km/h, a bad input of
// the CLI), and US06 brakes at up to 3.1 m/s^2 (SPEC A.3: friction_scale).
const EvModel& us06_model() {
  static const EvModel m = [] {
    EvModel x = model();
    x.config.drivetrain.gear_ratio = 6.5;
    x.config.brake.friction_scale = 2.2;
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
    const EvModel& m = name == "us06" ? us06_model() : model();
    it = cache.emplace(key, run(m, load_cycle(name), b, std::nullopt, name == "ftp75")).first;
  }
  return it->second;
}

TEST(EvSim, ConstantDecelerationStopMatchesClosedForms) {
  const VehicleParams& v = model().config.vehicle;
  const double m_eq = equivalent_mass_kg(v);
  for (double v0_kmh : {30.0, 60.0}) {
    for (double T : {10.0, 15.0, 20.0}) {
      if (v0_kmh == 60.0 && T == 10.0) continue;  // needs more than the brakes give at the end (see below)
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
        // Regen first follows the ramp exactly (friction makes up what regen
        // lacks): the closed forms to 0.5 %. Friction first over-brakes (the
        // pedal curve lies up to 10 % above the linear demand G_brk * pedal)
        // and the PI corrects, so the car runs a little below the ramp: its
        // stop energies fall short of the closed forms by up to ~1 %.
        const double tol = b == Braking::kActive ? 0.005 : 0.015;
        CF_EXPECT_CLOSE_REL(s.e_aero_J, aero, tol);
        CF_EXPECT_CLOSE_REL(s.e_roll_J, roll, tol);
        if (b == Braking::kActive) EXPECT_LT(r.speed_error_max_mps * kKmh, 0.1);
        else EXPECT_LT(r.speed_error_max_mps * kKmh, 0.2);
        EXPECT_LT(r.ledger.wheel_balance().rel_error, 1e-9);
      }
    }
  }
}

TEST(EvSim, StopHarderThanTheBrakesCanGiveIsReportedAsTrackingError) {
  // 90 km/h in 10 s = 2.5 m/s^2; the thesis car brakes at most ~1.6 m/s^2.
  const SimResult r = run(model(), constant_slope_stop(90 / kKmh, 10), Braking::kActive);
  EXPECT_GT(r.speed_error_max_mps * kKmh, 20.0);
  EXPECT_GT(r.ledger.e_kin_end_J, 0.0);  // still moving at t = 100 s
  EXPECT_LT(r.ledger.wheel_balance().rel_error, 1e-9);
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
  if (b == Braking::kPassive) EXPECT_EQ(r.ledger.e_reg_J, 0.0);  // the curve is above the demand
  else EXPECT_GT(r.ledger.e_reg_J, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Issue3, EvBalance,
                         ::testing::Combine(::testing::Values("ftp75", "udds", "ece15", "hwfet", "us06"),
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
    ASSERT_EQ(p.braking, Braking::kPassive);
    ASSERT_EQ(a.braking, Braking::kActive);
    EXPECT_GE(a.e_reg_J, p.e_reg_J) << a.v0_kmh << " km/h in " << a.stop_s << " s";
    EXPECT_GT(a.e_reg_J, 0.0);
    // What regen recovers over a stop cannot exceed what was recoverable.
    EXPECT_LT(a.e_reg_stop_J, a.e_recoverable_J);
  }
  ASSERT_EQ(e.cycles.size(), 2u);
  for (const auto& c : e.cycles) EXPECT_GE(c.active.ledger.e_reg_J, c.passive.ledger.e_reg_J) << c.cycle;
  // UDDS passive: all braking at the wheels is friction (the pedal curve
  // lies above the linear demand), and it is the same car on the same cycle
  // as a direct run.
  EXPECT_EQ(e.udds.e_brake_regen_wheel_J, 0.0);
  const SimResult& u = cycle_run("udds", Braking::kPassive);
  EXPECT_EQ(e.udds.e_brake_total_wheel_J, u.ledger.e_brake_friction_J);
  EXPECT_EQ(e.udds.stops, 17u);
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
