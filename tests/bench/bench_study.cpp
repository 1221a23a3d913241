// A study of 64 EV cases (8 masses x 8 charge-current limits on ev_thesis,
// grid regen table + FTP-75 active each), run on 1 and 2 jobs. Target
// (issue 8): >= 1.8x faster with 2 jobs than with 1. Each iteration starts
// from an empty journal, so every case runs.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "study/study_runner.hpp"
#include "study_bench_spec.hpp"

namespace {
namespace fs = std::filesystem;

fs::path spec_file() {
  static const fs::path p = cf::bench::write_study64_spec(fs::temp_directory_path() / "calforge_bench_study");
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
