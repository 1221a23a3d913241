// calforge export --in FILE.h5 --format c|csv --out FILE [--set NAME]
//
// Converts the table sets of an HDF5 file (written by calforge) into another
// format. Every set of the file goes into the one output file, in file order
// (a C header gets one include-guarded section per set); --set picks one.
// The output is written atomically: on any error no output file appears and an
// existing one is left as it was.
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/hdf5_io.hpp"
#include "export/c_header.hpp"
#include "export/csv.hpp"

namespace cf::cli {

namespace {

struct ExportOptions {
  std::string in;
  std::string format;
  std::string out;
  std::string set;
};

void run_export(const ExportOptions& o) {
  std::vector<TableSet> sets = read_h5(o.in);
  if (!o.set.empty()) {
    std::vector<TableSet> picked;
    std::string names;
    for (auto& s : sets) {
      names += (names.empty() ? "" : ", ") + s.name;
      if (s.name == o.set) picked.push_back(std::move(s));
    }
    if (picked.empty()) throw UserError("--set", "no table set " + o.set + " in " + o.in + " (it has: " + names + ")");
    sets = std::move(picked);
  }
  std::string text;
  for (const TableSet& s : sets) {
    if (!text.empty()) text += "\n";
    if (o.format == "c") text += c_header(s);
    else if (o.format == "csv") text += csv_text(s);
    else throw UserError("--format", "unknown format " + o.format);  // CLI11 checks this first
  }
  write_file_atomic(o.out, text);
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto opts = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Write the tables of a calforge HDF5 file in another format");
  cmd->add_option("--in", opts->in, "HDF5 file written by calforge")->required();
  cmd->add_option("--format", opts->format, "Output format: c (C99 header), csv")
      ->required()
      ->check(CLI::IsMember({"c", "csv"}));
  cmd->add_option("--out", opts->out, "Output file (written atomically)")->required();
  cmd->add_option("--set", opts->set, "Export only this table set (default: every set in the file)");
  cmd->callback([opts] { run_export(*opts); });
}

}  // namespace cf::cli
