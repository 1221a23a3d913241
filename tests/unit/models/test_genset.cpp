// The engine-generator: the optimal operating line against a brute-force
// search of the raw map, its best point against the paper's, and the dynamics
// (start at the minimum, rate limit, first-order lag) against closed forms.
#include "models/genset.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "components/engine_map.hpp"
#include "core/error.hpp"
#include "ems/scooter_config.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const ScooterModel& model() {
  static const ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_rex.toml");
  return m;
}

TEST(Genset, BestPointNearThePapers3kWAnd250gPerKWh) {
  const OptimalLine& L = model().genset.line;
  EXPECT_NEAR(L.best_power_shaft_W, 3000, 300) << "paper: 3 kW";
  EXPECT_NEAR(L.best_bsfc_g_per_kWh, 250, 5) << "paper: ~250 g/kWh";
  // The Geo map's best cell is 247.9 g/kWh (3477 rpm, 54.2 N*m -> 8.13 N*m x0.15).
  EXPECT_GE(L.best_bsfc_g_per_kWh, 247.9 - 1e-9);
  // The scaled engine peaks at 0.15 x 41 kW; the effective electrical maximum is 0.9 x that.
  EXPECT_NEAR(L.engine_power_max_W, 6150, 10);
  CF_EXPECT_CLOSE(model().genset.power_max_W, 0.9 * L.engine_power_max_W, 1e-9);
}

TEST(Genset, LineIsTheLeastFuelPointOfTheMap) {
  // Brute force over the scaled map on an independent grid: no (speed, torque)
  // that makes the same shaft power burns less than the line (to the search
  // resolution, 0.2 %).
  const EngineMapData map = load_engine_map(test::calib_dir() / "components/engine_si41_geo1l.toml");
  const Genset& g = model().genset;
  Lut2 fuel(Axis(map.speed_rad_s), Axis([&] {
              std::vector<double> t;
              for (double x : map.torque_Nm) t.push_back(0.15 * x);
              return t;
            }()),
            [&] {
              std::vector<double> f;
              for (double x : map.fuel_g_per_s) f.push_back(0.15 * x);
              return f;
            }());
  Lut1 fl(Axis(map.speed_rad_s), [&] {
    std::vector<double> t;
    for (double x : map.max_torque_Nm) t.push_back(0.15 * x);
    return t;
  }());
  for (std::size_t k = 0; k < g.line.power_shaft_W.size(); k += 10) {
    const double P = g.line.power_shaft_W[k];
    double best = INFINITY;
    for (double w = map.speed_rad_s.front(); w <= map.speed_rad_s.back(); w += 0.05) {
      const double tau = P / w;
      if (tau < 0.15 * map.torque_Nm.front() || tau > std::min(fl.clamped(w), 0.15 * map.torque_Nm.back())) continue;
      best = std::min(best, fuel.clamped(w, tau));
    }
    SCOPED_TRACE(P);
    EXPECT_LE(g.line.fuel_g_per_s[k], best * (1 + 2e-3));
    EXPECT_GE(g.line.fuel_g_per_s[k], best * (1 - 2e-3));  // and not better than the map allows (same resolution)
    CF_EXPECT_CLOSE(g.line.torque_Nm[k] * g.line.speed_rad_s[k], P, 1e-9);
  }
  // More power costs more fuel along the line.
  for (std::size_t k = 1; k < g.line.fuel_g_per_s.size(); ++k) EXPECT_GT(g.line.fuel_g_per_s[k], g.line.fuel_g_per_s[k - 1]);
}

TEST(Genset, DynamicsStartRateLimitAndLag) {
  Genset g = model().genset;  // 1 kW/s, tau 1 s, 1 .. 5.54 kW
  const double lag = genset_lag_factor(g, 1.0);
  CF_EXPECT_CLOSE(lag, 1 - std::exp(-1.0), 1e-15);
  GensetState s;
  s = genset_step(g, s, {true, 5000}, 1.0, lag);
  EXPECT_TRUE(s.on);
  EXPECT_EQ(s.power_W, 1000.0);  // a start begins at the minimum
  s = genset_step(g, s, {true, 5000}, 1.0, lag);
  CF_EXPECT_CLOSE(s.power_W, 2000.0, 1e-9);  // lag wants +2528 W, the rate limit gives +1000
  // A small step is the pure lag: P + (cmd - P)(1 - e^-1).
  GensetState t{true, 2000};
  t = genset_step(g, t, {true, 2500}, 1.0, lag);
  CF_EXPECT_CLOSE(t.power_W, 2000 + 500 * (1 - std::exp(-1.0)), 1e-9);
  // Commands below the minimum hold the minimum while on; off is immediate.
  GensetState u{true, 1200};
  u = genset_step(g, u, {true, 100}, 1.0, lag);
  EXPECT_GE(u.power_W, 1000.0);
  u = genset_step(g, u, {false, 0}, 1.0, lag);
  EXPECT_FALSE(u.on);
  EXPECT_EQ(u.power_W, 0.0);
  // Ideal generator: tau = 0 and no rate limit follow the command at once.
  g.time_constant_s = 0;
  g.rate_limit_W_per_s = 0;
  GensetState v{true, 1000};
  v = genset_step(g, v, {true, 4321}, 1.0, genset_lag_factor(g, 1.0));
  EXPECT_EQ(v.power_W, 4321.0);
}

// The optional measured curve (genset.fuel_curve_power_kW / _g_per_s)
// replaces the optimal line as the power -> fuel-rate curve: linear between
// its nodes, best point = least fuel per electrical energy at a node.
TEST(Genset, MeasuredFuelCurveReplacesTheLine) {
  const EngineMapData map = load_engine_map(test::calib_dir() / "components/engine_si41_geo1l.toml");
  GensetParams p = model().config.genset;
  p.fuel_curve_power_W = {0.0, 2000.0, 4000.0, 6000.0};
  p.fuel_curve_g_per_s = {0.05, 0.30, 0.55, 0.85};
  const Genset g = make_genset(map, p, "test");
  EXPECT_TRUE(g.measured_curve);
  CF_EXPECT_CLOSE(g.fuel_rate_g_per_s.clamped(3000.0), 0.425, 1e-15);
  CF_EXPECT_CLOSE(g.fuel_rate_g_per_s.clamped(5000.0), 0.70, 1e-15);
  EXPECT_EQ(g.fuel_rate_g_per_s.clamped(4000.0), 0.55);
  // 0.30/2000, 0.55/4000, 0.85/6000 g/J: the 4 kW node is the best.
  EXPECT_EQ(g.best_fuel_per_elec_g_per_J, 0.55 / 4000.0);
  // The optimal line is still computed (for the summary), but not used.
  EXPECT_FALSE(model().genset.measured_curve);
  EXPECT_NE(g.fuel_rate_g_per_s.clamped(3000.0), model().genset.fuel_rate_g_per_s.clamped(3000.0));

  // Given the line's own nodes, the measured curve is the same curve.
  GensetParams q = model().config.genset;
  q.fuel_curve_power_W = model().genset.line.power_elec_W;
  q.fuel_curve_g_per_s = model().genset.line.fuel_g_per_s;
  const Genset same = make_genset(map, q, "test");
  for (double pw = 1000.0; pw <= model().genset.power_max_W; pw += 37.0)
    EXPECT_EQ(same.fuel_rate_g_per_s.clamped(pw), model().genset.fuel_rate_g_per_s.clamped(pw)) << pw;
}

TEST(Genset, MeasuredFuelCurveMustCoverTheRangeAndMatchInLength) {
  const EngineMapData map = load_engine_map(test::calib_dir() / "components/engine_si41_geo1l.toml");
  GensetParams p = model().config.genset;
  p.fuel_curve_power_W = {1500.0, 6000.0};  // starts above power_min (1 kW)
  p.fuel_curve_g_per_s = {0.2, 0.8};
  try {
    make_genset(map, p, "cfg.toml");
    ADD_FAILURE() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("must cover the generator's range"), std::string::npos) << e.what();
  }
  p.fuel_curve_power_W = {0.0, 3000.0, 6000.0};
  p.fuel_curve_g_per_s = {0.2, 0.8};
  try {
    make_genset(map, p, "cfg.toml");
    ADD_FAILURE() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("has 2 values, must have one per genset.fuel_curve_power_kW (3)"),
              std::string::npos)
        << e.what();
  }
}

// Through the config file: kW in TOML, W inside.
TEST(Genset, MeasuredFuelCurveFromTheConfigInKilowatts) {
  test::TempDir dir;
  std::filesystem::copy(test::calib_dir(), dir.path(), std::filesystem::copy_options::recursive);
  std::string text = test::read_text(dir / "scooter_rex.toml");
  const std::string key = "[genset]\n";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + key.size(), "fuel_curve_power_kW = [0.5, 3.0, 6.0]\nfuel_curve_g_per_s = [0.06, 0.33, 0.70]\n");
  test::write_text(dir / "scooter_rex.toml", text);
  const ScooterModel m = load_scooter_config(dir / "scooter_rex.toml");
  EXPECT_TRUE(m.genset.measured_curve);
  CF_EXPECT_CLOSE(m.genset.fuel_rate_g_per_s.clamped(3000.0), 0.33, 1e-15);
  CF_EXPECT_CLOSE(m.genset.fuel_rate_g_per_s.clamped(4500.0), 0.515, 1e-12);
}

}  // namespace
}  // namespace cf
