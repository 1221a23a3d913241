#include "regen/regen_build.hpp"

#include "core/atomic_file.hpp"
#include "core/hdf5_io.hpp"
#include "export/c_header.hpp"
#include "regen/regen_tables.hpp"

namespace cf {
namespace fs = std::filesystem;

RegenBuild build_regen(const fs::path& config, unsigned threads) {
  RegenBuild b{load_ev_config(config), {}, {}, {}, {}, {}};
  b.problem = make_regen_problem(b.model.motor, b.model.pack, b.model.config.regen);
  b.sweep = sweep_regen_grid(b.problem, threads);
  b.limits = current_limit_tables(b.problem);
  const WheelConversion wheel{b.model.config.drivetrain.gear_ratio, b.model.config.drivetrain.efficiency,
                              b.model.config.vehicle.wheel_radius_m};
  b.tables = regen_table_set(b.model.name, b.problem, b.sweep, b.limits, wheel, b.model.provenance);
  b.summary = regen_summary(b.problem, b.sweep);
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
