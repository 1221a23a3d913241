#include "regen/regen_build.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/hdf5_io.hpp"
#include "ev/plant_tables.hpp"
#include "export/c_header.hpp"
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
  b.sweep = sweep_regen_grid(b.problem, o.threads);
  SmoothOptions so;
  so.lambda = rp.smooth_lambda_W_per_Nm2;
  so.lambda_soc = rp.smooth_lambda_soc_W_per_Nm2;
  so.max_step_Nm = rp.smooth_max_step_Nm;
  so.verbose = o.verbose;
  b.final = solve_regen_table(b.problem, b.sweep, method, so, o.threads);
  b.limits = current_limit_tables(b.problem);
  const WheelConversion wheel{b.model.config.drivetrain.gear_ratio, b.model.config.drivetrain.efficiency,
                              b.model.config.vehicle.wheel_radius_m};
  b.tables = regen_table_set(b.model.name, b.problem, b.sweep, b.final, b.limits, wheel, b.model.provenance);
  b.plant = plant_table_set(b.model);
  b.summary = regen_summary(b.problem, b.sweep, b.final);
  return b;
}

OutputFiles write_table_outputs(const fs::path& dir, const TableSet& set, const std::string& summary,
                                const TableSet& plant) {
  set.validate();
  const bool has_plant = !plant.tables.empty();
  const TableSet file_set = has_plant ? with_plant(set, plant) : set;
  if (has_plant) file_set.validate();
  const std::string header = c_header(ecu_subset(set));
  const std::string plant_header = has_plant ? c_header(plant) : std::string();
  ensure_writable_dir(dir);
  OutputFiles f{dir / (set.name + ".h5"), dir / (set.name + ".h"), {}, {}};
  write_h5(f.h5, file_set);
  write_file_atomic(f.header, header);
  if (has_plant) {
    f.plant_header = dir / (plant.name + ".h");
    write_file_atomic(f.plant_header, plant_header);
  }
  if (!summary.empty()) {
    f.summary = dir / (set.name + "_summary.txt");
    write_file_atomic(f.summary, summary);
  }
  return f;
}

}  // namespace cf
