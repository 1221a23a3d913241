#include "ems/scooter_build.hpp"

#include <cstdio>
#include <cstdlib>

#include "core/atomic_file.hpp"
#include "core/hdf5_io.hpp"
#include "regen/regen_build.hpp"

namespace cf {
namespace fs = std::filesystem;

void round_json_numbers(nlohmann::ordered_json& j, int digits) {
  if (j.is_number_float()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, j.get<double>());
    j = std::strtod(buf, nullptr);
  } else if (j.is_structured()) {
    for (auto& v : j) round_json_numbers(v, digits);
  }
}

ScooterBuild build_scooter(const fs::path& config) {
  ScooterBuild b;
  b.model = load_scooter_config(config);
  b.experiments = run_scooter_experiments(b.model, true);
  b.tables = scooter_table_set(b.model);
  b.summary = scooter_summary(b.model, b.experiments);
  const ScooterExperiments& e = b.experiments;
  b.traces.push_back(ems_trace_table_set("electric", e.electric_trace, b.model.provenance));
  for (std::size_t i = 0; i < e.hybrid.size(); ++i)
    b.traces.push_back(ems_trace_table_set(e.hybrid[i].strategy, e.hybrid_traces[i], b.model.provenance));
  for (auto& t : b.traces) t.description += " (" + std::string(t.name == "electric" ? "experiment 1" : "experiment 2") + ")";
  nlohmann::ordered_json j = scooter_experiments_json(e);
  round_json_numbers(j, 6);
  b.scooter_experiments_json = j.dump(2) + "\n";
  return b;
}

std::vector<fs::path> write_scooter_outputs(const fs::path& dir, const ScooterBuild& b) {
  for (const auto& t : b.traces) t.validate();
  OutputFiles f = write_table_outputs(dir, b.tables, b.summary);
  const std::string name = b.model.name;
  const fs::path json = dir / (name + "_experiments.json");
  const fs::path traces = dir / (name + "_traces.h5");
  write_file_atomic(json, b.scooter_experiments_json);
  write_h5(traces, b.traces);
  return {f.h5, f.header, f.summary, json, traces};
}

}  // namespace cf
