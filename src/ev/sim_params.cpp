#include "ev/sim_params.hpp"

namespace cf {

const config::Schema<SimulationParams>& simulation_schema() {
  static const config::Schema<SimulationParams> s = [] {
    config::Schema<SimulationParams> d;
    d.real("dt_s", &SimulationParams::dt_s,
           {.default_value = 0.01, .min = 1e-4, .max = 1.0, .doc = "fixed simulation step, s"})
        .real("initial_soc_pct", &SimulationParams::initial_soc,
              {.scale = config::kPctToFraction, .default_value = 70.0, .min = 0.0, .max = 100.0,
               .doc = "battery SOC at the start of every run, %"});
    return d;
  }();
  return s;
}

}  // namespace cf
