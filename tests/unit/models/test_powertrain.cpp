// The motor as the simulator uses it: motoring power (the battery step and
// the discharge limit: tests/unit/plant/test_plant_ev_sim.cpp).
#include "models/powertrain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ev/ev_config.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const EvModel& model() {
  static const EvModel m = load_ev_config(test::calib_dir() / "ev_thesis.toml");
  return m;
}

TEST(Powertrain, DrivingPowerIsTorqueTimesSpeedPlusTheLoss) {
  const Motor& m = model().motor;
  const double w = 300.0, tau = 100.0;
  CF_EXPECT_CLOSE_REL(drive_electrical_power(m, tau, w), tau * w + m.drive_loss_W.clamped(w, tau), 1e-15);
  CF_EXPECT_CLOSE_REL(drive_electrical_power(m, tau, w), tau * w / drive_efficiency(m, w, tau), 1e-12);
  EXPECT_EQ(drive_electrical_power(m, 0.0, w), 0.0);
  EXPECT_EQ(drive_electrical_power(m, tau, 0.0), 0.0);
  EXPECT_EQ(m.drive_torque_max_Nm.clamped(0.0), 274.4 * 1.5);
}

}  // namespace
}  // namespace cf
