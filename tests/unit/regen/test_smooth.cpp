// Ipopt smoothing: lambda = 0 reproduces the per-cell refinement; the
// default lambda gives a table without large steps along speed at a small
// cost in total J; a problem whose optimum sits on the loss map's kinks (the
// Li7 pack at 0 C) ends as acceptable instead of cycling to the iteration
// limit.
#include "regen/smooth.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "ev/ev_config.hpp"
#include "regen/grid_sweep.hpp"
#include "regen/refine.hpp"
#include "support/test_support.hpp"
#include "unit/regen/thesis_fixture.hpp"

namespace cf {
namespace {

using test::Thesis;
using test::thesis;

TEST(Smooth, LambdaZeroReproducesRefined) {
  const Thesis& t = thesis();
  SmoothOptions o;
  o.lambda = 0;
  o.max_step_Nm = 1e4;  // no step bound either: the cells decouple
  SmoothTable s = smooth_regen_table(t.problem, t.grid.torque_Nm, o);
  EXPECT_EQ(s.pulled_back, 0u) << s.status;
  CF_EXPECT_CLOSE_REL(s.objective_sum_W, t.refined().objective_sum_W, 1e-3);
  for (std::size_t c = 0; c < s.points.size(); ++c) {
    EXPECT_EQ(s.points[c].violations, 0) << c;
    const double jr = t.refined().cells[c].point.objective_W;
    EXPECT_NEAR(s.points[c].objective_W, jr, 1e-3 * jr + 1.0) << c;
  }
}

TEST(Smooth, DefaultLambdaIsSmoothAndLosesLittle) {
  const Thesis& t = thesis();
  const SmoothOptions o;
  SmoothTable s = smooth_regen_table(t.problem, t.refined_torque(), o);
  for (const auto& p : s.points) ASSERT_EQ(p.violations, 0);
  EXPECT_LE(s.max_speed_step_Nm, o.max_step_Nm + 1e-6);
  const double loss = 1.0 - s.objective_sum_W / t.refined().objective_sum_W;
  EXPECT_GE(loss, 0.0);
  EXPECT_LE(loss, 0.005) << "smoothing costs more than 0.5 % of sum J";
  std::cout << "smooth: " << s.status << ", " << s.iterations << " iterations, J loss " << loss * 100
            << " %, max speed step " << s.max_speed_step_Nm << " N*m, pulled back " << s.pulled_back << "\n";
}

TEST(Smooth, ColdPackWhoseOptimumSitsOnKinksEndsAcceptable) {
  EvModel m = load_ev_config(test::calib_dir() / "ev_realistic.toml");
  m.config.battery.temperature_C = 0.0;
  m.pack = make_battery_pack(m.cells, m.config.battery, "t");
  const RegenProblem pb = make_regen_problem(m.motor, m.pack, m.config.regen);
  const RegenSweep grid = sweep_regen_grid(pb, 2);
  const RefinedTable refined = refine_regen_table(pb, grid, {}, 2);
  std::vector<double> start;
  for (const auto& c : refined.cells) start.push_back(c.torque_Nm);
  const SmoothOptions o;
  const SmoothTable s = smooth_regen_table(pb, start, o);  // threw "maximum iterations exceeded" before
  EXPECT_LT(s.iterations, 1000) << s.status;
  for (const auto& p : s.points) ASSERT_EQ(p.violations, 0);
  EXPECT_LE(s.max_speed_step_Nm, o.max_step_Nm + 1e-6);
  const double loss = 1.0 - s.objective_sum_W / refined.objective_sum_W;
  EXPECT_GE(loss, 0.0);
  EXPECT_LE(loss, 0.005);
  std::cout << "smooth at 0 C: " << s.status << ", " << s.iterations << " iterations, J loss " << loss * 100 << " %\n";
}

}  // namespace
}  // namespace cf
