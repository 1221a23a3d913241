// calforge-rt's scooter mode (src/rt/rt_scooter_sim.c) against the C++
// simulator it ports (ems/simulator.hpp), step by step: the demand profile of
// an irregularly sampled cycle, repeated, on a grade, resampled at a step
// that does not divide its sample times; the run through the same fuzzy map;
// and the battery energy that values the SOC change, against its closed form.
// The model reaches calforge-rt the production way: the table file written
// by write_table_outputs and read by rt_load.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <tuple>
#include <utility>
#include <string>
#include <vector>

#include "core/cycle.hpp"
#include "ems/fuzzy_io.hpp"
#include "ems/scooter_plant_tables.hpp"
#include "ems/simulator.hpp"
#include "pipeline/table_outputs.hpp"
#include "rt_load.h"
#include "rt_scooter.h"
#include "support/test_support.hpp"

namespace cf {
namespace {

struct Loaded {
  test::TempDir dir;
  rt_loaded rt{};
  Loaded(const ScooterModel& m, const FuzzySystem& f) {
    const auto h5 = write_table_outputs(dir.path(), fuzzy_table_set(f, m.name + "_fuzzy", "test", m.provenance), "",
                                        scooter_plant_table_set(m))
                        .h5;
    char err[1024];
    EXPECT_EQ(rt_load(h5.c_str(), nullptr, &rt, err, sizeof err), 0) << err;
    EXPECT_EQ(rt.kind, RT_KIND_SCOOTER);
  }
  ~Loaded() { rt_loaded_free(&rt); }
  Loaded(const Loaded&) = delete;
  Loaded& operator=(const Loaded&) = delete;
};

ScooterModel model(const std::vector<config::Override>& o = {}) {
  return load_scooter_config(test::calib_dir() / "scooter_rex.toml", o);
}

// A trace the scooter can follow (<= 40 km/h, gentle), sampled at irregular times.
Cycle irregular_cycle() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> gap(0.3, 1.7), dv(-0.25, 0.25);
  Cycle c;
  c.name = "irregular";
  double t = 2.0, v = 0.0;
  for (int i = 0; i < 120; ++i) {
    c.time_s.push_back(t);
    c.speed_mps.push_back(v);
    c.grade_rad.push_back(0.0);
    t += gap(rng);
    v = std::min(11.0, std::max(0.0, v + dv(rng) * (i < 110 ? 1.0 : 0.0) + (i < 10 ? 0.3 : 0.0)));
  }
  c.speed_mps.back() = 0.0;
  return c;
}

rt_cycle as_rt(Cycle& c) {
  rt_cycle r{};
  std::snprintf(r.name, sizeof r.name, "%s", c.name.c_str());
  r.time_s = c.time_s.data();
  r.speed_mps = c.speed_mps.data();
  r.grade_rad = c.grade_rad.data();
  r.n = c.size();
  return r;
}

// The report's fields (plant_scooter_report.h) as (key, value), in order.
std::vector<std::pair<std::string, double>> report_fields(const plant_scooter_report& r) {
  std::vector<std::pair<std::string, double>> f;
#define CF_COLLECT(key, kind, value) f.emplace_back(key, static_cast<double>(value));
  PLANT_SCOOTER_REPORT_FIELDS(CF_COLLECT, r)
#undef CF_COLLECT
  return f;
}

TEST(RtScooterSim, ProfileIsTheCppsStepForStep) {
  const ScooterModel m = model();
  Loaded l(m, m.fuzzy);
  Cycle c = irregular_cycle();
  const rt_cycle rc = as_rt(c);
  for (const auto& [repeat, grade, dt] : {std::tuple{3, 2.0, 0.37}, std::tuple{1, 0.0, 1.0}, std::tuple{2, -4.0, 0.05}}) {
    SCOPED_TRACE(::testing::Message() << repeat << " x, " << grade << " %, dt " << dt);
    Cycle run = with_grade(repeated(c, repeat), grade);
    run.name = c.name;
    const EmsDemandProfile cpp = make_ems_demand_profile(m, run, dt, repeat, grade, "test");
    rt_scooter_profile p;
    char err[512];
    ASSERT_EQ(rt_scooter_profile_build(&l.rt.scooter, &rc, repeat, grade, dt, &p, err, sizeof err), 0) << err;
    ASSERT_EQ(p.n, cpp.steps.size());
    EXPECT_EQ(p.distance_m, cpp.distance_m);
    EXPECT_EQ(p.t0_s, cpp.t0_s);
    std::size_t moving = 0, braking = 0;
    for (std::size_t k = 0; k < p.n; ++k) {
      const EmsDemandStep& s = cpp.steps[k];
      ASSERT_EQ(p.speed_mps[k], s.speed_mps) << k;
      ASSERT_EQ(p.wheel_W[k], s.wheel_W) << k;
      ASSERT_EQ(p.motor_W[k], s.motor_W) << k;
      ASSERT_EQ(p.regen_mech_W[k], s.regen_mech_W) << k;
      ASSERT_EQ(p.shaft_brake_W[k], s.shaft_brake_W) << k;
      ASSERT_EQ(p.transmission_loss_W[k], s.transmission_loss_W) << k;
      ASSERT_EQ(p.motor_drive_loss_W[k], s.motor_drive_loss_W) << k;
      moving += s.wheel_W > 0;
      braking += s.motor_W < 0;
    }
    EXPECT_GT(moving, 0u);  // both branches are exercised
    EXPECT_GT(braking, 0u);
    rt_scooter_profile_free(&p);
  }
}

TEST(RtScooterSim, RunIsTheCppsThroughTheSameFuzzyMap) {
  for (const bool curve : {false, true}) {
    SCOPED_TRACE(curve ? "V_oc curve, ideal genset" : "shipped");
    std::vector<config::Override> o;
    if (curve)
      o = {{"battery.voc_model", std::string("curve")}, {"genset.time_constant_s", 0.0},
           {"genset.rate_limit_kW_per_s", 0.0}};
    const ScooterModel m = model(o);
    Loaded l(m, m.fuzzy);
    Cycle c = irregular_cycle();
    const rt_cycle rc = as_rt(c);
    Cycle run = with_grade(repeated(c, 20), 3.0);
    run.name = c.name;
    const EmsDemandProfile prof = make_ems_demand_profile(m, run, 0.5, 20, 3.0, "test");
    for (double soc0 : {0.05, 0.65, 1.0}) {
      SCOPED_TRACE(soc0);
      FuzzyStrategy s{FuzzyMap(m.fuzzy), m.genset.power_min_W, m.genset.power_max_W};
      const EmsResult e = simulate_ems_with(m, prof, s, soc0);
      rt_scooter_profile p;
      char err[512];
      ASSERT_EQ(rt_scooter_profile_build(&l.rt.scooter, &rc, 20, 3.0, 0.5, &p, err, sizeof err), 0) << err;
      rt_scooter_result r;
      ASSERT_EQ(rt_scooter_simulate(&l.rt.scooter, &p, soc0, RT_MANAGER_FUZZY, &r), CF_OK);
      rt_scooter_profile_free(&p);
      // Every reported field, bit for bit, and the whole energy account.
      const auto rf = report_fields(r), ef = report_fields(e);
      ASSERT_EQ(rf.size(), ef.size());
      for (std::size_t i = 0; i < rf.size(); ++i) EXPECT_EQ(rf[i].second, ef[i].second) << rf[i].first;
      EXPECT_EQ(std::memcmp(&r.energy, &e.energy, sizeof r.energy), 0);
      EXPECT_EQ(r.regen_cut_steps, e.regen_cut_steps);
      EXPECT_GT(r.fuel_g, 0.0);
    }
    rt_scooter_result bad;
    rt_scooter_profile p{};
    EXPECT_EQ(rt_scooter_simulate(&l.rt.scooter, &p, 1.5, RT_MANAGER_FUZZY, &bad), CF_ERR_BADPARAM);  // SOC0 outside the battery
  }
}

TEST(RtScooterSim, BatteryEnergyBetweenIsTheIntegralOfVoc) {
  {  // constant V_oc: 3600 Q V (a - b)
    const ScooterModel m = model();
    Loaded l(m, m.fuzzy);
    const double q_As = 3600.0 * 31.5;
    EXPECT_DOUBLE_EQ(rt_scooter_battery_energy_between_J(&l.rt.scooter.plant, 0.7, 0.6), q_As * 53.0 * 0.1);
    EXPECT_DOUBLE_EQ(rt_scooter_battery_energy_between_J(&l.rt.scooter.plant, 0.6, 0.7), -q_As * 53.0 * 0.1);
  }
  const ScooterModel m = model({{"battery.voc_model", std::string("curve")}});
  Loaded l(m, m.fuzzy);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const double a = u(rng), b = u(rng);
    EXPECT_EQ(rt_scooter_battery_energy_between_J(&l.rt.scooter.plant, a, b), battery_energy_between_J(m.battery, a, b));
  }
  // Against a fine trapezoid sum of the curve (the piecewise-linear integral is exact).
  double fine = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double s0 = 0.1 + 0.8 * i / n, s1 = 0.1 + 0.8 * (i + 1) / n;
    fine += 0.5 * (m.battery.voc(s0) + m.battery.voc(s1)) * (s1 - s0);
  }
  EXPECT_NEAR(rt_scooter_battery_energy_between_J(&l.rt.scooter.plant, 0.9, 0.1), m.battery.capacity_As * fine,
              1e-6 * m.battery.capacity_As * fine);
}

}  // namespace
}  // namespace cf
