// A2L fragment (ASAM MCD-2 MC, ASAP2 1.6: its newest keyword is SYMBOL_LINK,
// new in 1.6; 1.7 tools read it too): the characteristics of a
// TableSet for a measurement and calibration tool, describing exactly the
// memory of the calibratable C header (c_header() with CStorage::calib) of the
// same set. It is meant to be /include'd inside the /begin MODULE of the ECU's
// A2L; it has no PROJECT, MODULE, MOD_PAR or MOD_COMMON of its own.
//
// Contents, in this order:
// Every name it puts in the MODULE starts with the set's name, so that the
// fragments of several sets share one MODULE (a repeated generated name is a
// UserError).
//   RECORD_LAYOUT <set>_RL_VALUE_F32 / _RL_CURVE_F32 / _RL_MAP_F32 (those used):
//     float32 IEEE; a curve is AXIS_PTS_X then FNC_VALUES, a map AXIS_PTS_X,
//     AXIS_PTS_Y, FNC_VALUES ROW_DIR (X fastest) -- the C record
//     { float x[NX]; float y[NY]; float v[NY*NX]; } with X = the table's second
//     axis and Y = its first (ecu_naming.hpp).
//   COMPU_METHOD <set>_CM_<k>_<unit>: IDENTICAL, one per distinct unit, with the unit
//     and a display format.
//   CHARACTERISTIC <sym> per table: VALUE, CURVE or MAP, the placeholder address
//     0x0 (see below), its record layout, LowerLimit/UpperLimit = the smallest
//     and largest value of the data (rounded outward to float), and for each
//     axis an AXIS_DESCR STD_AXIS with MaxAxisPoints = the axis size and the
//     axis's first and last breakpoint as limits; SYMBOL_LINK "<sym>" 0.
//   FUNCTION <set> with DEF_CHARACTERISTIC listing every characteristic.
//
// Addresses. calforge does not link the ECU program, so every ECU address is
// written as 0x0 with a comment, and SYMBOL_LINK names the C object (<sym> is
// the header's symbol, ecu::symbol()). After linking, `calforge a2l update`
// (export/a2l_update.hpp) or another ASAP2 address updater replaces each
// address with the symbol's address from the ELF symbol table.
#pragma once

#include <string>

#include "core/table_set.hpp"

namespace cf {

// Validates the set first; throws UserError if it is invalid or a value does
// not fit single precision.
std::string a2l_text(const TableSet& set);

}  // namespace cf
