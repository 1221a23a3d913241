// calforge export --in FILE.h5 --format c|csv|dcm|a2l|cdfx --out FILE
//                 [--set NAME] [--tables ecu|computed|all] [--storage static|calib]
//
// Converts the table sets of an HDF5 file (written by calforge) into another
// format. For c and csv every set of the file goes into the one output file,
// in file order (a C header gets one include-guarded section per set); DCM,
// A2L and CDFX files hold one set, so a file with several needs --set.
// --tables picks the tables of each set (export/ecu_exports.hpp); the
// default is what calforge run writes in that format (the ECU's tables; for
// csv every table but the runtime plant), so that exporting a shipped <set>.h5
// gives the shipped <set>.dcm, .a2l, .cdfx, .h, _calib.h and .csv.
// --storage calib (c only) writes the calibratable header: const volatile
// records in a named linker section, the memory the A2L fragment describes.
// A C export also writes, beside the header, the runtime files it includes
// (cf_lut.h, cf_lut.c: export/c_runtime_files.hpp), so that the output folder
// compiles with only itself on the include path.
// The input is fully checked first (read_h5: datasets, dims, checksums, NaN,
// increasing axes, content hash); the output is written atomically: on any
// error no output file appears and an existing one is left as it was.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/hdf5_io.hpp"
#include "export/c_runtime_files.hpp"
#include "export/ecu_exports.hpp"

namespace cf::cli {

namespace {

struct ExportOptions {
  std::string in;
  std::string format;
  std::string out;
  std::string set;
  std::string tables;  // empty: default_export_tables(format)
  std::string storage = "static";
  bool allow_unhashed = false;  // accept a foreign file without content_sha256
};

void run_export(const ExportOptions& o) {
  // Checked here rather than by CLI11 so that a bad value is one "error:" line like every other user error.
  const auto& formats = export_formats();
  if (std::find(formats.begin(), formats.end(), o.format) == formats.end()) {
    throw UserError("--format", "format = " + o.format + ": must be one of c, csv, dcm, a2l, cdfx");
  }
  if (o.storage != "static" && o.storage != "calib") {
    throw UserError("--storage", "storage = " + o.storage + ": must be static or calib");
  }
  if (o.storage != "static" && o.format != "c") {
    throw UserError("--storage", "storage = " + o.storage + ": applies to --format c only");
  }
  const ExportTables which = o.tables.empty() ? default_export_tables(o.format) : parse_export_tables(o.tables);
  std::vector<TableSet> sets = read_h5(o.in, {o.allow_unhashed});
  std::string names;
  for (const auto& s : sets) names += (names.empty() ? "" : ", ") + s.name;
  if (!o.set.empty()) {
    std::vector<TableSet> picked;
    for (auto& s : sets) {
      if (s.name == o.set) picked.push_back(std::move(s));
    }
    if (picked.empty()) throw UserError("--set", "no table set " + o.set + " in " + o.in + " (it has: " + names + ")");
    sets = std::move(picked);
  }
  if (sets.size() > 1 && !export_format_takes_several_sets(o.format)) {
    throw UserError("--set", o.in + " holds " + std::to_string(sets.size()) + " table sets (" + names +
                                 "); a " + o.format + " file holds one: pick it with --set");
  }
  const CStorage storage = o.storage == "calib" ? CStorage::calib : CStorage::static_const;
  std::string text;
  for (const TableSet& s : sets) {
    if (!text.empty()) text += "\n";
    text += export_text(export_selection(s, which), o.format, storage);
  }
  write_file_atomic(o.out, text);
  if (o.format == "c") {
    const std::filesystem::path dir = std::filesystem::path(o.out).parent_path();
    write_c_runtime_files(dir.empty() ? std::filesystem::path(".") : dir);
  }
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto opts = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Write the tables of a calforge HDF5 file in another format");
  cmd->add_option("--in", opts->in, "HDF5 file written by calforge")->required();
  cmd->add_option("--format", opts->format,
                  "Output format: c (C99 header), csv, dcm (DCM 2.0), a2l (A2L fragment), cdfx (ASAM CDF 2.0)")
      ->required();
  cmd->add_option("--out", opts->out, "Output file (written atomically)")->required();
  cmd->add_flag("--allow-unhashed", opts->allow_unhashed,
                "Accept a table set without its content_sha256 (a foreign file), saying so");
  cmd->add_option("--set", opts->set, "Export only this table set (default: every set in the file)");
  cmd->add_option("--tables", opts->tables,
                  "Tables of each set: ecu (marked for the ECU), computed (all but the calforge-rt plant) or all "
                  "(default: as calforge run writes the format: computed for csv, ecu otherwise)");
  cmd->add_option("--storage", opts->storage,
                  "C header storage: static (static const arrays, default) or calib (const volatile records in "
                  "the CF_CALIB_SECTION linker section, as the A2L describes)");
  cmd->callback([opts] { run_export(*opts); });
}

}  // namespace cf::cli
