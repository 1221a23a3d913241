// Motor model: ADVISOR scaling and the generating-efficiency rule per map.
#include "models/motor.hpp"

#include <gtest/gtest.h>

#include "core/config.hpp"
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
  // both_given: the tabulated generating efficiency applies directly, at the
  // scaled torque. PM49 at 3000 rpm, -98 N*m: 0.926 -> at 147 N*m scaled.
  CF_EXPECT_CLOSE(m.gen_efficiency.clamped(3000 * kRpm, 98.0 * 1.5), 0.926, 1e-12);
  CF_EXPECT_CLOSE(gen_electrical_power(m, 147.0, 3000 * kRpm), 147.0 * 3000 * kRpm * 0.926, 1e-9);
  // Motoring side at +98 N*m, 3000 rpm: 0.9229.
  CF_EXPECT_CLOSE(m.drive_efficiency.clamped(3000 * kRpm, 98.0 * 1.5), 0.9229, 1e-12);
}

TEST(Motor, MirroredMapsUseTwoMinusOneOverEta) {
  // PM8 mirrors the motoring losses: effective regen efficiency 2 - 1/eta.
  MotorMapData map = load_motor_map(test::calib_dir() / "components/motor_pm8_uqm.toml");
  ASSERT_EQ(map.quadrants, EfficiencyQuadrants::kSymmetricGiven);
  Motor m = make_motor(map, 1.0, 1.0);
  const std::size_t nt = map.torque_Nm.size();
  // A grid node: speed index 6, the most negative torque (index 0).
  const double eta = map.efficiency[6 * nt + 0];
  CF_EXPECT_CLOSE(m.gen_efficiency.clamped(map.speed_rad_s[6], -map.torque_Nm[0]), 2.0 - 1.0 / eta, 1e-12);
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
