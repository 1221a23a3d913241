// CDFX reader (ASAM CDF 2.0 XML), parsed with libxml2: every SW-INSTANCE under
// the MSRSW root with numeric values (VALUE, CURVE, MAP; other categories are
// read with their values as found). Values come back in TableSet order (see
// ecu_naming.hpp). A MAP is read in the CDF 2.0 order: SW-AXIS-CONT 1 is X,
// 2 is Y, and SW-VALUES-PHYS holds one VG per Y breakpoint (its LABEL, when
// present, is that Y value) with the values over X, so that
// value(iy, ix) = values[iy * nx + ix]. Checks: well-formed XML (libxml2's
// message with its line), the MSRSW root, finite numbers, VG sizes equal, a
// MAP's VG count = its Y size and VG length = its X size, each VG LABEL equal
// to its Y breakpoint. The first problem throws a UserError naming
// "file:line".
// The parser never loads external DTDs or entities and never uses the network.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cf {

struct CdfxAxis {
  std::string category;  // "STD_AXIS", ...
  std::string unit;
  std::vector<double> values;
};

struct CdfxInstance {
  std::string name, long_name, category, unit;
  long line = 0;
  std::vector<double> values;  // Y outer, X fastest (maps); as listed otherwise
  std::vector<CdfxAxis> axes;  // X, then Y
};

struct CdfxFile {
  std::string name;  // SHORT-NAME of MSRSW
  std::vector<CdfxInstance> instances;
  const CdfxInstance* find(std::string_view short_name) const;
};

CdfxFile parse_cdfx(std::string_view text, const std::string& source);
CdfxFile read_cdfx(const std::filesystem::path& file);

}  // namespace cf
