// Ipopt smoothing: lambda = 0 reproduces the per-cell refinement; the
// default lambda gives a table without large steps along speed at a small
// cost in total J.
#include "regen/smooth.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "ev/ev_config.hpp"
#include "regen/refine.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

struct Thesis {
  EvModel model = load_ev_config(test::calib_dir() / "ev_thesis.toml");
  RegenProblem problem = make_regen_problem(model.motor, model.pack, model.config.regen);
  RegenSweep grid = sweep_regen_grid(problem, 2);
  RefinedTable refined = refine_regen_table(problem, grid, {}, 2);
  std::vector<double> refined_torque() const {
    std::vector<double> v;
    for (const auto& c : refined.cells) v.push_back(c.torque_Nm);
    return v;
  }
};
const Thesis& thesis() {
  static const Thesis t;
  return t;
}

TEST(Smooth, LambdaZeroReproducesRefined) {
  const Thesis& t = thesis();
  SmoothOptions o;
  o.lambda = 0;
  o.max_step_Nm = 1e4;  // no step bound either: the cells decouple
  SmoothTable s = smooth_regen_table(t.problem, t.grid.torque_Nm, o);
  EXPECT_EQ(s.pulled_back, 0u) << s.status;
  CF_EXPECT_CLOSE_REL(s.objective_sum_W, t.refined.objective_sum_W, 1e-3);
  for (std::size_t c = 0; c < s.points.size(); ++c) {
    EXPECT_EQ(s.points[c].violations, 0) << c;
    const double jr = t.refined.cells[c].point.objective_W;
    EXPECT_NEAR(s.points[c].objective_W, jr, 1e-3 * jr + 1.0) << c;
  }
}

TEST(Smooth, DefaultLambdaIsSmoothAndLosesLittle) {
  const Thesis& t = thesis();
  const SmoothOptions o;
  SmoothTable s = smooth_regen_table(t.problem, t.refined_torque(), o);
  for (const auto& p : s.points) ASSERT_EQ(p.violations, 0);
  EXPECT_LE(s.max_speed_step_Nm, o.max_step_Nm + 1e-6);
  const double loss = 1.0 - s.objective_sum_W / t.refined.objective_sum_W;
  EXPECT_GE(loss, 0.0);
  EXPECT_LE(loss, 0.005) << "smoothing costs more than 0.5 % of sum J";
  std::cout << "smooth: " << s.status << ", " << s.iterations << " iterations, J loss " << loss * 100
            << " %, max speed step " << s.max_speed_step_Nm << " N*m, pulled back " << s.pulled_back << "\n";
}

}  // namespace
}  // namespace cf
