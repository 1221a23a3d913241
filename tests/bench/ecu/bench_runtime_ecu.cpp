// The runtime's lookups as an ECU runs them (issue 7 target >= 100 M
// lookups/s for cf_table2, issue 21 >= 50 M/s for cf_table3): the runtime
// compiled as an ECU compiles it (cf_real = float, no CF_REAL_DOUBLE; the
// simulators link the double build, whose lookups bench_runtime measures),
// over the ECU's table as flashed, tables/ev_thesis.h (21 x 171).
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "cf_table.h"
#include "ev_thesis.h"
#include "lookup_bench.hpp"

static_assert(sizeof(cf_real) == sizeof(float), "the ECU build computes in float");

namespace {

const cf_table2& regen() {
  static const cf_table2 t = [] {
    cf_table2 x;
    if (cf_table2_bind(&x, ev_thesis_soc_pct, EV_THESIS_SOC_PCT_N, ev_thesis_motor_speed_rpm,
                       EV_THESIS_MOTOR_SPEED_RPM_N, ev_thesis_regen_torque_opt_Nm,
                       EV_THESIS_SOC_PCT_N * EV_THESIS_MOTOR_SPEED_RPM_N) != CF_OK)
      throw std::runtime_error("cf_table2_bind refused tables/ev_thesis.h");
    return x;
  }();
  return t;
}

// Random queries over (and a little beyond) the table (../lookup_bench.hpp).
void BM_EcuLookupRegenTable(benchmark::State& state) { cf::bench::lookup_table2(state, regen()); }
BENCHMARK(BM_EcuLookupRegenTable);

// cf_table3: the table stacked over 3 battery temperatures.
void BM_EcuLookupRegenTable3(benchmark::State& state) { cf::bench::lookup_table3(state, regen()); }
BENCHMARK(BM_EcuLookupRegenTable3);

}  // namespace
