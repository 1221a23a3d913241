// The 64-case EV study of bench_study.cpp under MPI. Target (issue 8): 2
// ranks within 10 % of 2 threads.
//
//   mpirun -np 2 build/release/tests/bench/bench_study_mpi   # 2 ranks x 1 thread
//   build/release/tests/bench/bench_study_mpi                # 2 threads, one process
//
// Launched by mpirun, every rank runs the same fixed number of iterations
// (Google Benchmark's adaptive count could differ between ranks, and every
// iteration is a collective study); rank 0 times and prints, the others are
// silent. Without mpirun the same study runs on 2 threads, so one binary
// gives both figures. The time is that of run_study (check, run, write),
// not of mpirun's start-up (~0.4 s, paid once per job). Each iteration starts
// from an empty journal, so every case runs.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "study/study_mpi.hpp"
#include "study/study_runner.hpp"
#include "study_bench_spec.hpp"

namespace {
namespace fs = std::filesystem;

std::unique_ptr<cf::MpiSession> g_mpi;

fs::path spec_file() {
  // One folder per job; every rank writes the same spec atomically and reads it.
  static const fs::path p = [] {
    const char* job = std::getenv("OMPI_MCA_orte_ess_jobid");
    return cf::bench::write_study64_spec(fs::temp_directory_path() /
                                         ("calforge_bench_study_mpi" + std::string(job ? job : "")));
  }();
  return p;
}

void run_64(benchmark::State& state, unsigned jobs, cf::MpiSession* mpi) {
  const cf::StudySpec spec = cf::load_study_spec(spec_file());
  cf::StudyRunOptions o;
  o.out = spec_file().parent_path() / "out.h5";
  o.jobs = jobs;
  o.mpi = mpi;
  for (auto _ : state) {
    state.PauseTiming();
    if (mpi == nullptr || mpi->rank() == 0) fs::remove_all(cf::study_journal_dir(o.out));
    state.ResumeTiming();
    benchmark::DoNotOptimize(cf::run_study(spec, o).ran);
  }
  state.SetItemsProcessed(state.iterations() * 64);
}

}  // namespace

int main(int argc, char** argv) {
  if (cf::launched_by_mpirun()) {
    try {
      g_mpi = std::make_unique<cf::MpiSession>();
    } catch (const std::exception& e) {  // a build without MPI under mpirun
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
    if (g_mpi->rank() != 0 && std::freopen("/dev/null", "w", stdout) == nullptr) return 2;
    benchmark::RegisterBenchmark("BM_Study64EvCases_mpi_ranks1thread", [](benchmark::State& s) { run_64(s, 1, g_mpi.get()); })
        ->Iterations(5)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  } else {
    benchmark::RegisterBenchmark("BM_Study64EvCases_threads/2", [](benchmark::State& s) { run_64(s, 2, nullptr); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (g_mpi) g_mpi->agree_to_end();
  g_mpi.reset();
  return 0;
}
