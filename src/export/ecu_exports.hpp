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

// Which tables of a set an export holds (`calforge export --tables`):
//   ecu       the tables marked for the ECU (ecu = "yes"): what calforge run
//             writes into <set>.h, .dcm, .a2l, .cdfx and _calib.h;
//   computed  every table but the runtime simulator's plant (plant = "yes"):
//             the ECU tables and their diagnostics, what <set>.csv holds;
//   all       every table of the file, the plant included.
enum class ExportTables { ecu, computed, all };
// "ecu", "computed", "all"; anything else throws UserError (where "--tables").
ExportTables parse_export_tables(const std::string& name);
// As calforge run writes the format: computed for csv, ecu for the others.
ExportTables default_export_tables(const std::string& format);
// The tables of `set` that `which` selects. Throws UserError (where
// "--tables") when that leaves none, naming the set and what else to ask for.
TableSet export_selection(const TableSet& set, ExportTables which);

// The form of `set` for the formats that have no 3-D table (DCM, CDFX, the
// A2L and the calibratable C header it describes, CSV; issue 21): every 3-D
// table becomes one 2-D table per breakpoint of its first axis, named
// <table>_T<t>C (t the breakpoint: "T0C", "T41C", "Tm10C" for -10, "T2p5C"
// for 2.5), with the plane's values and the breakpoint in its description
// and attributes (plane_axis, plane_value); each first axis is added as a
// 1-D table <axis>_breakpoints over an index axis, so the temperatures
// travel with the maps. A set without 3-D tables comes back unchanged.
TableSet split_3d_planes(const TableSet& set);

// The text of `set` in `format` (`storage` applies to "c" only; the static C
// header keeps 3-D tables as 3-D arrays with a trilinear lookup, the other
// formats and the calibratable header get split_3d_planes()). Throws
// UserError for an unknown format or an invalid set.
std::string export_text(const TableSet& set, const std::string& format, CStorage storage = CStorage::static_const);

// The ECU exports the main job writes beside <set>.h5 and <set>.h, each with
// its format's default_export_tables() selection of `set` (so they are what
// `calforge export` makes of <set>.h5): <set>.dcm, <set>.a2l, <set>.cdfx and
// <set>_calib.h (CStorage::calib, the memory the A2L describes) of the
// tables that go into the ECU, the same ones as <set>.h, and <set>.csv of
// every table but a calforge-rt plant, for people and spreadsheets; and the
// runtime files the C headers include (export/c_runtime_files.hpp: cf_lut.h,
// cf_lut.c), so that the folder compiles with only itself on the include path.
// ecu_exports() generates them all in memory (and throws before anything is
// written if one cannot be made); write_ecu_exports() writes each atomically.
struct EcuExports {
  std::vector<std::pair<std::string, std::string>> files;  // file name, text
};
EcuExports ecu_exports(const TableSet& set);
std::vector<std::filesystem::path> write_ecu_exports(const std::filesystem::path& dir, const EcuExports& exports);

}  // namespace cf
