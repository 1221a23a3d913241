// The scooter's models against closed forms: top speed, road load, motor
// envelope, Rint battery limits (paper eqs 11-12), stored energy.
#include <gtest/gtest.h>

#include <cmath>

#include "ems/scooter_config.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const ScooterModel& model() {
  static const ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_rex.toml");
  return m;
}

TEST(ScooterVehicle, TopSpeedIs65NotThePapers71) {
  // v = w_motor / (55/14 * 49/21) * D/2 at 8000 rpm.
  const double w = 8000 * 2 * M_PI / 60;
  const double v = w / ((55.0 / 14) * (49.0 / 21)) * 0.3952 / 2;
  CF_EXPECT_CLOSE(scooter_top_speed_mps(model()), v, 1e-12);
  EXPECT_NEAR(scooter_top_speed_mps(model()) * 3.6, 65.0, 0.05);  // 65.01 km/h
  CF_EXPECT_CLOSE(model().drivetrain.efficiency, 0.95 * 0.90, 1e-15);
}

TEST(ScooterVehicle, RoadLoadOfThePaper) {
  const auto& v = model().config.vehicle;
  CF_EXPECT_CLOSE(road_load_A_N(v), 17.6, 1e-12);
  CF_EXPECT_CLOSE(road_load_B_N_per_kmh2(v), 0.023, 1e-15);
  // 36 km/h steady on a 5 % grade: A cos + B 36^2 + m g sin.
  const double a = std::atan(0.05);
  CF_EXPECT_CLOSE(wheel_force_N(v, 10.0, 0.0, a), 17.6 * std::cos(a) + 0.023 * 36 * 36 + 200 * 9.81 * std::sin(a), 1e-9);
  // Accelerating at rest: inertia only (plus grade); rolling and drag need motion.
  CF_EXPECT_CLOSE(wheel_force_N(v, 0.0, 1.0, 0.0), 200.0, 1e-12);
}

TEST(ScooterMotor, EnvelopeOfThePaper) {
  const ScooterMotor& m = model().motor;
  const double rpm = config::kRpmToRadPerS;
  CF_EXPECT_CLOSE(m.corner_speed_rad_s, 5000.0 / 16.5, 1e-12);
  EXPECT_NEAR(m.corner_speed_rad_s / rpm, 2894, 1);
  EXPECT_EQ(envelope_torque_Nm(m, 1000 * rpm), 16.5);
  CF_EXPECT_CLOSE(envelope_torque_Nm(m, 6000 * rpm) * 6000 * rpm, 5000.0, 1e-9);
  EXPECT_EQ(envelope_torque_Nm(m, 8100 * rpm), 0.0);
  // The PM8 map scaled: speed axis to 8000 rpm, torque peak to 16.5 N*m.
  CF_EXPECT_CLOSE(m.map.speed_max_rad_s, 8000 * rpm, 1e-9);
  CF_EXPECT_CLOSE(m.map.drive_torque_max_Nm.clamped(0.0), 16.5, 1e-12);
}

TEST(ScooterBattery, PaperEquations11And12) {
  const ScooterBattery& b = model().battery;
  const double E = 53.0, R = 0.12;
  // P_max = E^2 / 4R = 5.852 kW; the 150 A limit binds first: 53*150 - 0.12*150^2.
  CF_EXPECT_CLOSE(battery_discharge_power_max_W(b, 0.5, 1.0), 53 * 150 - 0.12 * 150 * 150, 1e-9);
  CF_EXPECT_CLOSE(battery_charge_power_max_W(b, 0.5, 1.0), 53 * 60 + 0.12 * 60 * 60, 1e-9);
  // Eq 11 with P in kW: I = (E - sqrt(E^2 - 4000 R P)) / 2R.
  for (double p_kW : {-3.0, -0.5, 0.2, 1.0, 3.0, 5.0}) {
    const double i_paper = (E - std::sqrt(E * E - 4000 * R * p_kW)) / (2 * R);
    CF_EXPECT_CLOSE(rint_solve(b.voc(0.5), b.r_ohm, p_kW * 1000).current_A, i_paper, 1e-9);
  }
  // SOC room: at SOC 0.0001 only 0.0001 * 3600 * 31.5 C are left for a 1 s step.
  const double i_left = 0.0001 * 3600 * 31.5;
  CF_EXPECT_CLOSE(battery_discharge_power_max_W(b, 0.0001, 1.0), E * i_left - R * i_left * i_left, 1e-9);
  EXPECT_EQ(battery_discharge_power_max_W(b, 0.0, 1.0), 0.0);
  EXPECT_EQ(battery_charge_power_max_W(b, 1.0, 1.0), 0.0);
  // Stored energy, constant V_oc: 3600 Q E dSOC.
  CF_EXPECT_CLOSE(battery_energy_between_J(b, 0.8, 0.5), 3600 * 31.5 * 53 * 0.3, 1e-6);
  CF_EXPECT_CLOSE(battery_energy_between_J(b, 0.5, 0.8), -3600 * 31.5 * 53 * 0.3, 1e-6);
}

TEST(ScooterBattery, LifepoCurveOption) {
  ScooterBatteryParams p = model().config.battery;
  p.voc_model = "curve";
  OcvCurveData c = load_ocv_curve(test::calib_dir() / "components/battery_lfp_ocv_apr18650m1b.toml");
  ScooterBattery b = make_scooter_battery(p, &c, "test");
  CF_EXPECT_CLOSE(b.voc(0.5), 16 * 3.2991, 1e-12);
  CF_EXPECT_CLOSE(b.voc(0.65), 16 * 0.5 * (3.3032 + 3.3163), 1e-12);
  // The exact piecewise integral against a fine midpoint sum.
  double sum = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) sum += b.voc(0.2 + (k + 0.5) * 0.7 / n) * 0.7 / n;
  CF_EXPECT_CLOSE_REL(battery_energy_between_J(b, 0.9, 0.2), 3600 * 31.5 * sum, 1e-9);
}

}  // namespace
}  // namespace cf
