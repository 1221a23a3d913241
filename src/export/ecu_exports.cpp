#include "export/ecu_exports.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/a2l.hpp"
#include "export/c_runtime_files.hpp"
#include "export/cdfx_writer.hpp"
#include "export/csv.hpp"
#include "export/dcm_writer.hpp"

namespace cf {

const std::vector<std::string>& export_formats() {
  static const std::vector<std::string> f = {"c", "csv", "dcm", "a2l", "cdfx"};
  return f;
}

bool export_format_takes_several_sets(const std::string& format) { return format == "c" || format == "csv"; }

std::string export_text(const TableSet& set, const std::string& format, CStorage storage) {
  if (format == "c") {
    CHeaderOptions o;
    o.storage = storage;
    return c_header(set, o);
  }
  if (format == "csv") return csv_text(set);
  if (format == "dcm") return dcm_text(set);
  if (format == "a2l") return a2l_text(set);
  if (format == "cdfx") return cdfx_text(set);
  throw UserError("--format", "format = " + format + ": must be one of c, csv, dcm, a2l, cdfx");
}

ExportTables parse_export_tables(const std::string& name) {
  if (name == "ecu") return ExportTables::ecu;
  if (name == "computed") return ExportTables::computed;
  if (name == "all") return ExportTables::all;
  throw UserError("--tables", "tables = " + name + ": must be one of ecu, computed, all");
}

ExportTables default_export_tables(const std::string& format) {
  return format == "csv" ? ExportTables::computed : ExportTables::ecu;
}

TableSet export_selection(const TableSet& set, ExportTables which) {
  if (which == ExportTables::all) return set;
  TableSet out = which == ExportTables::ecu ? ecu_subset(set) : without_plant(set);
  if (out.tables.empty()) {
    throw UserError("--tables", which == ExportTables::ecu
                                    ? "table set " + set.name +
                                          " marks no table for the ECU (attribute ecu = yes): --tables computed "
                                          "or all exports its other tables"
                                    : "table set " + set.name + " holds only plant tables: --tables all exports them");
  }
  return out;
}

EcuExports ecu_exports(const TableSet& set) {
  const std::string& n = set.name;
  auto text = [&](const std::string& format, CStorage storage = CStorage::static_const) {
    return export_text(export_selection(set, default_export_tables(format)), format, storage);
  };
  EcuExports e;
  e.files = {
      {n + ".dcm", text("dcm")},
      {n + ".a2l", text("a2l")},
      {n + ".cdfx", text("cdfx")},
      {n + "_calib.h", text("c", CStorage::calib)},
      {n + ".csv", text("csv")},
  };
  // What the C headers include, so that the output folder compiles alone.
  for (const auto& f : c_runtime_files()) e.files.push_back(f);
  return e;
}

std::vector<std::filesystem::path> write_ecu_exports(const std::filesystem::path& dir, const EcuExports& exports) {
  ensure_writable_dir(dir);
  std::vector<std::filesystem::path> written;
  for (const auto& [name, text] : exports.files) {
    write_file_atomic(dir / name, text);
    written.push_back(dir / name);
  }
  return written;
}

}  // namespace cf
