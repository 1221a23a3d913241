// Motor model: ADVISOR scaling, and the maps read as LOSS maps (SPEC B.5):
// the loss reproduces the map's efficiency at every node of non-zero torque,
// the zero-torque placeholder is replaced by the extrapolated loss, the
// derived motoring efficiency lies in (0, 1], a hand-computed point between
// nodes.
#include "models/motor.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/config.hpp"
#include "models/powertrain.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const double kRpm = config::kRpmToRadPerS;

TEST(Motor, Pm49ScaledByOnePointFive) {
  MotorMapData map = load_motor_map(test::calib_dir() / "components/motor_pm49_honda.toml");
  Motor m = make_motor(map, 1.5, 1.0);
  // Generating limit: 170 N*m to 2500 rpm, 143.1 at 3000 rpm (file), x1.5.
  EXPECT_DOUBLE_EQ(gen_torque_max(m, 1000 * kRpm), 255.0);
  CF_EXPECT_CLOSE(gen_torque_max(m, 3000 * kRpm), 143.1 * 1.5, 1e-9);
  CF_EXPECT_CLOSE(gen_torque_max(m, 2750 * kRpm), (170.0 + 143.1) / 2 * 1.5, 1e-9);
  EXPECT_EQ(gen_torque_max(m, 9000 * kRpm), 0.0);  // beyond the map's top speed
  CF_EXPECT_CLOSE(m.drive_torque_max_Nm.clamped(1000 * kRpm), 274.4 * 1.5, 1e-9);
  // both_given: the tabulated generating efficiency holds at the node, at the
  // scaled torque. PM49 at 3000 rpm, -98 N*m: 0.926 -> at 147 N*m scaled.
  CF_EXPECT_CLOSE(gen_efficiency(m, 3000 * kRpm, 98.0 * 1.5), 0.926, 1e-12);
  CF_EXPECT_CLOSE(gen_electrical_power(m, 147.0, 3000 * kRpm), 147.0 * 3000 * kRpm * 0.926, 1e-9);
  // Motoring side at +98 N*m, 3000 rpm: 0.9229.
  CF_EXPECT_CLOSE(drive_efficiency(m, 3000 * kRpm, 98.0 * 1.5), 0.9229, 1e-12);
}

// Every node of non-zero torque and speed: the loss gives back the map's
// efficiency (motoring: tau w / (tau w + loss); generating both_given:
// 1 - loss / (tau w); mirrored: the motoring loss, so 2 - 1/eta).
TEST(Motor, LossMapReproducesTheEfficiencyAtEveryNonZeroNode) {
  for (const char* f : {"motor_pm49_honda.toml", "motor_pm8_uqm.toml", "motor_ac75_westinghouse.toml"}) {
    SCOPED_TRACE(f);
    const MotorMapData map = load_motor_map(test::calib_dir() / "components" / f);
    const Motor m = make_motor(map, 1.0, 1.0);
    const std::size_t nt = map.torque_Nm.size();
    std::size_t nodes = 0;
    for (std::size_t i = 0; i < map.speed_rad_s.size(); ++i) {
      const double w = map.speed_rad_s[i];
      if (w == 0.0) continue;
      for (std::size_t j = 0; j < nt; ++j) {
        const double tau = map.torque_Nm[j], eta = map.efficiency[i * nt + j];
        if (tau > 0) {
          CF_EXPECT_CLOSE(drive_efficiency(m, w, tau), eta, 1e-12);
        } else if (tau < 0) {
          const double want = map.quadrants == EfficiencyQuadrants::kBothGiven ? eta : 2.0 - 1.0 / eta;
          CF_EXPECT_CLOSE(gen_efficiency(m, w, -tau), want, 1e-12);
        } else {
          continue;
        }
        ++nodes;
      }
    }
    EXPECT_GT(nodes, 100u);
  }
}

// The zero-torque placeholder (PM8: eta 0.1) is not used: the loss there is
// the linear extrapolation from the two lowest non-zero torques, >= 0; and
// the motoring efficiency derived from the loss lies in (0, 1] on a dense
// grid (the old efficiency interpolation fell towards 0.1 near 0 N*m).
TEST(Motor, ZeroTorqueLossIsExtrapolatedAndTheEfficiencyStaysInRange) {
  const MotorMapData map = load_motor_map(test::calib_dir() / "components/motor_pm8_uqm.toml");
  const Motor m = make_motor(map, 1.0, 1.0);
  const std::size_t nt = map.torque_Nm.size();
  std::size_t j0 = 0;
  while (map.torque_Nm[j0] != 0.0) ++j0;
  ASSERT_LT(j0 + 2, nt);
  ASSERT_NEAR(map.efficiency[6 * nt + j0], 0.1, 1e-12);  // the placeholder
  auto node_loss = [&](std::size_t i, std::size_t j) {
    return map.torque_Nm[j] * map.speed_rad_s[i] * (1 / map.efficiency[i * nt + j] - 1);
  };
  const double t1 = map.torque_Nm[j0 + 1], t2 = map.torque_Nm[j0 + 2];
  auto zero_loss = [&](std::size_t i) {
    const double l1 = node_loss(i, j0 + 1), l2 = node_loss(i, j0 + 2);
    return std::max(0.0, l1 - t1 * (l2 - l1) / (t2 - t1));
  };
  const double w6 = map.speed_rad_s[6], w7 = map.speed_rad_s[7];
  CF_EXPECT_CLOSE(m.drive_loss_W.clamped(w6, 0.0), zero_loss(6), 1e-9);
  // Hand-computed point between nodes: halfway in torque between 0 and t1,
  // halfway in speed between nodes 6 and 7: the mean of the four node losses.
  const double wm = 0.5 * (w6 + w7), tm = 0.5 * t1;
  const double loss = 0.25 * (zero_loss(6) + node_loss(6, j0 + 1) + zero_loss(7) + node_loss(7, j0 + 1));
  CF_EXPECT_CLOSE(m.drive_loss_W.clamped(wm, tm), loss, 1e-9);
  CF_EXPECT_CLOSE(drive_electrical_power(m, tm, wm), tm * wm + loss, 1e-9);
  CF_EXPECT_CLOSE(drive_efficiency(m, wm, tm), tm * wm / (tm * wm + loss), 1e-12);
  // Dense grid over the whole map: the derived motoring efficiency in (0, 1].
  const double wmax = map.speed_rad_s.back(), tmax = map.torque_Nm.back();
  for (int a = 1; a <= 200; ++a) {
    for (int b = 1; b <= 200; ++b) {
      const double ww = wmax * a / 200.0, tt = tmax * b / 200.0;
      const double e = drive_efficiency(m, ww, tt);
      ASSERT_GT(e, 0.0) << ww << " " << tt;
      ASSERT_LE(e, 1.0) << ww << " " << tt;
    }
  }
  for (double l : m.drive_loss_W.values()) EXPECT_GE(l, 0.0);
  for (double l : m.gen_loss_W.values()) EXPECT_GE(l, 0.0);
}

TEST(Motor, SpeedScaleStretchesTheSpeedAxis) {
  MotorMapData map = load_motor_map(test::calib_dir() / "components/motor_pm8_uqm.toml");
  Motor m = make_motor(map, 16.5 / 18.36, 1.6);
  CF_EXPECT_CLOSE(m.speed_max_rad_s, 5000 * 1.6 * kRpm, 1e-9);
  EXPECT_THROW(make_motor(map, 0.0, 1.0), UserError);
}

TEST(Motor, EveryShippedMapLoads) {
  for (const char* f : {"motor_pm49_honda.toml", "motor_ac75_westinghouse.toml", "motor_pm100_uqm.toml",
                        "motor_pm58.toml", "motor_pm8_uqm.toml"}) {
    SCOPED_TRACE(f);
    MotorMapData map = load_motor_map(test::calib_dir() / "components" / f);
    EXPECT_NO_THROW(make_motor(map, 1.0, 1.0));
  }
}

}  // namespace
}  // namespace cf
