// The paper's scooter plant (SPEC B.5, calib/scooter_paper.toml): the ideal
// traction drive in closed form, no regeneration, and the paper's claims as
// the acceptance of this plant (issue 19 item 5): the fuzzy manager uses
// less fuel than both baselines (SOC-corrected), keeps SOC steady inside the
// window and keeps the battery current small; the pure-electric run's peaks.
#include <gtest/gtest.h>

#include <cmath>

#include "ems/report.hpp"
#include "ems/scooter_config.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const ScooterModel& paper() {
  static const ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_paper.toml");
  return m;
}

const ScooterExperiments& experiments() {
  static const ScooterExperiments e = run_scooter_experiments(paper(), false);
  return e;
}

const EmsResult& hybrid(const std::string& strategy) {
  for (const auto& r : experiments().hybrid)
    if (r.strategy == strategy) return r;
  throw std::runtime_error("no hybrid run " + strategy);
}

// Ideal drive: P_m = P_wheel / (eta_g eta_b) on every traction step (no
// motor loss), nothing drawn or regenerated while braking or standing.
TEST(ScooterPaper, IdealDriveDrawsTheWheelPowerOverTheTransmissionOnly) {
  const ScooterModel& m = paper();
  ASSERT_TRUE(m.motor.ideal);
  ASSERT_FALSE(m.motor.regen);
  CF_EXPECT_CLOSE(m.drivetrain.efficiency, 0.95 * 0.90, 1e-12);
  const EmsDemandProfile p = make_ems_profile(m, EmsRunSpec{"ece15", 2, 5.0, 0.65, 1.0});
  std::size_t traction = 0, braking = 0;
  for (const auto& s : p.steps) {
    if (s.wheel_W > 0) {
      CF_EXPECT_CLOSE_REL(s.motor_W, s.wheel_W / m.drivetrain.efficiency, 1e-12);
      EXPECT_EQ(s.motor_drive_loss_W, 0.0);
      ++traction;
    } else {
      EXPECT_EQ(s.motor_W, 0.0);
      EXPECT_EQ(s.regen_mech_W, 0.0);
      braking += s.wheel_W < 0;
    }
  }
  EXPECT_GT(traction, 100u);
  EXPECT_GT(braking, 20u);
}

// SPEC B.4 experiment 1 on the paper's plant: the paper reports a 2.8 kW /
// 60 A peak and a SOC end of 55 % after 31 ECE-15 from 100 %.
TEST(ScooterPaper, PureElectricRunHasThePapersPeaks) {
  const EmsResult& e = experiments().electric;
  CF_EXPECT_CLOSE_REL(e.battery_power_max_W, 2800.0, 0.05);
  CF_EXPECT_CLOSE_REL(e.battery_current_max_A, 60.0, 0.05);
  EXPECT_GT(e.soc_end, 0.50);
  EXPECT_LT(e.soc_end, 0.60);
  EXPECT_EQ(e.battery_current_min_A, 0.0);  // no regeneration
}

// SPEC B.4 experiment 2, the paper's claims (SPEC B.5 acceptance).
TEST(ScooterPaper, FuzzyBeatsBothBaselinesAndKeepsSocAndCurrentSteady) {
  const EmsResult& fz = hybrid("fuzzy");
  const EmsResult& th = hybrid("thermostat");
  const EmsResult& fo = hybrid("follower");
  EXPECT_LT(fz.fuel_soc_corrected_g, th.fuel_soc_corrected_g);
  EXPECT_LT(fz.fuel_soc_corrected_g, fo.fuel_soc_corrected_g);
  // Steady SOC inside the 50 .. 80 % window, a small battery current.
  EXPECT_EQ(fz.time_outside_window_s, 0.0);
  EXPECT_LT(fz.soc_std, 0.01);
  EXPECT_LT(std::max(std::fabs(fz.battery_current_min_A), fz.battery_current_max_A), 30.0);
  // The thermostat swings the SOC over the window and charges at ~50 A.
  EXPECT_GT(th.soc_max - th.soc_min, 0.25);
  EXPECT_GT(std::fabs(th.battery_current_min_A), 45.0);
}

// The experiments say for each strategy whether it leaves the SOC window,
// as the step ends' SOC says.
TEST(ScooterPaper, SocWindowVerdictFollowsTheRun) {
  const ScooterExperiments& e = experiments();
  const auto j = scooter_experiments_json(e);
  ASSERT_EQ(j["experiment_2_hybrid"].size(), e.hybrid.size());
  for (std::size_t i = 0; i < e.hybrid.size(); ++i) {
    const EmsResult& r = e.hybrid[i];
    SCOPED_TRACE(r.strategy);
    const bool outside = r.soc_min < e.soc_low || r.soc_max > e.soc_high;
    EXPECT_EQ(j["experiment_2_hybrid"][i]["leaves_soc_window"].get<bool>(), outside);
    EXPECT_EQ(soc_window_text(r, e.soc_low, e.soc_high).rfind(outside ? "leaves" : "stays inside", 0), 0u);
  }
  const std::string text = scooter_experiments_text(e);
  EXPECT_NE(text.find("pure electric: SOC end "), std::string::npos) << text;
  EXPECT_NE(text.find("thermostat: leaves the SOC window 50 .. 80 %"), std::string::npos) << text;
  EXPECT_NE(text.find("fuzzy:      stays inside the SOC window"), std::string::npos) << text;
}

}  // namespace
}  // namespace cf
