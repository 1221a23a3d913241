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

// Where the arrays live. Only `static_const` for now; a later option puts them
// as `const volatile` in a named linker section (calibration memory that a
// measurement tool can overwrite).
enum class CStorage { static_const };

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
