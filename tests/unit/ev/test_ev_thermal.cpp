// The EV simulator with a pack that warms up (issue 21 items 3 and 5): the
// heat balance closes, the pack's temperature converges in dt, a pack with
// an enormous heat capacity is the fixed-temperature pack, a fixed pack at
// the config's temperature is today's run bit for bit, the controller looks
// the regen tables up at the pack's temperature of the step, and bad
// temperatures are errors.
#include <gtest/gtest.h>

#include <cmath>

#include "ev/ev_sim.hpp"
#include "ev/experiments.hpp"
#include "pipeline/regen_build.hpp"
#include "regen/regen_temperature.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

// ev_realistic's tables over (0, 25, 41) C on a coarse grid, grid method.
struct Fixture {
  RegenBuild build;
  RegenLimit limit;
};
const Fixture& fixture() {
  static const Fixture f = [] {
    EvModel m = load_ev_config(test::calib_dir() / "ev_realistic.toml");
    m.config.regen.soc_step_pct = 10;
    m.config.regen.speed_step_rpm = 250;
    m.config.regen.torque_step_Nm = 1;
    m.config.regen.temperature_C = {0.0, 25.0, 41.0};
    RegenBuildOptions o;
    o.method = "grid";
    o.threads = 2;
    Fixture x{build_regen(m, o), {}};
    x.limit = regen_limit_from_tables(x.build.tables, "test", 25.0);
    return x;
  }();
  return f;
}
const EvModel& model() { return fixture().build.model; }

const Cycle& cycle_of(const std::string& name) {
  static const Cycle ftp = load_cycle("ftp75");
  static const Cycle us06 = capped_cycle(load_cycle("us06"), top_speed_mps(model()));
  static const Cycle ece = load_cycle("ece15");
  return name == "ftp75" ? ftp : name == "us06_capped" ? us06 : ece;
}

SimResult run(const EvModel& m, const std::string& cycle, std::optional<bool> thermal, std::optional<double> temp_C,
              std::optional<double> dt = std::nullopt, bool trace = false) {
  SimOptions o;
  o.braking = Braking::kActive;
  o.thermal = thermal;
  o.ambient_C = temp_C;
  o.dt_s = dt;
  o.trace = trace;
  return simulate_ev(m, fixture().limit, cycle_of(cycle), o);
}

TEST(EvThermal, HeatBalanceClosesAndThePackWarms) {
  for (double ambient : {0.0, 25.0, 41.0}) {
    SCOPED_TRACE(ambient);
    const SimResult r = run(model(), "ftp75", true, ambient);
    const BatteryThermalResult& t = r.thermal;
    ASSERT_TRUE(t.enabled);
    EXPECT_EQ(t.temperature_start_C, ambient);  // soaked at the ambient
    EXPECT_GT(t.temperature_end_C, ambient);
    EXPECT_GE(t.temperature_max_C, t.temperature_end_C);
    EXPECT_LT(thermal_balance_rel_error(t), 1e-6);  // the bound; it closes to rounding
    EXPECT_LT(thermal_balance_rel_error(t), 1e-10);
    EXPECT_EQ(t.heat_joule_J, r.ledger.e_i2r_loss_J);  // the heat is the ledger's I^2 R_b, not R_conn's
    CF_EXPECT_CLOSE_REL(t.heat_stored_J, t.heat_capacity_J_per_K * (t.temperature_end_C - ambient), 1e-14);
    EXPECT_LT(r.ledger.wheel_balance().rel_error, 1e-9);
    EXPECT_LT(r.ledger.powertrain_balance().rel_error, 1e-9);
    // The fan runs only above its threshold (35 C): at 41 C all the time.
    EXPECT_NEAR(t.fan_on_s, ambient >= 35.0 ? r.duration_s : 0.0, 1e-6);
    // 41 C is the data's last column: above it once the pack warms.
    if (ambient < 41.0) EXPECT_EQ(t.outside_data_s, 0.0);
    else EXPECT_GT(t.outside_data_s, 0.9 * r.duration_s);
  }
  // A cold pack has the larger resistance: more heat on the same cycle.
  EXPECT_GT(run(model(), "ftp75", true, 0.0).thermal.heat_joule_J, run(model(), "ftp75", true, 25.0).thermal.heat_joule_J);
}

TEST(EvThermal, TemperatureRiseConvergesInDt) {
  std::vector<double> rise;
  for (double dt : {0.2, 0.1, 0.05}) {
    const SimResult r = run(model(), "us06_capped", true, 0.0, dt);
    rise.push_back(r.thermal.temperature_end_C - r.thermal.temperature_start_C);
  }
  const double e1 = std::fabs(rise[0] - rise[1]), e2 = std::fabs(rise[1] - rise[2]);
  std::cout << "US06 (capped) from 0 C, temperature rise at dt 0.2 / 0.1 / 0.05 s: " << rise[0] << " / " << rise[1] << " / " << rise[2] << " K\n";
  EXPECT_GT(rise[2], 0.1);
  EXPECT_LT(e2, 1e-3 * rise[2]);
  EXPECT_LT(e2, e1 + 1e-12);
}

TEST(EvThermal, EnormousHeatCapacityIsTheFixedTemperaturePack) {
  EvModel m = model();
  m.thermal->kernel.heat_capacity_J_per_K = 1e30;
  for (double t : {0.0, 12.5, 25.0}) {
    SCOPED_TRACE(t);
    const SimResult warm = run(m, "ftp75", true, t);
    const SimResult fixed = run(m, "ftp75", false, t);
    EXPECT_FALSE(fixed.thermal.enabled);
    EXPECT_LT(std::fabs(warm.thermal.temperature_end_C - t), 1e-20);
    CF_EXPECT_CLOSE_REL(warm.ledger.e_reg_J, fixed.ledger.e_reg_J, 1e-12);
    CF_EXPECT_CLOSE_REL(warm.ledger.e_dis_J, fixed.ledger.e_dis_J, 1e-12);
    CF_EXPECT_CLOSE_REL(warm.soc_end, fixed.soc_end, 1e-12);
    CF_EXPECT_CLOSE_REL(warm.ledger.e_coulombic_loss_J, fixed.ledger.e_coulombic_loss_J, 1e-10);
  }
}

TEST(EvThermal, FixedPackAtTheConfigTemperatureIsTodaysRunBitForBit) {
  const SimResult a = run(model(), "ftp75", std::nullopt, std::nullopt);
  const SimResult b = run(model(), "ftp75", false, 25.0);
  EXPECT_EQ(a.ledger.e_reg_J, b.ledger.e_reg_J);
  EXPECT_EQ(a.ledger.e_dis_J, b.ledger.e_dis_J);
  EXPECT_EQ(a.soc_end, b.soc_end);
  // A cold fixed pack: the same motor energies where no limit binds, but
  // more I^2 R and less charge kept.
  const SimResult cold = run(model(), "ftp75", false, 0.0);
  std::cout << "FTP-75 fixed pack 25 / 0 C: E_reg " << a.ledger.e_reg_J << " / " << cold.ledger.e_reg_J << " J, I2R "
            << a.ledger.e_i2r_loss_J << " / " << cold.ledger.e_i2r_loss_J << " J, SOC end " << a.soc_end << " / "
            << cold.soc_end << "\n";
  EXPECT_GT(cold.ledger.e_i2r_loss_J, 1.5 * a.ledger.e_i2r_loss_J);
  EXPECT_LT(cold.ledger.e_reg_J, a.ledger.e_reg_J + 1e-6);
}

TEST(EvThermal, ControllerLooksTheTablesUpAtThePacksTemperature) {
  // A pack with 1/500 of its heat capacity warms from 0 C through the 3-D
  // table's 0 .. 25 C interval on one cycle: every braking step's limit is
  // the trilinear lookup at that step's SOC, speed and temperature.
  EvModel m = model();
  m.thermal->kernel.heat_capacity_J_per_K /= 500.0;
  const SimResult r = run(m, "ftp75", true, 0.0, std::nullopt, true);
  EXPECT_GT(r.thermal.temperature_max_C, 10.0);
  const RegenLimit& lim = fixture().limit;
  ASSERT_TRUE(lim.has_temperature_axis());
  std::size_t braking = 0, between = 0;
  for (std::size_t k = 0; k < r.trace.time_s.size(); ++k) {
    if (r.trace.regen_limit_Nm[k] == 0.0) continue;
    ++braking;
    const double temp = r.trace.battery_temperature_C[k];
    if (temp > 0.5 && temp < 24.5) ++between;
    Lut2::Hint h;
    const double w = r.trace.motor_speed_rpm[k] * config::kRpmToRadPerS;
    EXPECT_NEAR(r.trace.regen_limit_Nm[k], lim.at(r.trace.soc_pct[k] / 100.0, w, temp, h), 1e-9) << k;
  }
  EXPECT_GT(braking, 1000u);
  EXPECT_GT(between, 100u);
}

// What the temperature axis buys (the premise): from 90 % SOC a cold
// pack takes far less charge before its terminal voltage reaches the limit.
// The 3-D table holds the limit; its 25 C plane alone, the map without the
// axis, drives the cold pack over it.
TEST(EvThermal, TheTemperatureAxisKeepsAColdPackBelowItsVoltageLimit) {
  SimOptions o;
  o.braking = Braking::kActive;
  o.thermal = true;
  o.ambient_C = 0.0;
  o.initial_soc = 0.9;
  const RegenLimit& lim = fixture().limit;
  const SimResult with_axis = simulate_ev(model(), lim, cycle_of("us06_capped"), o);
  const SimResult plane_25 = simulate_ev(model(), lim.plane_at(25.0), cycle_of("us06_capped"), o);
  std::cout << "US06 from 90 % SOC at 0 C: max V_b " << with_axis.battery.terminal_voltage_max_V << " V (3-D), "
            << plane_25.battery.terminal_voltage_max_V << " V (25 C plane); over the limit "
            << with_axis.battery.over_voltage_s << " / " << plane_25.battery.over_voltage_s << " s; E_reg "
            << with_axis.ledger.e_reg_J << " / " << plane_25.ledger.e_reg_J << " J\n";
  EXPECT_EQ(with_axis.battery.over_voltage_s, 0.0);
  EXPECT_GT(plane_25.battery.over_voltage_s, 1.0);
  EXPECT_GT(plane_25.battery.terminal_voltage_max_V, model().pack.voltage_max_V * (1.0 + kBatteryLimitTolerance));
  EXPECT_LT(with_axis.ledger.e_reg_J, plane_25.ledger.e_reg_J);  // the price: less regen while the pack is cold
  // A warm pack: the 25 C plane is the table there, nothing over.
  o.ambient_C = 25.0;
  EXPECT_EQ(simulate_ev(model(), lim.plane_at(25.0), cycle_of("us06_capped"), o).battery.over_voltage_s, 0.0);
}

TEST(EvThermal, BadTemperaturesAreErrors) {
  SimOptions o;
  o.battery_temperature_C = 50.0;  // the data ends at 41 C
  EXPECT_THROW(simulate_ev(model(), fixture().limit, load_cycle("ece15"), o), UserError);
  o.battery_temperature_C.reset();
  o.ambient_C = 70.0;
  EXPECT_THROW(simulate_ev(model(), fixture().limit, load_cycle("ece15"), o), UserError);
  EvModel m = model();
  m.thermal.reset();  // cell data without [thermal]
  o.ambient_C.reset();
  o.thermal = true;
  EXPECT_THROW(simulate_ev(m, fixture().limit, load_cycle("ece15"), o), UserError);
}

}  // namespace
}  // namespace cf
