#include "regen/regen_build.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/hdf5_io.hpp"
#include "export/c_header.hpp"
#include "regen/regen_tables.hpp"

namespace cf {
namespace fs = std::filesystem;

RegenBuild build_regen(const fs::path& config, const RegenBuildOptions& o) {
  RegenBuild b{load_ev_config(config), {}, {}, {}, {}, {}, {}};
  const RegenGridParams& rp = b.model.config.regen;
  const RegenMethod method = parse_method(o.method.empty() ? rp.method : o.method, "--method");
  b.problem = make_regen_problem(b.model.motor, b.model.pack, rp, location(config));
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
  b.summary = regen_summary(b.problem, b.sweep, b.final);
  return b;
}

OutputFiles write_table_outputs(const fs::path& dir, const TableSet& set, const std::string& summary) {
  set.validate();
  const std::string header = c_header(ecu_subset(set));
  ensure_writable_dir(dir);
  OutputFiles f{dir / (set.name + ".h5"), dir / (set.name + ".h"), {}};
  write_h5(f.h5, set);
  write_file_atomic(f.header, header);
  if (!summary.empty()) {
    f.summary = dir / (set.name + "_summary.txt");
    write_file_atomic(f.summary, summary);
  }
  return f;
}

}  // namespace cf
