#include "pipeline/table_outputs.hpp"

#include "core/atomic_file.hpp"
#include "core/hdf5_io.hpp"
#include "export/c_header.hpp"

namespace cf {
namespace fs = std::filesystem;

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
