// DCM reader: parses DCM files (KONSERVIERUNG_FORMAT 2.0, and files without the
// header line) as calibration tools write them, not only calforge's own layout:
//   - comment lines (first non-blank character '*', '!' or '.'), blank lines,
//     any indentation, any number of values per ST/X / WERT line;
//   - FUNKTIONEN (FKT lines), VARIANTENKODIERUNG and MODULKOPF are read past;
//   - FESTWERT, FESTWERTEBLOCK, KENNLINIE / FESTKENNLINIE / GRUPPENKENNLINIE,
//     KENNFELD / FESTKENNFELD / GRUPPENKENNFELD, STUETZSTELLENVERTEILUNG and
//     TEXTSTRING blocks with LANGNAME, DISPLAYNAME, FUNKTION, VAR, EINHEIT_X/Y/W,
//     ST/X, ST/Y, WERT and TEXT lines.
// Every count is checked (ST/X against nx, ST/Y against ny, each WERT row
// against nx) and every number must be finite. The first problem throws a
// UserError whose `where` is "file:line:col".
//
// Depends on nothing but the standard library and core/error: the libFuzzer
// harness (tests/fuzz) compiles it alone.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cf {

struct DcmParameter {
  std::string keyword;  // as in the file: "KENNFELD", "FESTKENNLINIE", ...
  std::string name;
  long line = 0;  // of the keyword line (1-based)
  std::string langname, displayname;
  std::vector<std::string> functions;  // FUNKTION names
  std::string unit_x, unit_y, unit_w;  // EINHEIT_X/Y/W ("" when absent)
  std::vector<double> x;               // ST/X breakpoints (curves, maps, axis distributions)
  std::vector<double> y;               // ST/Y breakpoints (maps)
  // WERT values, Y outer and X fastest: value(iy, ix) = values[iy * x.size() + ix]
  // (TableSet order with Y = the table's first axis). One value for FESTWERT.
  // FESTWERTEBLOCK n @ m: m rows of n.
  std::vector<double> values;
  std::string text;  // TEXT of a TEXTSTRING or a text FESTWERT

  // Number of axes as in a TableSet: 0 scalar / block, 1 curve, 2 map.
  int rank() const;
};

struct DcmFile {
  std::string format_version;           // "2.0"; empty when the file has no KONSERVIERUNG_FORMAT line
  std::vector<std::string> functions;   // FKT names of the FUNKTIONEN block
  std::vector<DcmParameter> parameters; // in file order, names unique

  const DcmParameter* find(std::string_view name) const;
};

// `source` names the text in error messages (usually the file name).
DcmFile parse_dcm(std::string_view text, const std::string& source);
// Reads and parses a file; a missing or unreadable file is a UserError too.
DcmFile read_dcm(const std::filesystem::path& file);

}  // namespace cf
