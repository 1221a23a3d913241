#include "pipeline/regen_build.hpp"

#include <algorithm>
#include <sstream>

#include "components/battery_cells.hpp"
#include "core/format.hpp"
#include "core/parallel.hpp"
#include "ev/plant_tables.hpp"
#include "regen/regen_memory.hpp"
#include "regen/regen_tables.hpp"
#include "regen/regen_temperature.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {

// The packs of the planes: the model's own pack at battery.temperature_C
// (so one temperature gives today's tables byte for byte), the cell data at
// every other temperature.
std::vector<BatteryPack> plane_packs(const EvModel& m, const std::vector<double>& temps, const CellTableData& cells,
                                     const std::string& where) {
  std::vector<BatteryPack> packs;
  for (double t : temps) {
    if (t == m.config.battery.temperature_C) {
      packs.push_back(m.pack);
      continue;
    }
    BatteryParams p = m.config.battery;
    p.temperature_C = t;
    packs.push_back(make_battery_pack(cells, p, where));
  }
  return packs;
}

// One plane: today's summary. Several: a header line, then each plane's
// summary (where each limit binds) under its temperature.
std::string plane_summaries(const std::vector<RegenPlane>& planes) {
  if (planes.size() == 1) return regen_summary(planes[0].problem, planes[0].sweep, planes[0].final);
  std::ostringstream o;
  o << "regen tables over battery temperature: " << planes.size() << " planes at";
  for (std::size_t t = 0; t < planes.size(); ++t) o << (t == 0 ? " " : ", ") << num(planes[t].temperature_C);
  o << " C\n";
  for (const RegenPlane& p : planes)
    o << "\n== battery temperature " << num(p.temperature_C) << " C ==\n" << regen_summary(p.problem, p.sweep, p.final);
  return o.str();
}

}  // namespace

RegenBuild build_regen(const fs::path& config, const RegenBuildOptions& o) {
  return build_regen(load_ev_config(config), o);
}

RegenBuild build_regen(EvModel model, const RegenBuildOptions& o) {
  RegenBuild b{std::move(model), {}, {}, {}, {}};
  const RegenGridParams& rp = b.model.config.regen;
  const std::string where = location(b.model.file);
  const RegenMethod method = parse_method(o.method.empty() ? rp.method : o.method, "--method");
  const CellTableData cells = load_cell_table(b.model.config.battery.cells);
  const std::vector<double> temps =
      regen_temperatures(rp, cells.temperature_C, b.model.config.battery.temperature_C, where);
  const std::vector<BatteryPack> packs = plane_packs(b.model, temps, cells, where);
  b.planes.resize(temps.size());
  for (std::size_t t = 0; t < temps.size(); ++t) {
    b.planes[t].temperature_C = temps[t];
    b.planes[t].problem = make_regen_problem(b.model.motor, packs[t], rp, where);
  }
  // Every plane is held until the tables are stacked: the estimate of one, times the planes.
  std::vector<MemoryItem> mem = regen_build_memory(b.planes[0].problem, method, rp.smooth_lambda_soc_W_per_Nm2 > 0);
  if (temps.size() > 1)
    for (MemoryItem& it : mem) {
      it.bytes *= static_cast<double>(temps.size());
      it.what += " x " + std::to_string(temps.size()) + " battery temperatures";
    }
  check_memory(mem, o.max_memory_GB, where, std::string("regen build (") + method_name(method) + ")");
  SmoothOptions so;
  so.lambda = rp.smooth_lambda_W_per_Nm2;
  so.lambda_soc = rp.smooth_lambda_soc_W_per_Nm2;
  so.max_step_Nm = rp.smooth_max_step_Nm;
  so.verbose = o.verbose;
  // The sweep and the refinement use the threads inside each temperature;
  // Ipopt (its sequential MUMPS is not thread-safe) solves one plane after the other.
  for (RegenPlane& p : b.planes) {
    p.sweep = sweep_regen_grid(p.problem, o.threads, o.progress);
    p.final = solve_regen_table(p.problem, p.sweep, method, so, o.threads, o.progress);
  }
  parallel_for(temps.size(), std::max(1u, o.threads),
               [&](std::size_t t) { b.planes[t].limits = current_limit_tables(b.planes[t].problem); });
  const WheelConversion wheel{b.model.config.drivetrain.gear_ratio, b.model.config.drivetrain.efficiency,
                              b.model.config.vehicle.wheel_radius_m};
  std::vector<TableSet> sets;
  for (const RegenPlane& p : b.planes)
    sets.push_back(regen_table_set(b.model.name, p.problem, p.sweep, p.final, p.limits, wheel, b.model.provenance));
  b.tables = stack_temperature_planes(sets, temps);
  b.plant = plant_table_set(b.model);
  b.summary = plane_summaries(b.planes);
  return b;
}

}  // namespace cf
