// C header writer: a TableSet as C99 arrays for ECU code, used with the
// calforge runtime (src/runtime/cf_lut.h). Compiles as C99 and C++ without
// warnings under -Wall -Wextra -pedantic, also when only some arrays are used.
//
// What is emitted, for set "ev" (identifiers lower-case as named, macros upper):
//   #define EV_<AXIS>_N <n>                     once per axis (axes are shared by name)
//   static const float ev_<axis>[EV_<AXIS>_N]    the breakpoints
//   static const float ev_<table>[N0 * N1]       values row-major, last axis fastest
//   static inline float ev_<table>_lookup(...)   cf_lut1 / cf_lut2, clamped at the ends
//   static const float ev_<scalar>               for tables without axes
// Values are single precision: each double is rounded to float and printed so
// that it reads back as exactly that float. The banner has the generator and
// the hashes but no timestamp and no git commit, so a committed header changes
// only when the tables (or their inputs) do.
#pragma once

#include <string>

#include "core/table_set.hpp"

namespace cf {

// Where the tables live.
//   static_const  (default) `static const` arrays, one per axis and table, as
//                 above: constants the compiler may fold, for code that is
//                 flashed and never calibrated.
//   calib         calibration memory a measurement tool (INCA, CANape) reads
//                 and overwrites at run time, laid out as the A2L fragment
//                 (export/a2l.hpp) describes it:
//                   struct <set>_<table>_rec { float x[NX]; float y[NY]; float v[NY * NX]; }
//                 for a map (X = the table's 2nd axis, Y = its 1st, v row-major
//                 as above, i.e. X fastest = A2L ROW_DIR), { x[NX]; v[NX]; } for a
//                 curve and a plain float for a scalar: each table carries its
//                 own axes (A2L STD_AXIS). The objects are `const volatile`
//                 (the program never writes them; every read goes to memory, so
//                 a calibration tool's change takes effect) with external
//                 linkage, declared `extern` everywhere and defined in the one
//                 translation unit that defines <SET>_CALIB_DEFINE before the
//                 include, each marked CF_CALIB_SECTION: by default
//                 __attribute__((section(".cf_calib"))) with GCC/Clang and
//                 nothing elsewhere; define CF_CALIB_SECTION before the include
//                 to place them in another section (or with another
//                 compiler's pragma/attribute).
enum class CStorage { static_const, calib };

struct CHeaderOptions {
  CStorage storage = CStorage::static_const;
  int numbers_per_line = 8;  // array initialisers wrap after this many numbers
};

// The header text. Validates the set first; throws UserError if it is invalid
// or does not fit single precision (a value outside the float range, axis
// breakpoints that become equal when rounded to float, clashing C names).
std::string c_header(const TableSet& set, const CHeaderOptions& options = {});

// A C float literal that reads back as exactly `v` ("255.0f", "1e+09f",
// "-0.5f", "0.100000001f"): %.9g plus ".0" where needed and the "f" suffix.
// `v` must be finite.
std::string c_float_literal(float v);

}  // namespace cf
