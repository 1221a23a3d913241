// HDF5 files of table sets: the archival, machine-readable output.
//
// File layout (HDF5 1.8 format or later, readable by h5py, HDFView, MATLAB):
//   /<set>                         group, one per table set, in set order
//     attributes: description, tool, tool_version, git_commit, config_name,
//                 inputs_sha256, content_sha256 (TableSet::content_sha256()),
//                 "input_sha256:<file>" for each Provenance::inputs entry,
//                 "setting:<key>" for each Provenance::settings entry
//     /<set>/<table>               float64 dataset, one per table, in table order;
//                                  rank 0 (scalar), 1 (curve), 2 (map [n0][n1]) or
//                                  3 (3-D table [n0][n1][n2], e.g. the regen tables
//                                  over battery temperature x SOC x speed),
//                                  row-major, last axis fastest, as in TableSet
//       attributes: unit, description, "attr:<key>" for each Table::attributes
//       dimension d has the axis dataset of table axis d attached (H5DSattach_scale)
//     /<set>/<axis>                float64 1-D dataset, one per distinct axis name,
//                                  an HDF5 dimension scale named <axis>
//       attributes: unit, description (plus CLASS/NAME/REFERENCE_LIST of H5DS)
// Strings are fixed-length UTF-8. Every 1-D/2-D/3-D dataset is chunked (one chunk)
// with a Fletcher-32 checksum; a scalar is stored compact, i.e. inside its object
// header, which the v2 object header format checksums. Link creation order is
// tracked so sets and tables read back in the order they were written.
//
// Determinism: no object timestamps, fixed format bounds, a fixed write order:
// the same table sets give byte-identical files.
#pragma once

#include <filesystem>
#include <functional>
#include <vector>

#include "core/table_set.hpp"
#include "table_set.h"

namespace cf {

// Validates every set (and that set names are unique), then writes them to
// `file` atomically (temporary file beside it, renamed when complete). Nothing
// is written if a set is invalid. Throws UserError naming the file and what
// failed.
void write_h5(const std::filesystem::path& file, const std::vector<TableSet>& sets);
void write_h5(const std::filesystem::path& file, const TableSet& set);

struct ReadH5Options {
  // Accept a table set without a content_sha256 attribute (a foreign file, not
  // written by calforge): read_h5 then says so in one line on stderr
  // ("<file>: table set <set> has no content_sha256: read unchecked
  // (--allow-unhashed)"). Without it such a set is an error.
  bool allow_unhashed = false;
  // Called with each set as the C reader holds it (formats/table_set.h),
  // once the set has passed every check above: for a caller that checks it
  // further in C (calforge validate runs calforge-rt's loader on it) without
  // reading the file a second time.
  std::function<void(const cf_ts_set&)> on_set;
};

// Reads every table set of `file` (in the order written) and validates each.
// Throws UserError naming the file and the problem: missing file (or a symbolic
// link loop), not an HDF5 file or truncated, checksum mismatch (file
// corrupted), layout not as above, content hash missing (unless allowed) or
// not matching the tables.
std::vector<TableSet> read_h5(const std::filesystem::path& file, const ReadH5Options& options = {});
// As read_h5, but the file must hold exactly one table set.
TableSet read_h5_single(const std::filesystem::path& file, const ReadH5Options& options = {});

}  // namespace cf
