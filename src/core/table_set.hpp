// TableSet: the one source of truth for every table calforge emits. Every
// writer (HDF5, C header, CSV, and later DCM/A2L/CDFX/FLL) reads a TableSet;
// nothing is emitted from anywhere else.
//
// Layout convention (documented in every output): a table with axes
// (a0, a1, ...) stores its values row-major, the LAST axis varying fastest:
//   value(i0, i1) = values[i0 * a1.size() + i1],
//   value(i0, i1, i2) = values[(i0 * a1.size() + i1) * a2.size() + i2].
// Axes are shared by name within a set: two tables naming the same axis must
// give it the same unit and breakpoints (ECU practice: one axis, many maps).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cf {

struct TableAxis {
  std::string name;  // identifier, snake_case with unit last: "soc_pct", "motor_speed_rpm"
  std::string unit;  // "%", "rpm", "N*m", ... ("-" for dimensionless)
  std::string description;
  std::vector<double> breakpoints;  // strictly increasing, finite
};

struct Table {
  std::string name;  // C identifier, snake_case with unit last: "regen_torque_opt_Nm"
  std::string unit;
  std::string description;
  std::vector<TableAxis> axes;  // 0 axes: a scalar; 1: a curve; 2: a map; 3: a 3-D table
  std::vector<double> values;   // row-major, last axis fastest; finite
  // Free-form extra metadata (e.g. "sign_convention" = "magnitude, >= 0",
  // "codes" = "0 interior, 1 torque limit, ..."). Sorted, so output is stable.
  std::map<std::string, std::string> attributes;

  std::size_t size() const;  // product of axis sizes (1 for a scalar)
  double at(std::size_t i0) const { return values.at(i0); }
  double at(std::size_t i0, std::size_t i1) const { return values.at(i0 * axes.at(1).breakpoints.size() + i1); }
  double at(std::size_t i0, std::size_t i1, std::size_t i2) const {
    return values.at((i0 * axes.at(1).breakpoints.size() + i1) * axes.at(2).breakpoints.size() + i2);
  }
};

// Where a table set came from. Never a timestamp, never an absolute path:
// the same inputs give byte-identical files on any machine.
struct Provenance {
  std::string tool = "calforge";
  std::string tool_version;  // cf::kVersion
  std::string git_commit;    // cf::kGitCommit; empty when unknown
  std::string config_name;   // file name of the config (no folder)
  // SHA-256 over the config file and every file it names, in a fixed order
  // (see config hashing in core/config_hash.hpp).
  std::string inputs_sha256;
  // Each input: file name relative to the config's folder -> its SHA-256.
  std::map<std::string, std::string> inputs;
  // How the tables were computed: method and its settings
  // ("regen.method" = "smooth", "regen.smooth.lambda_W_per_Nm2" = "10", ...).
  std::map<std::string, std::string> settings;
};

struct TableSet {
  std::string name;  // C identifier; the HDF5 group name and C prefix ("ev_thesis")
  std::string description;
  Provenance provenance;
  std::vector<Table> tables;

  // Checks names are C identifiers and unique, axes strictly increasing and
  // finite, values finite with size == product of axis sizes, shared axes
  // consistent. Throws UserError listing every problem (where = "table set
  // <name>: table <t>").
  void validate() const;

  // Appends a table (a scalar: no axes, one value) and returns it, e.g. to
  // set attributes. Checked by validate(), not here.
  Table& add(std::string table_name, std::string unit, std::string table_description, std::vector<TableAxis> axes,
             std::vector<double> values);
  Table& add_scalar(std::string table_name, std::string unit, std::string table_description, double value) {
    return add(std::move(table_name), std::move(unit), std::move(table_description), {}, {value});
  }

  const Table& table(const std::string& name) const;  // throws std::out_of_range
  Table* find(const std::string& name);
  const Table* find(const std::string& name) const;

  // SHA-256 over names, units, axes and values in a canonical text form
  // (%.17g); identical sets give identical hashes. Goes in every output banner.
  std::string content_sha256() const;
};

// Which tables of a set go where. A table's attribute ecu = "yes" marks it for
// the ECU (the set's C header, DCM, A2L, CDFX); plant = "yes" marks the
// runtime simulator's plant, which travels in the table file beside the
// calibration (ev/plant_tables.hpp) but is no calibration. Both keep the set's
// name, description and provenance.
void mark_ecu(Table& t);                      // sets ecu = "yes"
void mark_plant(TableSet& set);               // sets plant = "yes" on every table
TableSet ecu_subset(const TableSet& set);     // the tables marked ecu
TableSet without_plant(const TableSet& set);  // every table not marked plant
// `set` with the tables of `plant` appended (the content of <name>.h5).
TableSet with_plant(const TableSet& set, const TableSet& plant);

}  // namespace cf
