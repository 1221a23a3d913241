// The scooter as tables: everything calforge-rt's scooter mode (src/rt/
// rt_scooter*.c) needs besides the fuzzy map. The plant set is written INTO
// the tuned system's table file (<name>_fuzzy.h5: the fuzzy tables, then
// these), so that one table file and a cycle are all a runtime run needs,
// and as its own C header <name>_fuzzy_plant.h. It is kept out of the fuzzy
// TableSet itself: the ECU exports hold the ECU's tables, not the test
// scooter.
//
// Every table is named plant_<what>_<unit> and marked plant = "yes"; a
// scalar is a table without axes. The numbers are those the C++ models use
// inside (models/scooter_*.hpp, models/genset.hpp: SI, the motor maps as
// scaled, the genset's effective maximum and its fuel curve over electrical
// power), so that the C plant reproduces `calforge ems simulate`.
//
// The names, units and shapes are the contract with src/rt/rt_h5_scooter.c:
// a change here needs the same change there (the cross-check test notices).
// The scooter set is told from the EV's by plant_scooter_mass_kg.
#pragma once

#include "core/table_set.hpp"
#include "ems/scooter_config.hpp"

namespace cf {

// The plant of `model`, a set named <model.name>_fuzzy_plant.
TableSet scooter_plant_table_set(const ScooterModel& model);

}  // namespace cf
