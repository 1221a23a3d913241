#include "pipeline/regen_build.hpp"

#include "ev/plant_tables.hpp"
#include "regen/regen_memory.hpp"
#include "regen/regen_tables.hpp"

namespace cf {
namespace fs = std::filesystem;

RegenBuild build_regen(const fs::path& config, const RegenBuildOptions& o) {
  return build_regen(load_ev_config(config), o);
}

RegenBuild build_regen(EvModel model, const RegenBuildOptions& o) {
  RegenBuild b{std::move(model), {}, {}, {}, {}, {}, {}};
  const RegenGridParams& rp = b.model.config.regen;
  const RegenMethod method = parse_method(o.method.empty() ? rp.method : o.method, "--method");
  b.problem = make_regen_problem(b.model.motor, b.model.pack, rp, location(b.model.file));
  check_memory(regen_build_memory(b.problem, method, rp.smooth_lambda_soc_W_per_Nm2 > 0), o.max_memory_GB,
               location(b.model.file), std::string("regen build (") + method_name(method) + ")");
  b.sweep = sweep_regen_grid(b.problem, o.threads, o.progress);
  SmoothOptions so;
  so.lambda = rp.smooth_lambda_W_per_Nm2;
  so.lambda_soc = rp.smooth_lambda_soc_W_per_Nm2;
  so.max_step_Nm = rp.smooth_max_step_Nm;
  so.verbose = o.verbose;
  b.final = solve_regen_table(b.problem, b.sweep, method, so, o.threads, o.progress);
  b.limits = current_limit_tables(b.problem);
  const WheelConversion wheel{b.model.config.drivetrain.gear_ratio, b.model.config.drivetrain.efficiency,
                              b.model.config.vehicle.wheel_radius_m};
  b.tables = regen_table_set(b.model.name, b.problem, b.sweep, b.final, b.limits, wheel, b.model.provenance);
  b.plant = plant_table_set(b.model);
  b.summary = regen_summary(b.problem, b.sweep, b.final);
  return b;
}

}  // namespace cf
