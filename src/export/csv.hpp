// CSV writer: a TableSet for people and spreadsheets (not read back by calforge;
// the HDF5 file is the machine-readable copy).
//
// Layout: a few '#' banner lines (set, description, generator, hashes), then one
// block per table, blocks separated by a blank line. Each block starts with a
// '#' line: name [unit]: description; axes. Then
//   2-D:    "<axis0>\<axis1>,<axis1 breakpoints...>", then one row per axis-0
//           breakpoint: "<breakpoint>,<values...>" (row i holds value(i, j))
//   1-D:    "<axis0>,<table>", then one "<breakpoint>,<value>" row per breakpoint
//   scalar: "<table>,<value>"
// Table attributes follow the '#' line as "# <key>: <value>" lines. Numbers are
// %.17g (read back as exactly the same double); lines end in "\n"; the same set
// always gives the same text.
#pragma once

#include <string>

#include "core/table_set.hpp"

namespace cf {

// Validates the set first (throws UserError if it is invalid).
std::string csv_text(const TableSet& set);

}  // namespace cf
