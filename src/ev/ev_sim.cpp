#include "ev/ev_sim.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"
#include "plant_ev_sim.h"

namespace cf {

namespace {

constexpr double kKmh = 3.6;

// The cycle as the kernels read it (plant_cycle.h), pointing into c.
plant_cycle cycle_view(const Cycle& c) {
  return plant_cycle{c.time_s.data(), c.speed_mps.data(), c.grade_rad.data(), c.size()};
}

}  // namespace

double thermal_balance_rel_error(const BatteryThermalResult& t) {
  return plant_pack_thermal_balance_rel_error(t.heat_joule_J, t.heat_stored_J, t.heat_out_J);
}

std::vector<StopRecord> find_stops(const Cycle& c) {
  const plant_cycle pc = cycle_view(c);
  std::vector<plant_ev_stop> buf(plant_ev_find_stops(&pc, nullptr, 0));
  plant_ev_find_stops(&pc, buf.data(), buf.size());
  return std::vector<StopRecord>(buf.begin(), buf.end());
}

double top_speed_mps(const EvModel& m) {
  return plant_vehicle_speed_mps(m.motor.speed_max_rad_s, m.config.drivetrain.gear_ratio, m.config.vehicle.wheel_radius_m);
}

void check_cycle_reachable(const EvModel& m, const Cycle& c, const std::string& where) {
  const double top = top_speed_mps(m);
  double vmax = 0.0;
  for (double v : c.speed_mps) vmax = std::max(vmax, v);
  if (vmax > top * (1.0 + 1e-9))
    throw UserError(where, "cycle " + c.name + " reaches " + num(vmax * kKmh, 5) + " km/h, above the " +
                               num(top * kKmh, 5) + " km/h that the motor's top speed (" +
                               num(m.motor.speed_max_rad_s / config::kRpmToRadPerS, 5) + " rpm) allows with gear_ratio " +
                               num(m.config.drivetrain.gear_ratio) + " and wheel_radius_m " +
                               num(m.config.vehicle.wheel_radius_m) + " (" + m.provenance.config_name + ")");
}

namespace {

// The pack of a run and its temperature (SimOptions's thermal fields over
// the config's [battery] and [battery.thermal]).
struct RunPack {
  std::optional<BatteryPack> rebuilt;  // the fixed pack at another temperature than the config's
  const BatteryPack* fixed = nullptr;  // the pack of a run without the thermal model
  bool thermal = false;
  plant_pack_thermal kernel{};
  double temperature_start_C = 0;
};

RunPack run_pack(const EvModel& model, const SimOptions& opt) {
  const BatteryParams& b = model.config.battery;
  RunPack p;
  p.thermal = opt.thermal.value_or(b.thermal.enabled);
  const double ambient = opt.ambient_C.value_or(b.thermal.ambient_C);
  p.temperature_start_C = opt.battery_temperature_C.value_or(opt.ambient_C.value_or(b.temperature_C));
  if (!(ambient >= -40.0 && ambient <= 60.0))
    throw UserError("--ambient-C", "ambient " + num(ambient) + " C: must be in -40 .. 60 C");
  const auto& tc = model.cells.temperature_C;
  if (!(p.temperature_start_C >= tc.front() && p.temperature_start_C <= tc.back()))
    throw UserError(opt.battery_temperature_C ? "--battery-temperature-C" : "--ambient-C",
                    "battery temperature " + num(p.temperature_start_C) + " C: outside the cell data's " +
                        num(tc.front()) + " .. " + num(tc.back()) + " C (" + model.cells.file.filename().string() +
                        "); not extrapolated");
  if (p.thermal) {
    if (!model.thermal)
      throw UserError("--thermal", "the cell data " + model.cells.file.filename().string() +
                                       " has no [thermal] table: no thermal model for this pack");
    p.kernel = model.thermal->kernel;
    p.kernel.ambient_C = ambient;
    return p;
  }
  if (p.temperature_start_C == b.temperature_C) {
    p.fixed = &model.pack;
  } else {
    BatteryParams at = b;
    at.temperature_C = p.temperature_start_C;
    p.rebuilt = make_battery_pack(model.cells, at, "--battery-temperature-C");
    p.fixed = &*p.rebuilt;
  }
  return p;
}


// The regen limit of the loop: the table's plane (a pack at one
// temperature), or the 3-D table at the pack's temperature.
struct LimitContext {
  const RegenLimit* limit;
  Lut2::Hint hint;
};
double limit_plane(void* ctx, double soc, double w_rad_s, double /*battery_C*/) {
  auto* c = static_cast<LimitContext*>(ctx);
  return c->limit->at(soc, w_rad_s, c->hint);
}
double limit_3d(void* ctx, double soc, double w_rad_s, double battery_C) {
  auto* c = static_cast<LimitContext*>(ctx);
  return c->limit->at(soc, w_rad_s, battery_C, c->hint);
}

void record_trace(void* ctx, const plant_ev_trace_row* r) {
  const double row[SimTrace::kColumns] = {r->t_s,
                                          r->speed_ref_mps * kKmh,
                                          r->speed_mps * kKmh,
                                          r->motor_torque_Nm,
                                          r->motor_speed_rad_s / config::kRpmToRadPerS,
                                          r->regen_force_N,
                                          r->friction_force_N,
                                          r->regen_limit_Nm,
                                          r->battery_power_W,
                                          r->battery_current_A,
                                          r->battery_voltage_V,
                                          r->soc * 100.0,
                                          r->battery_temperature_C};
  const auto columns = static_cast<SimTrace*>(ctx)->columns();
  for (std::size_t i = 0; i < SimTrace::kColumns; ++i) columns[i]->push_back(row[i]);
}

// The shared loop's two instantiations (plant_ev_sim.h), both observed (the
// battery's extremes, the trace when asked): the fixed pack, with nothing of
// the thermal path in its loop (bench_ev_simulate measures it), and the pack
// that warms.
int run_fixed(const plant_ev_run_in* in, plant_ev_run_out* out) { return plant_ev_sim_run(in, 0, 1, out); }
int run_thermal(const plant_ev_run_in* in, plant_ev_run_out* out) { return plant_ev_sim_run(in, 1, 1, out); }

SimResult run_ev(const EvModel& model, const RegenLimit& limit, const Cycle& cycle, const SimOptions& opt,
                 const RunPack& rp, const BatteryPack& pack) {
  const EvConfig& cfg = model.config;
  const double dt = opt.dt_s.value_or(cfg.simulation.dt_s);
  if (!std::isfinite(dt) || !(dt > 0.0)) throw UserError("--dt", "dt = " + num(dt) + ": must be finite and > 0 s");
  if (cycle.size() < 2) throw UserError(cycle.name, "a cycle needs at least 2 samples");
  const double span = cycle.time_s.back() - cycle.time_s.front();
  if (!(dt <= span)) throw UserError("--dt", "dt = " + num(dt) + " s: longer than the cycle (" + num(span) + " s)");
  if (!(std::floor(span / dt + 1e-9) <= PLANT_EV_SIM_MAX_STEPS))
    throw UserError("--dt", "dt = " + num(dt) + " s: more than 1e8 steps over " + num(span) + " s");
  const double soc0 = opt.initial_soc.value_or(cfg.simulation.initial_soc);
  if (!(soc0 >= 0.0 && soc0 <= 1.0)) throw UserError("", "initial SOC " + num(soc0 * 100) + " %: must be in 0 .. 100 %");

  const plant_ev plant = ev_plant_view(model, pack);
  if (const char* why = plant_ev_sim_problem(&plant)) throw UserError(model.provenance.config_name, why);
  const plant_pack_columns columns = model.pack_columns.columns();
  LimitContext lc{&limit, {}};
  SimResult r;
  const plant_cycle pc = cycle_view(cycle);
  std::vector<plant_ev_stop> stops(plant_ev_find_stops(&pc, nullptr, 0));
  plant_ev_find_stops(&pc, stops.data(), stops.size());
  if (opt.trace)
    for (auto* c : r.trace.columns()) c->reserve(static_cast<std::size_t>(std::floor(span / dt + 1e-9)));

  plant_ev_run_in in{};
  in.plant = &plant;
  in.cycle = pc;
  in.blend = make_blend_params(cfg.brake, cfg.blending, cfg.vehicle, cfg.drivetrain, opt.braking,
                               model.provenance.config_name);
  in.dt_s = dt;
  in.soc_start = soc0;
  in.temperature_start_C = rp.temperature_start_C;
  in.ambient_C = rp.thermal ? rp.kernel.ambient_C : opt.ambient_C.value_or(cfg.battery.thermal.ambient_C);
  in.thermal = rp.thermal ? &rp.kernel : nullptr;
  in.columns = &columns;
  in.regen_limit = rp.thermal ? limit_3d : limit_plane;
  in.regen_ctx = &lc;
  in.trace = opt.trace ? record_trace : nullptr;
  in.trace_ctx = &r.trace;
  in.charge_current_over_A = pack.charge_current_max_A * (1.0 + kBatteryLimitTolerance);
  in.voltage_over_V = pack.voltage_max_V * (1.0 + kBatteryLimitTolerance);
  in.stops = stops.data();
  in.n_stops = stops.size();

  plant_ev_run_out out;
  const int rc = rp.thermal ? run_thermal(&in, &out) : run_fixed(&in, &out);
  if (rc == CF_ERR_BADINPUT)
    throw std::runtime_error("cf_blend_step rejected its input at t = " + num(out.failed_at_s) + " s");
  if (rc != CF_OK) throw std::logic_error("the EV loop refused a run its caller checked (status " + num(rc) + ")");

  r.cycle = cycle.name;
  r.braking = opt.braking;
  r.dt_s = out.dt_s;
  r.steps = out.steps;
  r.duration_s = out.duration_s;
  r.distance_m = out.distance_m;
  r.soc_start = out.soc_start;
  r.soc_end = out.soc_end;
  r.ledger = EnergyLedger(out.ledger);
  r.speed_error_rms_mps = out.speed_error_rms_mps;
  r.speed_error_max_mps = out.speed_error_max_mps;
  r.stops.assign(stops.begin(), stops.end());
  r.e_kin_stops_J = out.e_kin_stops_J;
  r.battery = BatteryExtremes(out.battery);
  r.thermal = BatteryThermalResult(out.thermal);
  return r;
}

}  // namespace

plant_ev ev_plant_view(const EvModel& model, const BatteryPack& pack) {
  const EvConfig& cfg = model.config;
  plant_ev p{};
  p.mass_kg = cfg.vehicle.mass_kg;
  p.rotating_mass_kg = cfg.vehicle.rotating_mass_kg;
  p.frontal_area_m2 = cfg.vehicle.frontal_area_m2;
  p.drag_coefficient = cfg.vehicle.drag_coefficient;
  p.wheel_radius_m = cfg.vehicle.wheel_radius_m;
  p.rolling_resistance = cfg.vehicle.rolling_resistance;
  p.air_density_kg_m3 = cfg.vehicle.air_density_kg_m3;
  p.gravity_mps2 = cfg.vehicle.gravity_mps2;
  p.gear_ratio = cfg.drivetrain.gear_ratio;
  p.drivetrain_efficiency = cfg.drivetrain.efficiency;
  p.kp_per_mps = cfg.driver.kp_per_mps;
  p.ki_per_m = cfg.driver.ki_per_m;
  p.feed_forward = cfg.driver.feed_forward ? 1.0 : 0.0;
  p.brake_pedal_gain_N = cfg.driver.brake_gain_N;  // G_brk (SPEC A.3)
  p.motor_drive_torque_max_Nm = model.motor.drive_torque_max_Nm.view();
  p.motor_drive_loss_W = model.motor.drive_loss_W.view();
  p.motor_gen_loss_W = model.motor.gen_loss_W.view();
  p.battery_voc_V = pack.voc_V.view();
  p.battery_r_dis_ohm = pack.r_dis_ohm.view();
  p.battery_r_chg_ohm = pack.r_chg_ohm.view();
  p.battery_capacity_Ah = pack.capacity_Ah;
  p.battery_coulombic_eff = pack.coulombic_eff;
  p.battery_voltage_min_V = pack.voltage_min_V;
  p.battery_discharge_current_max_A = pack.discharge_current_max_A;
  p.battery_connection_resistance_ohm = pack.connection_resistance_ohm;
  p.battery_temperature_C = pack.temperature_C;
  return p;
}

SimResult simulate_ev(const EvModel& model, const RegenLimit& limit, const Cycle& cycle, const SimOptions& opt) {
  const RunPack rp = run_pack(model, opt);
  // A warming pack: its Rint data from the columns, its limits and R_conn
  // (the same at every temperature) from the config's pack.
  if (rp.thermal) return run_ev(model, limit, cycle, opt, rp, model.pack);
  // A fixed pack: the regen plane at its temperature (a 3-D table's plane
  // there; the table itself when 2-D or built there).
  if (limit.has_temperature_axis() && rp.temperature_start_C != limit.plane_temperature_C)
    return run_ev(model, limit.plane_at(rp.temperature_start_C), cycle, opt, rp, *rp.fixed);
  return run_ev(model, limit, cycle, opt, rp, *rp.fixed);
}

}  // namespace cf
