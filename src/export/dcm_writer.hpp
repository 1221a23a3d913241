// DCM 2.0 writer (ETAS/ASAM "Datenkonservierungsformat", KONSERVIERUNG_FORMAT
// 2.0): the calibration values of a TableSet as INCA, CANape and ATI Vision
// import them onto an ECU's A2L characteristics of the same names.
//
// What is written, for each table of the set, in set order:
//   scalar  FESTWERT  <sym>          WERT v
//   curve   KENNLINIE <sym> <nx>     ST/X x..., WERT v...
//   map     KENNFELD  <sym> <nx> <ny>
//             ST/X x...              the X breakpoints (the table's 2nd axis)
//             ST/Y y_i               then for each Y breakpoint (1st axis) ...
//             WERT v(i, 0..nx-1)     ... the values over X: row i of the table
// each with LANGNAME (the description), FUNKTION (the set name, declared in a
// FUNKTIONEN block), EINHEIT_X/Y/W (units). <sym> is ecu::symbol() (the C
// header's name). ST/X and WERT lines wrap after 6 numbers, continuation lines
// repeat the keyword, as DCM tools write them. Numbers are the shortest text
// that reads back as exactly the same double (ecu::number()). A '*' banner
// holds the generator and the hashes, no timestamp: the same set gives the
// same bytes.
#pragma once

#include <string>

#include "core/table_set.hpp"

namespace cf {

// Validates the set first (throws UserError if it is invalid).
std::string dcm_text(const TableSet& set);

}  // namespace cf
