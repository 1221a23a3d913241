// The EV plant as tables: everything calforge-rt (src/rt/, the C runtime
// simulator) needs besides the ECU's regen table. The plant set is written
// INTO the regen table file (<name>.h5: the regen tables, then these), so
// that one table file and a cycle are all a runtime run needs, and as its own
// C header <name>_plant.h for the embedded build. It is kept out of the regen
// TableSet itself: the ECU exports (header, DCM, A2L, CDFX, CSV) hold the
// ECU's tables, not the test car.
//
// Every plant table is named plant_<what>_<unit> and marked with the
// attribute plant = "yes". Scalars are tables without axes; the motor and battery maps keep
// their own axes (plant_motor_speed_rad_s, ...), in the SI units the
// simulator uses inside, exactly the numbers of the C++ models
// (models/motor.hpp, models/battery.hpp), so that the C plant reproduces
// `calforge ev simulate`.
//
// The names, units and descriptions are declared once, in the list
// plant/plant_ev_tables.h, which calforge-rt's readers (rt/rt_h5.c,
// rt/rt_embedded.c) and problem checks (rt_model/rt_plant.c) expand too; the writer
// here keeps the order of the file and supplies the values.
#pragma once

#include "core/table_set.hpp"
#include "ev/ev_config.hpp"

namespace cf {

// The plant of `model`, a set named <model.name>_plant.
TableSet plant_table_set(const EvModel& model);

}  // namespace cf
