// Adding the tables of a plant list (plant/plant_ev_tables.h,
// plant/plant_scooter_tables.h) to a TableSet: name, unit and description
// come from the list's spec, the values from the caller. Used by the two
// plant writers (ev/plant_tables.cpp, ems/scooter_plant_tables.cpp).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/table_set.hpp"
#include "plant_tables.h"

namespace cf {

inline Table& add_plant_scalar(TableSet& set, const plant_table_spec* t, double value) {
  return set.add_scalar(t->name, t->unit, t->description, value);
}

inline TableAxis plant_axis(const plant_table_spec* t, std::vector<double> breakpoints) {
  return TableAxis{t->name, t->unit, t->description, std::move(breakpoints)};
}

inline Table& add_plant_table(TableSet& set, const plant_table_spec* t, std::vector<TableAxis> axes,
                              std::vector<double> values) {
  return set.add(t->name, t->unit, t->description, std::move(axes), std::move(values));
}

}  // namespace cf
