// Adding the tables of a plant list (plant/plant_ev_tables.h,
// plant/plant_scooter_tables.h) to a TableSet: name, unit and description
// come from the list's spec, the values from the caller. Used by the two
// plant writers (ev/plant_tables.cpp, ems/scooter_plant_tables.cpp).
#pragma once

#include <stdexcept>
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

// A curve or map of the list over `axes`, which must be the list's axes of
// it (plant_table_spec::axes, in order): a writer that puts a table over other
// axes is a programming error (std::logic_error), since calforge-rt reads it
// over the listed ones.
inline Table& add_plant_table(TableSet& set, const plant_table_spec* t, std::vector<TableAxis> axes,
                              std::vector<double> values) {
  const int rank = plant_table_rank(t);
  bool same = static_cast<int>(axes.size()) == rank;
  for (int d = 0; same && d < rank; ++d) same = axes[static_cast<std::size_t>(d)].name == t->axes[d];
  if (!same) throw std::logic_error(std::string("add_plant_table: ") + t->name + " is not over the axes its list gives");
  return set.add(t->name, t->unit, t->description, std::move(axes), std::move(values));
}

}  // namespace cf
