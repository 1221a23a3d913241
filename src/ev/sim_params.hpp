// [simulation] in an EV config: the forward simulator's fixed step and the
// initial state of the runs.
#pragma once

#include "core/config.hpp"

namespace cf {

struct SimulationParams {
  double dt_s = 0.01;         // fixed step, s
  double initial_soc = 0.70;  // fraction; SPEC A.9.6: the thesis gives none, 70 %
};
const config::Schema<SimulationParams>& simulation_schema();

}  // namespace cf
