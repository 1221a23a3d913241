// What every ECU exporter (DCM, A2L, CDFX, the calibratable C header) agrees
// on, stated once: the symbol of a table, the orientation of a map, the text of
// a number, and the one-line form of free text.
//
// Orientation (DESIGN.md "Pitfalls"). A TableSet map has axes (a0, a1) and
// stores value(i0, i1) row-major with a1 fastest. Every ECU format names its
// axes X and Y; calforge maps them as
//   X = a1 (the second, fastest axis: the columns of the CSV and the C array)
//   Y = a0 (the first axis: the rows)
// so that "X varies fastest" (A2L ROW_DIR) is exactly the C array's memory
// order, and a DCM KENNFELD's WERT line for the Y breakpoint a0[i] is row i of
// the C array. A curve's only axis is X. Readers return values in the same
// order (Y outer, X fastest), i.e. TableSet order.
#pragma once

#include <string>
#include <string_view>

#include "core/table_set.hpp"

namespace cf::ecu {

// The symbol of a table in every ECU file and in the C header:
// "<set>_<table>" ("ev_thesis_regen_torque_opt_Nm").
std::string symbol(const TableSet& set, const Table& t);

// X and Y axes of a curve or map as above (Y only for maps).
const TableAxis& x_axis(const Table& t);
const TableAxis& y_axis(const Table& t);

// Shortest decimal text that reads back as exactly `v` (std::to_chars without
// a precision: "0.1", "255", "1e+20", "-3.0000000000000004"). `v` finite.
std::string number(double v);

// `text` on one line: line breaks become spaces, control characters are
// dropped, and every character in `drop` is replaced by `replacement` (e.g. a
// '"' inside a DCM string).
std::string one_line(std::string_view text, std::string_view drop = "", char replacement = '\'');

// `text` on one line and safe inside a C-style /* */ comment ("*/" and "/*"
// are split by a space).
std::string comment(std::string_view text);

// Generator line shared by the banners: "calforge 0.1.0".
std::string generator(const TableSet& set);

}  // namespace cf::ecu
