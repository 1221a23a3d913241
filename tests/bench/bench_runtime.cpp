// calforge-rt and the C99 runtime (issue 7 targets, Release build):
//   - the simulation core (rt_simulate) on FTP-75 at dt = 0.01 s
//     (187,400 steps): <= 5 ms of compute per run; the file load (rt_load of
//     the .h5, rt_cycle_load of the CSV) is measured separately;
//   - runtime lookup (cf_table2_lookup on the bound 21 x 171 regen table) in
//     the simulators' double build of the runtime (cf_real.h), the lookup
//     calforge-rt's run makes; the ECU's float build, against the target
//     >= 100 M lookups/s, is ecu/bench_runtime_ecu.cpp.
//   - scooter mode: 300 x ECE-15 on 5 % at dt = 1 s (58,500 steps; SPEC B.4
//     experiment 2) through the tuned fuzzy map, the demand profile and the
//     run measured apart (bench_ems.cpp has the C++ simulator on the same run).
// The table files are written once, outside the timing, by the production
// path (build_regen + write_table_outputs, method grid: the values do not
// change the cost of a lookup; the scooter's from the shipped tuned FLL).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "cf_table.h"
#include "lookup_bench.hpp"
#include "ems/fuzzy_io.hpp"
#include "ems/scooter_plant_tables.hpp"
#include "pipeline/regen_build.hpp"
#include "pipeline/table_outputs.hpp"
#include "rt_cycle.h"
#include "rt_load.h"
#include "rt_scooter.h"
#include "rt_sim.h"

namespace {

namespace fs = std::filesystem;

// Removes a folder when the program ends (the setups' table files).
struct RemoveAtExit {
  fs::path dir;
  ~RemoveAtExit() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

struct Setup {
  fs::path dir, h5;
  std::string cycle_csv;
  rt_loaded model{};
  rt_cycle cycle{};
  std::vector<rt_stop> stops;
};

Setup& setup() {
  static Setup s = [] {
    Setup x;
    x.dir = fs::temp_directory_path() / ("calforge-bench-rt-" + std::to_string(::getpid()));
    cf::RegenBuildOptions o;
    o.method = "grid";
    const cf::RegenBuild b = cf::build_regen(std::string(CF_SOURCE_DIR) + "/calib/ev_thesis.toml", o);
    x.h5 = cf::write_table_outputs(x.dir, b.tables, "", b.plant).h5;
    x.cycle_csv = std::string(CF_SOURCE_DIR) + "/calib/cycles/ftp75.csv";
    char err[1024];
    if (rt_load(x.h5.c_str(), nullptr, &x.model, err, sizeof err) != 0) throw std::runtime_error(err);
    if (rt_cycle_load(x.cycle_csv.c_str(), &x.cycle, err, sizeof err) != 0) throw std::runtime_error(err);
    x.stops.resize(rt_find_stops(&x.cycle, nullptr, 0) + 1);
    return x;
  }();
  static const RemoveAtExit cleanup{s.dir};
  return s;
}

void run(benchmark::State& state, cf_braking_t braking) {
  Setup& s = setup();
  rt_result r{};
  for (auto _ : state) {
    if (rt_simulate(&s.model.model, &s.cycle, braking, 0.01, s.model.model.plant.initial_soc, s.stops.data(),
                    s.stops.size(), &r) != CF_OK)
      state.SkipWithError("rt_simulate failed");
    benchmark::DoNotOptimize(r.ledger.e_reg_J);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(r.steps));
}

void BM_RtSimulateFtp75Active(benchmark::State& state) { run(state, CF_BRAKING_ACTIVE); }
BENCHMARK(BM_RtSimulateFtp75Active)->Unit(benchmark::kMillisecond);

void BM_RtSimulateFtp75Passive(benchmark::State& state) { run(state, CF_BRAKING_PASSIVE); }
BENCHMARK(BM_RtSimulateFtp75Passive)->Unit(benchmark::kMillisecond);

// The file load a calforge-rt run starts with, excluded from the 5 ms above.
void BM_RtLoadTableFile(benchmark::State& state) {
  Setup& s = setup();
  char err[1024];
  for (auto _ : state) {
    rt_loaded m;
    if (rt_load(s.h5.c_str(), nullptr, &m, err, sizeof err) != 0) state.SkipWithError(err);
    benchmark::DoNotOptimize(m.model.plant.mass_kg);
    rt_loaded_free(&m);
  }
}
BENCHMARK(BM_RtLoadTableFile)->Unit(benchmark::kMillisecond);

void BM_RtLoadCycleCsv(benchmark::State& state) {
  Setup& s = setup();
  char err[1024];
  for (auto _ : state) {
    rt_cycle c;
    if (rt_cycle_load(s.cycle_csv.c_str(), &c, err, sizeof err) != 0) state.SkipWithError(err);
    benchmark::DoNotOptimize(c.n);
    rt_cycle_free(&c);
  }
}
BENCHMARK(BM_RtLoadCycleCsv)->Unit(benchmark::kMillisecond);

// Random queries over (and a little beyond) the table (lookup_bench.hpp).
void BM_RuntimeLookupRegenTable(benchmark::State& state) { cf::bench::lookup_table2(state, setup().model.model.regen); }
BENCHMARK(BM_RuntimeLookupRegenTable);

// cf_table3 (issue 21): the regen table stacked over 3 battery temperatures.
void BM_RuntimeLookupRegenTable3(benchmark::State& state) { cf::bench::lookup_table3(state, setup().model.model.regen); }
BENCHMARK(BM_RuntimeLookupRegenTable3);

// ---- scooter mode ----------------------------------------------------------

struct ScooterSetup {
  fs::path dir;
  rt_loaded model{};
  rt_cycle cycle{};
};

ScooterSetup& scooter_setup() {
  static ScooterSetup s = [] {
    ScooterSetup x;
    x.dir = fs::temp_directory_path() / ("calforge-bench-rt-scooter-" + std::to_string(::getpid()));
    const cf::ScooterModel m = cf::load_scooter_config(std::string(CF_SOURCE_DIR) + "/calib/scooter_rex.toml");
    const cf::FuzzySystem tuned = cf::read_fll_file(std::string(CF_SOURCE_DIR) + "/tables/scooter_rex_fuzzy.fll");
    const auto h5 = cf::write_table_outputs(x.dir, cf::fuzzy_table_set(tuned, m.name + "_fuzzy", "bench", m.provenance),
                                            "", cf::scooter_plant_table_set(m)).h5;
    char err[1024];
    if (rt_load(h5.c_str(), nullptr, &x.model, err, sizeof err) != 0) throw std::runtime_error(err);
    const std::string csv = std::string(CF_SOURCE_DIR) + "/calib/cycles/ece15.csv";
    if (rt_cycle_load(csv.c_str(), &x.cycle, err, sizeof err) != 0) throw std::runtime_error(err);
    return x;
  }();
  static const RemoveAtExit cleanup{s.dir};
  return s;
}

void BM_RtScooterProfile300xEce15(benchmark::State& state) {
  ScooterSetup& s = scooter_setup();
  char err[1024];
  for (auto _ : state) {
    rt_scooter_profile p;
    if (rt_scooter_profile_build(&s.model.scooter, &s.cycle, 300, 5.0, 1.0, &p, err, sizeof err) != 0)
      state.SkipWithError(err);
    benchmark::DoNotOptimize(p.distance_m);
    rt_scooter_profile_free(&p);
  }
}
BENCHMARK(BM_RtScooterProfile300xEce15)->Unit(benchmark::kMillisecond);

void BM_RtScooterSimulate300xEce15(benchmark::State& state) {
  ScooterSetup& s = scooter_setup();
  char err[1024];
  rt_scooter_profile p;
  if (rt_scooter_profile_build(&s.model.scooter, &s.cycle, 300, 5.0, 1.0, &p, err, sizeof err) != 0) {
    state.SkipWithError(err);
    return;
  }
  rt_scooter_result r{};
  for (auto _ : state) {
    if (rt_scooter_simulate(&s.model.scooter, &p, 0.65, RT_MANAGER_FUZZY, &r) != CF_OK) state.SkipWithError("rt_scooter_simulate failed");
    benchmark::DoNotOptimize(r.fuel_g);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(p.n));
  rt_scooter_profile_free(&p);
}
BENCHMARK(BM_RtScooterSimulate300xEce15)->Unit(benchmark::kMillisecond);

}  // namespace
