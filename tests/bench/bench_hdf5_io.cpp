// Reading and writing calforge's table files (core/hdf5_io.hpp) as
// `validate`, `export` and `ev simulate --tables` read them: the EV table file
// of calib/ev_thesis.toml (every regen table and the plant tables, ~60
// datasets), written once outside the timing by the production path
// (build_regen, method grid: the values do not change the cost of a read).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/hdf5_io.hpp"
#include "pipeline/regen_build.hpp"
#include "pipeline/table_outputs.hpp"

namespace {

namespace fs = std::filesystem;

// The table file, in a folder of its own removed at exit.
struct EvTables {
  fs::path dir, h5;
  EvTables() : dir(fs::temp_directory_path() / ("calforge-bench-h5-" + std::to_string(::getpid()))) {
    cf::RegenBuildOptions o;
    o.method = "grid";
    const cf::RegenBuild b = cf::build_regen(std::string(CF_SOURCE_DIR) + "/calib/ev_thesis.toml", o);
    h5 = cf::write_table_outputs(dir, b.tables, "", b.plant).h5;
  }
  ~EvTables() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const fs::path& ev_tables() {
  static const EvTables t;
  return t.h5;
}

void BM_ReadH5EvTables(benchmark::State& state) {
  for (auto _ : state) {
    const std::vector<cf::TableSet> sets = cf::read_h5(ev_tables());
    benchmark::DoNotOptimize(sets.front().tables.size());
  }
}
BENCHMARK(BM_ReadH5EvTables)->Unit(benchmark::kMillisecond);

void BM_WriteH5EvTables(benchmark::State& state) {
  const std::vector<cf::TableSet> sets = cf::read_h5(ev_tables());
  const fs::path out = ev_tables().parent_path() / "written.h5";
  for (auto _ : state) cf::write_h5(out, sets);
}
BENCHMARK(BM_WriteH5EvTables)->Unit(benchmark::kMillisecond);

}  // namespace
