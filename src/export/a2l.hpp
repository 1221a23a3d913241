// A2L fragment (ASAM MCD-2 MC, ASAP2 1.6/1.7): the characteristics of a
// TableSet for a measurement and calibration tool, describing exactly the
// memory of the calibratable C header (c_header() with CStorage::calib) of the
// same set. It is meant to be /include'd inside the /begin MODULE of the ECU's
// A2L; it has no PROJECT, MODULE, MOD_PAR or MOD_COMMON of its own.
//
// Contents, in this order:
//   RECORD_LAYOUT CF_VALUE_F32 / CF_CURVE_F32 / CF_MAP_F32 (only those used):
//     float32 IEEE; a curve is AXIS_PTS_X then FNC_VALUES, a map AXIS_PTS_X,
//     AXIS_PTS_Y, FNC_VALUES ROW_DIR (X fastest) -- the C record
//     { float x[NX]; float y[NY]; float v[NY*NX]; } with X = the table's second
//     axis and Y = its first (ecu_naming.hpp).
//   COMPU_METHOD CM_<set>_<k>: IDENTICAL, one per distinct unit, with the unit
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
// the header's symbol, ecu::symbol()). After linking, an address-update tool
// replaces each address with the symbol's address from the linker map or the
// ELF/DWARF symbol table (e.g. the ASAP2 updaters of INCA, CANape or Vector's
// ASAP2 Updater, or a script over `nm`/`readelf -s`); see docs/design.md.
#pragma once

#include <string>

#include "core/table_set.hpp"

namespace cf {

// Validates the set first; throws UserError if it is invalid or a value does
// not fit single precision.
std::string a2l_text(const TableSet& set);

}  // namespace cf
