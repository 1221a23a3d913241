#include "export/ecu_exports.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

#include <algorithm>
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

namespace {

// "T0C", "T41C", "Tm10C", "T2p5C": a breakpoint as a C identifier part.
std::string plane_tag(double t) {
  std::string n = num(t, 17);
  for (char& c : n) {
    if (c == '-') c = 'm';
    if (c == '.') c = 'p';
  }
  return "T" + n + "C";
}

}  // namespace

TableSet split_3d_planes(const TableSet& set) {
  bool any = false;
  for (const Table& t : set.tables) any = any || t.axes.size() == 3;
  if (!any) return set;
  TableSet out = set;
  out.tables.clear();
  std::vector<std::string> first_axes;
  for (const Table& t : set.tables) {
    if (t.axes.size() != 3) {
      out.tables.push_back(t);
      continue;
    }
    const TableAxis& a = t.axes[0];
    const std::size_t n = t.values.size() / a.breakpoints.size();
    for (std::size_t k = 0; k < a.breakpoints.size(); ++k) {
      Table p = t;
      p.name = t.name + "_" + plane_tag(a.breakpoints[k]);
      p.description = t.description + " (at " + a.name + " = " + num(a.breakpoints[k], 17) + " " + a.unit + ")";
      p.axes.erase(p.axes.begin());
      p.values.assign(t.values.begin() + static_cast<std::ptrdiff_t>(k * n),
                      t.values.begin() + static_cast<std::ptrdiff_t>((k + 1) * n));
      p.attributes["plane_axis"] = a.name;
      p.attributes["plane_value"] = num(a.breakpoints[k], 17);
      out.tables.push_back(std::move(p));
    }
    if (std::find(first_axes.begin(), first_axes.end(), a.name) == first_axes.end()) {
      first_axes.push_back(a.name);
      std::vector<double> idx;
      for (std::size_t k = 0; k < a.breakpoints.size(); ++k) idx.push_back(static_cast<double>(k));
      Table b;
      b.name = a.name + "_breakpoints";
      b.unit = a.unit;
      b.description = "the " + a.name + " breakpoints of the _T..C maps (" + a.description + ")";
      b.axes = {TableAxis{a.name + "_index", "-", "plane index 0 .. " + std::to_string(a.breakpoints.size() - 1), idx}};
      b.values = a.breakpoints;
      if (auto e = t.attributes.find("ecu"); e != t.attributes.end()) b.attributes["ecu"] = e->second;
      out.tables.push_back(std::move(b));
    }
  }
  return out;
}

std::string export_text(const TableSet& set, const std::string& format, CStorage storage) {
  if (format == "c") {
    CHeaderOptions o;
    o.storage = storage;
    return c_header(storage == CStorage::calib ? split_3d_planes(set) : set, o);
  }
  if (format == "csv") return csv_text(split_3d_planes(set));
  if (format == "dcm") return dcm_text(split_3d_planes(set));
  if (format == "a2l") return a2l_text(split_3d_planes(set));
  if (format == "cdfx") return cdfx_text(split_3d_planes(set));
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
