// The thesis regen sweep on the shipped config: the production path equals
// the literal reference loop, and the table obeys the physics.
#include "regen/grid_sweep.hpp"

#include <gtest/gtest.h>

#include "core/config.hpp"
#include "ev/ev_config.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

struct Thesis {
  EvModel model = load_ev_config(test::calib_dir() / "ev_thesis.toml");
  RegenProblem problem = make_regen_problem(model.motor, model.pack, model.config.regen);
};

const Thesis& thesis() {
  static const Thesis t;
  return t;
}
const RegenSweep& sweep() {
  static const RegenSweep s = sweep_regen_grid(thesis().problem);
  return s;
}

TEST(GridSweep, DefaultGridSize) {
  const RegenSweep& s = sweep();
  EXPECT_EQ(s.n_soc, 21u);     // 0:5:100 %
  EXPECT_EQ(s.n_speed, 171u);  // 0:50:8500 rpm
  EXPECT_EQ(s.n_torque, 511u); // 0:0.5:255 N*m (PM49 170 N*m x 1.5)
}

TEST(GridSweep, ProductionEqualsLiteralReference) {
  const RegenSweep ref = sweep_regen_grid_reference(thesis().problem);
  const RegenSweep& s = sweep();
  ASSERT_EQ(ref.torque_index.size(), s.torque_index.size());
  for (std::size_t c = 0; c < s.torque_index.size(); ++c) {
    ASSERT_EQ(ref.torque_index[c], s.torque_index[c]) << "cell " << c;
    ASSERT_EQ(ref.optimum[c].objective_W, s.optimum[c].objective_W) << "cell " << c;  // bit-identical
    ASSERT_EQ(ref.binding[c], s.binding[c]) << "cell " << c;
  }
}

TEST(GridSweep, ThreadCountDoesNotChangeTheTable) {
  const RegenSweep two = sweep_regen_grid(thesis().problem, 2), five = sweep_regen_grid(thesis().problem, 5);
  const RegenSweep& one = sweep();
  EXPECT_EQ(one.torque_index, two.torque_index);
  EXPECT_EQ(one.torque_index, five.torque_index);
  for (std::size_t c = 0; c < one.optimum.size(); ++c) ASSERT_EQ(one.optimum[c].objective_W, five.optimum[c].objective_W);
}

TEST(GridSweep, OptimumRespectsEveryLimitAndIsTheBestAdmissibleTorque) {
  const Thesis& t = thesis();
  const RegenSweep& s = sweep();
  const double imax = t.model.pack.charge_current_max_A, vmax = t.model.pack.voltage_max_V;
  for (std::size_t k = 0; k < s.n_soc; ++k) {
    for (std::size_t j = 0; j < s.n_speed; ++j) {
      const std::size_t c = k * s.n_speed + j;
      const double w = t.problem.speed_rpm[j] * config::kRpmToRadPerS;
      const RegenPoint& p = s.optimum[c];
      ASSERT_EQ(p.violations, 0) << "cell " << c;
      EXPECT_LE(s.torque_Nm[c], gen_torque_max(t.model.motor, w) + 1e-9);
      EXPECT_LE(p.current_A, imax);
      EXPECT_LE(p.terminal_V, vmax + 1e-9);
      EXPECT_GE(p.objective_W, 0.0);
      // What binds is really what stops the next step.
      if (s.binding[c] == RegenBinding::kCurrentLimit) {
        RegenPoint next = evaluate_regen_point(t.model.motor, t.model.pack, t.problem.soc_pct[k] / 100,
                                               t.problem.soc_max_regen, w, s.torque_Nm[c] + 0.5);
        EXPECT_GT(next.current_A, imax);
        EXPECT_GT(p.current_A, imax - 3.0);  // within one 0.5 N*m step of the limit
      }
    }
  }
  // Standstill: nothing to recover, the table says 0.
  for (std::size_t k = 0; k < s.n_soc; ++k) EXPECT_EQ(s.torque_Nm[k * s.n_speed], 0.0);
  // Above SOC_max,regen (95 %): no regen at all.
  for (std::size_t j = 0; j < s.n_speed; ++j) EXPECT_EQ(s.torque_Nm[20 * s.n_speed + j], 0.0);
}

TEST(GridSweep, LimitsBindWherePhysicsSays) {
  const RegenSweep& s = sweep();
  auto at = [&](double soc_pct, double rpm) {
    return s.binding[static_cast<std::size_t>(soc_pct / 5) * s.n_speed + static_cast<std::size_t>(rpm / 50)];
  };
  // Low speed: the motor's 255 N*m limit; the charge power is small.
  EXPECT_EQ(at(70, 1000), RegenBinding::kTorqueLimit);
  // 255 N*m at 3000 rpm is ~80 kW: far above 150 A * 370 V, the current binds.
  EXPECT_EQ(at(70, 3000), RegenBinding::kCurrentLimit);
  // At 90-95 % SOC the terminal voltage reaches 3.9 V/cell before 150 A.
  EXPECT_EQ(at(95, 6000), RegenBinding::kVoltageLimit);
  EXPECT_EQ(at(100, 6000), RegenBinding::kSocLimit);
  // Where the current binds, tau* falls as 1/speed (constant charge power).
  const std::size_t k = 14;  // 70 %
  const double t4000 = s.torque_Nm[k * s.n_speed + 80], t8000 = s.torque_Nm[k * s.n_speed + 160];
  EXPECT_NEAR(t4000 / t8000, 2.0, 0.15);
}

TEST(GridSweep, RejectsAnInvertedGrid) {
  RegenGridParams p = thesis().model.config.regen;
  p.speed_max_rpm = -1;
  EXPECT_THROW(make_regen_problem(thesis().model.motor, thesis().model.pack, p), UserError);
}

}  // namespace
}  // namespace cf
