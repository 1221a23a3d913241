// One entry point for every text export of a TableSet: the format names of
// `calforge export --format`, and the files the main job writes per set.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/table_set.hpp"
#include "export/c_header.hpp"

namespace cf {

// "c", "csv", "dcm", "a2l", "cdfx".
const std::vector<std::string>& export_formats();
// Whether several sets may be concatenated into one file of this format (C
// headers and CSV: yes; DCM, A2L fragments and CDFX have one header/namespace
// per file: no).
bool export_format_takes_several_sets(const std::string& format);

// The text of `set` in `format` (`storage` applies to "c" only). Throws
// UserError for an unknown format or an invalid set.
std::string export_text(const TableSet& set, const std::string& format, CStorage storage = CStorage::static_const);

// The ECU exports the main job writes beside <set>.h5 and <set>.h:
//   <set>.dcm, <set>.a2l, <set>.cdfx and <set>_calib.h (CStorage::calib, the
//   memory the A2L describes) of `ecu_set` -- the tables that go into the ECU,
//   the same ones as <set>.h -- and <set>.csv of `full_set`, every table, for
//   people and spreadsheets.
// ecu_exports() generates them all in memory (and throws before anything is
// written if one cannot be made); write_ecu_exports() writes each atomically.
struct EcuExports {
  std::vector<std::pair<std::string, std::string>> files;  // file name, text
};
EcuExports ecu_exports(const TableSet& ecu_set, const TableSet& full_set);
std::vector<std::filesystem::path> write_ecu_exports(const std::filesystem::path& dir, const EcuExports& exports);

}  // namespace cf
