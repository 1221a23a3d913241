// CDFX writer: a TableSet as an ASAM CDF 2.0 calibration data file (XML,
// MSRSW root, DOCTYPE of CDF 2.0.0), the exchange format INCA, CANape and
// ATI Vision import next to DCM.
//
// Layout:
//   MSRSW (SHORT-NAME = set, CATEGORY CDF20)
//     SW-SYSTEMS/SW-SYSTEM/SW-INSTANCE-SPEC/SW-INSTANCE-TREE (CATEGORY NO_VCD)
//       SW-INSTANCE per table, in set order:
//         SHORT-NAME <sym> (ecu::symbol(), the C/A2L name), LONG-NAME,
//         CATEGORY VALUE | CURVE | MAP, SW-FEATURE-REF <set>,
//         SW-VALUE-CONT: UNIT-DISPLAY-NAME, SW-ARRAYSIZE (nx [ny]), SW-VALUES-PHYS
//           VALUE: one V
//           CURVE: one V per X breakpoint
//           MAP:   one VG per X breakpoint (the table's 2nd axis), each holding
//                  the ny values over Y (its 1st axis): VG j, V i = value(i, j)
//         SW-AXIS-CONTS: one SW-AXIS-CONT (CATEGORY STD_AXIS) per axis, X then
//           Y, with UNIT-DISPLAY-NAME, SW-ARRAYSIZE and SW-VALUES-PHYS (V each)
// Numbers are ecu::number() (read back exactly). A banner comment holds the
// generator and hashes; no timestamp, so the same set gives the same bytes.
#pragma once

#include <string>

#include "core/table_set.hpp"

namespace cf {

// Validates the set first (throws UserError if it is invalid).
std::string cdfx_text(const TableSet& set);

}  // namespace cf
