#include "pipeline/scooter_build.hpp"

#include <cstdio>
#include <cstdlib>

#include "core/atomic_file.hpp"
#include "core/parallel.hpp"
#include "core/format.hpp"
#include "core/hdf5_io.hpp"
#include "ems/fuzzy_io.hpp"
#include "ems/scooter_plant_tables.hpp"
#include "pipeline/table_outputs.hpp"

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

ScooterBuild build_scooter(const fs::path& config, const ScooterBuildOptions& opt) {
  ScooterBuild b;
  b.model = load_scooter_config(config);
  if (opt.tuned_fuzzy.empty()) {
    b.tune = tune_fuzzy(b.model, TuneOptions{opt.seed, opt.jobs, opt.progress});
    b.model.tuned_fuzzy = b.tune->tuned;
    b.tune_source = "tuned with seed " + std::to_string(opt.seed);
  } else {
    b.model.tuned_fuzzy = read_fuzzy_tables(opt.tuned_fuzzy);
    b.tune_source = "reused from " + opt.tuned_fuzzy.generic_string();
  }
  if (opt.tuned_fuzzy_state.empty()) {
    b.tune_state = tune_fuzzy_state(b.model, TuneOptions{opt.seed, opt.jobs, opt.progress});
    b.model.tuned_fuzzy_state = b.tune_state->tuned;
    b.tune_state_source = "tuned with seed " + std::to_string(opt.seed);
  } else {
    b.model.tuned_fuzzy_state = read_fuzzy_state_tables(opt.tuned_fuzzy_state);
    b.tune_state_source = "reused from " + opt.tuned_fuzzy_state.generic_string();
  }
  b.tuned_tables = fuzzy_table_set(*b.model.tuned_fuzzy, b.model.name + "_fuzzy",
                                   "Tuned fuzzy energy managers of " + b.model.name +
                                       ", memoryless and stateful (calforge ems tune, SPEC C.2)",
                                   b.model.provenance);
  add_fuzzy_state_tables(b.tuned_tables, *b.model.tuned_fuzzy_state);  // calforge-rt's --manager fuzzy_state
  b.plant = scooter_plant_table_set(b.model);
  const TuneParams& tp = b.model.config.tune;
  nlohmann::ordered_json cj;
  std::string ct = "Every strategy on the tuner's runs (SOC-corrected fuel; gap_dp_% = gap to the DP optimum).\n"
                   "training runs (the tuner's objective):\n";
  nlohmann::ordered_json tj = nlohmann::ordered_json::array(), vj = nlohmann::ordered_json::array();
  // Every run's comparison (its DP is seconds of one thread) on opt.jobs
  // threads; each writes its own slot, so the result does not depend on them.
  std::vector<const TuneRunParams*> all;
  for (const auto& r : tp.training) all.push_back(&r);
  for (const auto& r : tp.validation) all.push_back(&r);
  std::vector<EmsComparison> cmp(all.size());
  parallel_for(all.size(), std::max(1u, opt.jobs), [&](std::size_t i) {
    cmp[i] = compare_strategies(b.model, make_tune_run_profile(b.model, *all[i]), all[i]->soc0, tune_run_label(*all[i]));
  });
  b.training.assign(cmp.begin(), cmp.begin() + static_cast<std::ptrdiff_t>(tp.training.size()));
  b.validation.assign(cmp.begin() + static_cast<std::ptrdiff_t>(tp.training.size()), cmp.end());
  for (const auto& c : b.training) {
    ct += comparison_text(c);
    tj.push_back(comparison_json(c));
  }
  ct += "validation runs (never used in tuning):\n";
  for (const auto& c : b.validation) {
    ct += comparison_text(c);
    vj.push_back(comparison_json(c));
  }
  const TuneObjective obj(b.model, tp.training);
  ct += "tuning objective on the training runs: config's system " + num(obj(b.model.fuzzy), 8) + ", tuned " +
        num(obj(*b.model.tuned_fuzzy), 8) + "; stateful: config's " + num(obj(b.model.fuzzy_state), 8) + ", tuned " +
        num(obj(*b.model.tuned_fuzzy_state), 8) + "\n";
  b.comparison_text = ct;
  cj["training"] = tj;
  cj["validation"] = vj;
  round_json_numbers(cj, 6);
  b.comparison_json = cj.dump(2) + "\n";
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
  std::vector<fs::path> out{f.h5, f.header, f.summary, json, traces};
  const OutputFiles t = write_table_outputs(dir, b.tuned_tables, "", b.plant);
  out.push_back(t.h5);
  out.push_back(t.header);
  out.push_back(t.plant_header);
  const std::string tn = name + "_fuzzy";
  auto text = [&](const fs::path& p, const std::string& content) {
    write_file_atomic(p, content);
    out.push_back(p);
  };
  text(dir / (tn + ".fll"), fuzzy_to_fll(*b.model.tuned_fuzzy, tn));
  text(dir / (tn + ".fis"), fuzzy_to_fis(*b.model.tuned_fuzzy, tn));
  text(dir / (tn + "_default.fll"), fuzzy_to_fll(b.model.fuzzy, tn + "_default"));
  text(dir / (tn + "_default.fis"), fuzzy_to_fis(b.model.fuzzy, tn + "_default"));
  // The stateful manager (SPEC C.2): one engine with the generator state G.
  const std::string zn = name + "_fuzzy_state";
  text(dir / (zn + ".fll"), fuzzy_state_to_fll(*b.model.tuned_fuzzy_state, zn));
  text(dir / (zn + ".fis"), fuzzy_state_to_fis(*b.model.tuned_fuzzy_state, zn));
  text(dir / (zn + "_default.fll"), fuzzy_state_to_fll(b.model.fuzzy_state, zn + "_default"));
  text(dir / (zn + "_default.fis"), fuzzy_state_to_fis(b.model.fuzzy_state, zn + "_default"));
  text(dir / (name + "_comparison.txt"), b.comparison_text);
  text(dir / (name + "_comparison.json"), b.comparison_json);
  return out;
}

}  // namespace cf
