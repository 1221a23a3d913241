// The EV run loop both simulators share (src/plant/plant_ev_sim.h), run
// directly on the thesis car: the stops it finds, a stop that spans the run
// (its energies are the ledger's, exactly), its instantiations (observed or
// not, traced or not), which must give the same physics bit for bit, and its
// battery step and discharge limit (SOC integration with coulombic
// efficiency, P_max flagged and never NaN, the limit on current or voltage).
#include "plant_ev_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/cycle.hpp"
#include "ev/ev_config.hpp"
#include "ev/ev_sim.hpp"
#include "models/brake_blend.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

const EvModel& model() {
  static const EvModel m = load_ev_config(test::calib_dir() / "ev_thesis.toml");
  return m;
}

// A regen limit of its own: the same torque everywhere (N*m).
double constant_limit(void* ctx, double, double, double) { return *static_cast<const double*>(ctx); }

struct LoopRun {
  plant_ev plant{};
  Cycle cycle;
  std::vector<plant_ev_stop> stops;
  double limit_Nm = 60.0;
  plant_ev_run_in in{};
};

// The run's inputs over `cycle` (kept in r, which must not move), active braking.
void prepare(LoopRun& r, Cycle cycle, double dt) {
  const EvModel& m = model();
  r.plant = ev_plant_view(m, m.pack);
  r.cycle = std::move(cycle);
  const plant_cycle pc{r.cycle.time_s.data(), r.cycle.speed_mps.data(), r.cycle.grade_rad.data(), r.cycle.size()};
  r.stops.resize(plant_ev_find_stops(&pc, nullptr, 0));
  plant_ev_find_stops(&pc, r.stops.data(), r.stops.size());
  r.in.plant = &r.plant;
  r.in.cycle = pc;
  r.in.blend = make_blend_params(m.config.brake, m.config.blending, m.config.vehicle, m.config.drivetrain,
                                 Braking::kActive, "test");
  r.in.dt_s = dt;
  r.in.soc_start = 0.7;
  r.in.temperature_start_C = 25.0;
  r.in.regen_limit = constant_limit;
  r.in.regen_ctx = &r.limit_Nm;
  r.in.charge_current_over_A = m.pack.charge_current_max_A;
  r.in.voltage_over_V = m.pack.voltage_max_V;
  r.in.stops = r.stops.data();
  r.in.n_stops = r.stops.size();
}

int run_plain(const plant_ev_run_in* in, plant_ev_run_out* out) { return plant_ev_sim_run(in, 0, 0, out); }
int run_observed(const plant_ev_run_in* in, plant_ev_run_out* out) { return plant_ev_sim_run(in, 0, 1, out); }

bool same_bits(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

TEST(PlantEvSim, FindsEachStopsFinalDecreasingRun) {
  const std::vector<double> t{0, 1, 2, 3, 4, 5, 6, 7, 8};
  const std::vector<double> v{0, 5, 10, 6, 0, 0, 3, 2, 0};
  const std::vector<double> g(t.size(), 0.0);
  const plant_cycle c{t.data(), v.data(), g.data(), t.size()};
  ASSERT_EQ(plant_ev_find_stops(&c, nullptr, 0), 2u);
  plant_ev_stop s[2];
  ASSERT_EQ(plant_ev_find_stops(&c, s, 2), 2u);
  EXPECT_EQ(s[0].t_start_s, 2.0);  // from the 10 m/s peak down to 0 at t = 4
  EXPECT_EQ(s[0].t_end_s, 4.0);
  EXPECT_EQ(s[1].t_start_s, 6.0);
  EXPECT_EQ(s[1].t_end_s, 8.0);
  plant_ev_stop one;
  EXPECT_EQ(plant_ev_find_stops(&c, &one, 1), 2u);  // counts them all, writes what fits
  EXPECT_EQ(one.t_start_s, 2.0);
}

TEST(PlantEvSim, AStopThatSpansTheRunHasTheLedgersEnergies) {
  // 54 km/h to standstill in 10 s: one stop, from the first sample to the last.
  LoopRun r;
  prepare(r, Cycle{"stop", {0.0, 10.0}, {15.0, 0.0}, {0.0, 0.0}}, 0.01);
  ASSERT_EQ(r.stops.size(), 1u);
  plant_ev_run_out out;
  ASSERT_EQ(run_plain(&r.in, &out), CF_OK);
  const plant_ev_stop& s = r.stops[0];
  EXPECT_EQ(s.speed_start_mps, 15.0);
  EXPECT_EQ(s.e_kin_start_J, out.ledger.e_kin_start_J);
  EXPECT_EQ(s.e_reg_J, out.ledger.e_reg_J);
  EXPECT_EQ(s.e_roll_J, out.ledger.e_roll_J);
  EXPECT_EQ(s.e_aero_J, out.ledger.e_aero_J);
  EXPECT_EQ(s.e_brake_friction_J, out.ledger.e_brake_friction_J);
  EXPECT_EQ(s.e_brake_regen_wheel_J, out.ledger.e_brake_regen_wheel_J);
  EXPECT_GT(s.e_reg_J, 0.0);  // it did regenerate
  EXPECT_EQ(out.e_kin_stops_J, s.e_kin_start_J);
}

TEST(PlantEvSim, ObservedTracedAndPlainRunsHaveTheSamePhysics) {
  LoopRun r;
  prepare(r, load_cycle(test::calib_dir().string() + "/cycles/ftp75.csv"), 0.01);
  plant_ev_run_out plain, observed, traced;
  ASSERT_EQ(run_plain(&r.in, &plain), CF_OK);
  const std::vector<plant_ev_stop> plain_stops = r.stops;
  ASSERT_EQ(run_observed(&r.in, &observed), CF_OK);
  std::size_t rows = 0;
  double limit_max = 0.0;
  struct Seen {
    std::size_t* rows;
    double* limit_max;
  } seen{&rows, &limit_max};
  r.in.trace = [](void* ctx, const plant_ev_trace_row* row) {
    auto* s = static_cast<Seen*>(ctx);
    ++*s->rows;
    if (row->regen_limit_Nm > *s->limit_max) *s->limit_max = row->regen_limit_Nm;
  };
  r.in.trace_ctx = &seen;
  ASSERT_EQ(run_observed(&r.in, &traced), CF_OK);

  for (const plant_ev_run_out* o : {&observed, &traced}) {
    EXPECT_TRUE(same_bits(&o->ledger, &plain.ledger, sizeof plain.ledger));
    EXPECT_EQ(o->soc_end, plain.soc_end);
    EXPECT_EQ(o->speed_error_max_mps, plain.speed_error_max_mps);
  }
  for (std::size_t i = 0; i < r.stops.size(); ++i)
    EXPECT_TRUE(same_bits(&r.stops[i], &plain_stops[i], sizeof(plant_ev_stop))) << "stop " << i;
  // What only an observed run reports.
  EXPECT_EQ(plain.battery.charge_current_max_A, 0.0);
  EXPECT_GT(observed.battery.charge_current_max_A, 0.0);
  EXPECT_GT(observed.battery.terminal_voltage_max_V, 300.0);
  EXPECT_TRUE(same_bits(&traced.battery, &observed.battery, sizeof observed.battery));
  // A traced run records every step (it takes the full step while standing).
  EXPECT_EQ(rows, traced.steps);
  EXPECT_EQ(limit_max, r.limit_Nm);
}

TEST(PlantEvSim, SocIntegratesCurrentWithCoulombicEfficiencyOnCharge) {
  const BatteryPack& p = model().pack;
  const plant_ev pv = ev_plant_view(model(), p);
  plant_ev_hints h{};
  const double soc = 0.7, dt = 1.0;
  const plant_battery_step d = plant_ev_battery(&pv, soc, 20000.0, dt, &h);
  EXPECT_GT(d.current_A, 0.0);
  CF_EXPECT_CLOSE(d.soc_end, soc - d.current_A * dt / (3600.0 * p.capacity_Ah), 1e-15);
  CF_EXPECT_CLOSE_REL(d.p_bus_W, 20000.0, 1e-12);
  // Power identities of the step: EMF = terminal + I^2 R_b; terminal = bus + I^2 R_conn.
  CF_EXPECT_CLOSE_REL(d.p_chemical_W, d.p_terminal_W + d.loss_internal_W, 1e-12);
  CF_EXPECT_CLOSE_REL(d.p_terminal_W, d.p_bus_W + d.loss_connection_W, 1e-12);
  EXPECT_EQ(d.r_ohm, p.r_dis_ohm.clamped(soc));
  const plant_battery_step c = plant_ev_battery(&pv, soc, -20000.0, dt, &h);
  EXPECT_LT(c.current_A, 0.0);
  EXPECT_EQ(c.r_ohm, p.r_chg_ohm.clamped(soc));
  CF_EXPECT_CLOSE(c.soc_end, soc - c.current_A * p.coulombic_eff * dt / (3600.0 * p.capacity_Ah), 1e-15);
  CF_EXPECT_CLOSE_REL(c.p_stored_W, -c.voc_V * c.current_A * p.coulombic_eff, 1e-15);
}

TEST(PlantEvSim, BeyondPmaxDeliversPmaxFlaggedNeverNan) {
  const BatteryPack& p = model().pack;
  const plant_ev pv = ev_plant_view(model(), p);
  plant_ev_hints h{};
  const plant_battery_step b = plant_ev_battery(&pv, 0.5, 1e9, 0.01, &h);
  EXPECT_TRUE(b.power_limited);
  const double r = b.r_ohm + p.connection_resistance_ohm;
  CF_EXPECT_CLOSE_REL(b.p_bus_W, b.voc_V * b.voc_V / (4 * r), 1e-12);
  EXPECT_TRUE(std::isfinite(b.current_A) && std::isfinite(b.terminal_V) && std::isfinite(b.soc_end));
}

TEST(PlantEvSim, DischargeLimitHonoursCurrentAndVoltage) {
  const BatteryPack& p = model().pack;
  const plant_ev pv = ev_plant_view(model(), p);
  plant_ev_hints h{};
  for (double soc : {0.05, 0.5, 0.95}) {
    const double lim = plant_ev_discharge_power_limit(&pv, soc, &h);
    const plant_battery_step b = plant_ev_battery(&pv, soc, lim, 0.01, &h);
    EXPECT_FALSE(b.power_limited);
    EXPECT_LE(b.current_A, p.discharge_current_max_A * (1 + 1e-12)) << soc;
    EXPECT_GE(b.terminal_V, p.voltage_min_V * (1 - 1e-12)) << soc;
    // On one of the limits (not below both).
    const bool on_current = std::fabs(b.current_A - p.discharge_current_max_A) < 1e-6;
    const bool on_voltage = std::fabs(b.terminal_V - p.voltage_min_V) < 1e-6;
    EXPECT_TRUE(on_current || on_voltage) << soc;
    EXPECT_GE(lim, plant_ev_discharge_power_floor(&pv));
  }
}

TEST(PlantEvSim, RefusesWhatItCannotRun) {
  LoopRun r;
  prepare(r, Cycle{"stop", {0.0, 10.0}, {15.0, 0.0}, {0.0, 0.0}}, 0.01);
  plant_ev_run_out out;
  plant_ev_run_in bad = r.in;
  bad.dt_s = 0.0;
  EXPECT_EQ(run_plain(&bad, &out), CF_ERR_BADPARAM);
  bad = r.in;
  bad.dt_s = 20.0;  // longer than the cycle
  EXPECT_EQ(run_plain(&bad, &out), CF_ERR_BADPARAM);
  bad = r.in;
  bad.soc_start = 1.5;
  EXPECT_EQ(run_plain(&bad, &out), CF_ERR_BADPARAM);
  bad = r.in;
  bad.regen_limit = nullptr;
  EXPECT_EQ(run_plain(&bad, &out), CF_ERR_BADPARAM);
  plant_ev one_point = r.plant;
  one_point.motor_drive_torque_max_Nm.x.n = 1;
  EXPECT_NE(plant_ev_sim_problem(&one_point), nullptr);
  bad = r.in;
  bad.plant = &one_point;
  EXPECT_EQ(run_plain(&bad, &out), CF_ERR_BADPARAM);
  EXPECT_EQ(plant_ev_sim_problem(&r.plant), nullptr);
}

}  // namespace
}  // namespace cf
