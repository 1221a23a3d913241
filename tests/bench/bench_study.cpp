// A study of 64 EV cases (8 masses x 8 charge-current limits on ev_thesis,
// grid regen table + FTP-75 active each), run on 1 and 2 jobs. Target
// (issue 8): >= 1.8x faster with 2 jobs than with 1. Each iteration starts
// from an empty journal, so every case runs.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "study/study_runner.hpp"

namespace {
namespace fs = std::filesystem;

fs::path spec_file() {
  static const fs::path p = [] {
    const fs::path dir = fs::temp_directory_path() / "calforge_bench_study";
    fs::create_directories(dir);
    std::ofstream(dir / "s.toml") << "kind = \"study\"\nbase = \"" << CF_SOURCE_DIR
                                  << "/calib/ev_thesis.toml\"\npipeline = \"ev\"\n"
                                     "[ev]\nregen_method = \"grid\"\ncycles = [\"ftp75\"]\nbraking = [\"active\"]\n"
                                     "[[parameter]]\nkey = \"vehicle.mass_kg\"\nfrom = 1200\nto = 2000\ncount = 8\n"
                                     "[[parameter]]\nkey = \"battery.charge_current_max_A\"\nfrom = 100\nto = 250\ncount = 8\n";
    return dir / "s.toml";
  }();
  return p;
}

void BM_Study64EvCases(benchmark::State& state) {
  const cf::StudySpec spec = cf::load_study_spec(spec_file());
  cf::StudyRunOptions o;
  o.out = spec_file().parent_path() / "out.h5";
  o.jobs = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(cf::study_journal_dir(o.out));
    state.ResumeTiming();
    benchmark::DoNotOptimize(cf::run_study(spec, o).ran);
  }
  state.SetItemsProcessed(state.iterations() * 64);
}
BENCHMARK(BM_Study64EvCases)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
