#include "ev/ev_sim.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "ev/ev_sim_loop.hpp"

namespace cf {

using ev_loop::kKmh;


double thermal_balance_rel_error(const BatteryThermalResult& t) {
  return plant_pack_thermal_balance_rel_error(t.heat_joule_J, t.heat_stored_J, t.heat_out_J);
}

std::vector<StopRecord> find_stops(const Cycle& c) {
  std::vector<StopRecord> stops;
  for (std::size_t i = 1; i < c.size(); ++i) {
    if (!(c.speed_mps[i] == 0.0 && c.speed_mps[i - 1] > 0.0)) continue;
    std::size_t j = i - 1;
    while (j > 0 && c.speed_mps[j - 1] > c.speed_mps[j]) --j;
    StopRecord s;
    s.t_start_s = c.time_s[j];
    s.t_end_s = c.time_s[i];
    stops.push_back(s);
  }
  return stops;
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


namespace ev_loop {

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

}  // namespace ev_loop

SimResult simulate_ev(const EvModel& model, const RegenLimit& limit, const Cycle& cycle, const SimOptions& opt) {
  const ev_loop::RunPack rp = ev_loop::run_pack(model, opt);
  // A warming pack: its Rint data from the columns, its limits and R_conn
  // (the same at every temperature) from the config's pack.
  if (rp.thermal) return ev_loop::run_ev_thermal(model, limit, cycle, opt, rp, model.pack);
  // A fixed pack: the regen plane at its temperature (a 3-D table's plane
  // there; the table itself when 2-D or built there).
  if (limit.has_temperature_axis() && rp.temperature_start_C != limit.plane_temperature_C)
    return ev_loop::run_ev<false>(model, limit.plane_at(rp.temperature_start_C), cycle, opt, rp, *rp.fixed);
  return ev_loop::run_ev<false>(model, limit, cycle, opt, rp, *rp.fixed);
}

}  // namespace cf
