#include "core/hdf5_io.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/paths.hpp"
#include "table_set_h5.h"

namespace cf {
namespace fs = std::filesystem;

namespace {

constexpr const char* kInputPrefix = "input_sha256:";
constexpr const char* kSettingPrefix = "setting:";
constexpr const char* kAttrPrefix = "attr:";

// The serial HDF5 library is not thread-safe; calforge may build sets in threads.
std::mutex g_h5_mutex;

// Owns one hid_t and closes it with the matching H5?close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Hid() {
    if (id_ >= 0) closer_(id_);
  }
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, -1)), closer_(o.closer_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      if (id_ >= 0) closer_(id_);
      id_ = std::exchange(o.id_, -1);
      closer_ = o.closer_;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  operator hid_t() const { return id_; }  // NOLINT: handles are used like hid_t
  herr_t close() {
    herr_t r = id_ >= 0 ? closer_(id_) : 0;
    id_ = -1;
    return r;
  }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// calforge reports HDF5 failures itself (as UserError), so the library's
// automatic printing of its error stack is turned off, for good: restoring it
// would let HDF5 1.10 print a spurious "infinite loop closing library" at exit
// after a failed read of a corrupted object header.
void quiet_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// Error reporting for writing one file. fail() must run right after the
// failing call: any further HDF5 call (closing a handle, too) clears the error
// stack. The words are the reader's (formats/h5/table_set_h5.h cf_h5_failure).
class Ctx {
 public:
  explicit Ctx(const fs::path& file) : file_(file.generic_string()) {}

  [[noreturn]] void fail(const std::string& what) const {
    char msg[2048];
    cf_h5_failure(what.c_str(), "", 0, msg, sizeof msg);  // the reader's diagnosis, without file damage
    throw UserError(file_, msg);
  }

  template <class T>
  T check(T result, const std::string& what) const {
    if (result < 0) fail(what);
    return result;
  }
  Hid hold(hid_t id, Hid::Closer closer, const std::string& what) const { return Hid(check(id, what), closer); }

 private:
  std::string file_;
};

// ---- writing ---------------------------------------------------------------------

// The core driver's buffer, kept when the driver frees it at file close.
struct ImageCapture {
  void* live = nullptr;  // the driver's current buffer
  std::size_t size = 0;  // its size, bytes (a multiple of the growth step)
  std::string image;     // the buffer as it was at close
  bool captured = false, failed = false;
};

void* image_malloc(std::size_t size, H5FD_file_image_op_t, void* udata) {
  auto* c = static_cast<ImageCapture*>(udata);
  c->live = std::malloc(size);
  c->size = c->live ? size : 0;
  return c->live;
}
void* image_memcpy(void* dest, const void* src, std::size_t size, H5FD_file_image_op_t, void*) {
  return std::memcpy(dest, src, size);
}
void* image_realloc(void* ptr, std::size_t size, H5FD_file_image_op_t, void* udata) {
  auto* c = static_cast<ImageCapture*>(udata);
  void* p = std::realloc(ptr, size);
  if (p != nullptr) {
    c->live = p;
    c->size = size;
  }
  return p;
}
herr_t image_free(void* ptr, H5FD_file_image_op_t op, void* udata) {
  auto* c = static_cast<ImageCapture*>(udata);
  if (ptr != nullptr && ptr == c->live && op == H5FD_FILE_IMAGE_OP_FILE_CLOSE) {
    try {
      c->image.assign(static_cast<const char*>(ptr), c->size);
      c->captured = true;
    } catch (...) {
      c->failed = true;
    }
    c->live = nullptr;
  }
  std::free(ptr);
  return 0;
}
void* image_udata_copy(void* udata) { return udata; }  // one capture shared by the property list copies
herr_t image_udata_free(void*) { return 0; }

// The file's bytes: the buffer cut at the end-of-file address of the
// superblock (version 2, 8-byte addresses: the only layout write_h5 makes),
// which is where the default driver's file ends.
std::string file_image(std::string buffer, const fs::path& file) {
  constexpr std::size_t kEofAt = 28;  // signature 8, version, offset/length sizes, flags, base and extension addresses
  const bool ok = buffer.size() >= kEofAt + 8 && buffer.compare(0, 8, "\x89HDF\r\n\x1a\n") == 0 &&
                  buffer[8] == 2 && buffer[9] == 8;
  std::uint64_t eof = 0;
  for (int i = 7; ok && i >= 0; --i) eof = (eof << 8) | static_cast<unsigned char>(buffer[kEofAt + i]);
  if (!ok || eof > buffer.size()) {
    throw UserError(file.generic_string(), "cannot finish writing file (unexpected HDF5 superblock in memory)");
  }
  buffer.resize(static_cast<std::size_t>(eof));
  return buffer;
}

Hid string_type(const Ctx& c, std::size_t length) {
  Hid t = c.hold(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create string type");
  c.check(H5Tset_size(t, length + 1), "cannot create string type");
  c.check(H5Tset_strpad(t, H5T_STR_NULLTERM), "cannot create string type");
  c.check(H5Tset_cset(t, H5T_CSET_UTF8), "cannot create string type");
  return t;
}

void write_string_attr(const Ctx& c, hid_t obj, const std::string& object, const std::string& name,
                       const std::string& value) {
  const std::string what = "cannot write attribute " + name + " of " + object;
  Hid type = string_type(c, value.size());
  Hid space = c.hold(H5Screate(H5S_SCALAR), H5Sclose, what);
  Hid acpl = c.hold(H5Pcreate(H5P_ATTRIBUTE_CREATE), H5Pclose, what);
  c.check(H5Pset_char_encoding(acpl, H5T_CSET_UTF8), what);
  Hid attr = c.hold(H5Acreate2(obj, name.c_str(), type, space, acpl, H5P_DEFAULT), H5Aclose, what);
  c.check(H5Awrite(attr, type, value.c_str()), what);
}

void set_common_ocpl(const Ctx& c, hid_t ocpl, const std::string& what) {
  c.check(H5Pset_obj_track_times(ocpl, 0), what);  // no timestamps: deterministic files
}

// A float64 dataset of `dims` (empty: scalar) holding `values` row-major.
Hid write_dataset(const Ctx& c, hid_t group, const std::string& name, const std::string& object,
                  const std::vector<hsize_t>& dims, const std::vector<double>& values) {
  const std::string what = "cannot write dataset " + object;
  const int rank = static_cast<int>(dims.size());
  Hid space = c.hold(rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims.data(), nullptr),
                     H5Sclose, what);
  Hid dcpl = c.hold(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, what);
  set_common_ocpl(c, dcpl, what);
  if (rank == 0) {
    // Chunking (and so Fletcher-32) needs rank >= 1; compact data lives in the
    // object header, which has its own checksum.
    c.check(H5Pset_layout(dcpl, H5D_COMPACT), what);
  } else {
    c.check(H5Pset_chunk(dcpl, rank, dims.data()), what);  // one chunk: our tables are small
    c.check(H5Pset_fletcher32(dcpl), what);
  }
  Hid ds = c.hold(H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                  H5Dclose, what);
  c.check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), what);
  return ds;
}

void write_set(const Ctx& c, hid_t file, const TableSet& set) {
  const std::string what = "cannot create group " + set.name;
  Hid gcpl = c.hold(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, what);
  set_common_ocpl(c, gcpl, what);
  c.check(H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), what);
  Hid g = c.hold(H5Gcreate2(file, set.name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose, what);

  const Provenance& p = set.provenance;
  const std::string& obj = set.name;
  write_string_attr(c, g, obj, "description", set.description);
  write_string_attr(c, g, obj, "tool", p.tool);
  write_string_attr(c, g, obj, "tool_version", p.tool_version);
  write_string_attr(c, g, obj, "git_commit", p.git_commit);
  write_string_attr(c, g, obj, "config_name", p.config_name);
  write_string_attr(c, g, obj, "inputs_sha256", p.inputs_sha256);
  write_string_attr(c, g, obj, "content_sha256", set.content_sha256());
  for (const auto& [input, hash] : p.inputs) write_string_attr(c, g, obj, kInputPrefix + input, hash);
  for (const auto& [key, value] : p.settings) write_string_attr(c, g, obj, kSettingPrefix + key, value);

  std::map<std::string, Hid> axes;  // written once per name, shared by the tables
  for (const Table& t : set.tables) {
    for (const TableAxis& a : t.axes) {
      if (axes.count(a.name)) continue;
      const std::string aobj = set.name + "/" + a.name;
      Hid ds = write_dataset(c, g, a.name, aobj, {a.breakpoints.size()}, a.breakpoints);
      write_string_attr(c, ds, aobj, "unit", a.unit);
      write_string_attr(c, ds, aobj, "description", a.description);
      c.check(H5DSset_scale(ds, a.name.c_str()), "cannot make " + aobj + " a dimension scale");
      axes.emplace(a.name, std::move(ds));
    }
    const std::string tobj = set.name + "/" + t.name;
    std::vector<hsize_t> dims;
    for (const TableAxis& a : t.axes) dims.push_back(a.breakpoints.size());
    Hid ds = write_dataset(c, g, t.name, tobj, dims, t.values);
    write_string_attr(c, ds, tobj, "unit", t.unit);
    write_string_attr(c, ds, tobj, "description", t.description);
    for (const auto& [k, v] : t.attributes) write_string_attr(c, ds, tobj, kAttrPrefix + k, v);
    for (unsigned d = 0; d < t.axes.size(); ++d) {
      c.check(H5DSattach_scale(ds, axes.at(t.axes[d].name), d),
              "cannot attach axis " + t.axes[d].name + " to dimension " + std::to_string(d) +
                  " of " + tobj);
    }
  }
}

// ---- reading: formats/h5/table_set_h5.h reads the file (for calforge-rt too) --

std::string text(const char* s) { return s != nullptr ? s : ""; }

TableAxis to_axis(const cf_ts_axis& a) {
  TableAxis t;
  t.name = a.name;
  t.unit = a.unit;
  t.description = a.description;
  t.breakpoints.assign(a.values, a.values + a.n);
  return t;
}

Table to_table(const cf_ts_table& r) {
  Table t;
  t.name = r.name;
  t.unit = r.unit;
  t.description = r.description;
  for (int d = 0; d < r.rank; ++d) t.axes.push_back(to_axis(r.axes[d]));
  t.values.assign(r.values, r.values + r.nvalues);
  for (std::size_t k = 0; k < r.nattrs; ++k) t.attributes[r.attrs[k].key] = r.attrs[k].value;
  return t;
}

TableSet to_table_set(const cf_ts_set& r) {
  TableSet set;
  set.name = r.name;
  auto attr = [&](const char* key) { return text(cf_ts_attr_get(r.attrs, r.nattrs, key)); };
  set.description = attr("description");
  Provenance& p = set.provenance;
  p.tool = attr("tool");
  p.tool_version = attr("tool_version");
  p.git_commit = attr("git_commit");
  p.config_name = attr("config_name");
  p.inputs_sha256 = attr("inputs_sha256");
  for (std::size_t k = 0; k < r.nattrs; ++k) {
    const std::string key = r.attrs[k].key;
    if (key.rfind(kInputPrefix, 0) == 0) p.inputs[key.substr(std::strlen(kInputPrefix))] = r.attrs[k].value;
    if (key.rfind(kSettingPrefix, 0) == 0) p.settings[key.substr(std::strlen(kSettingPrefix))] = r.attrs[k].value;
  }
  for (std::size_t i = 0; i < r.ntables; ++i) set.tables.push_back(to_table(r.tables[i]));
  return set;
}

// The file as read by the C reader, freed on every path.
struct ReadFile {
  cf_ts_file f{};
  ~ReadFile() { cf_ts_file_free(&f); }
};

}  // namespace

void write_h5(const fs::path& file, const std::vector<TableSet>& sets) {
  Problems problems;
  std::map<std::string, std::size_t> seen;
  if (sets.empty()) problems.add(file.generic_string(), "no table sets to write");
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (auto [it, fresh] = seen.emplace(sets[i].name, i); !fresh) {
      problems.add(file.generic_string(), "two table sets named " + sets[i].name + " (#" +
                                              std::to_string(it->second) + " and #" + std::to_string(i) + ")");
    }
    try {
      sets[i].validate();
    } catch (const UserError& e) {
      for (const auto& p : e.problems()) problems.add(p);
    }
  }
  problems.throw_if_any();

  // The file is built in memory (HDF5's core driver, no backing store) and
  // written by write_file_atomic: HDF5 never writes to the disk, so a full
  // disk or a failing write is an ordinary write error (errno named) and
  // leaves no half-closed file inside the library for its shutdown at exit
  // to crash on. The image is taken when the file is closed (the driver frees
  // its buffer through our callbacks), so it holds exactly the bytes the
  // default driver would have written to disk.
  ImageCapture capture;
  {
    std::lock_guard lock(g_h5_mutex);
    quiet_errors();
    const Ctx c(file);
    const std::string what = "cannot create file";
    Hid fcpl = c.hold(H5Pcreate(H5P_FILE_CREATE), H5Pclose, what);
    set_common_ocpl(c, fcpl, what);  // the root group is created with the FCPL
    c.check(H5Pset_link_creation_order(fcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), what);
    Hid fapl = c.hold(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, what);
    // HDF5 1.8 file format: readable by every current tool, and a fixed format.
    c.check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18), what);
    c.check(H5Pset_fapl_core(fapl, std::size_t{1} << 20, 0), what);  // grows by 1 MiB, never on disk
    H5FD_file_image_callbacks_t cb = {image_malloc, image_memcpy, image_realloc, image_free,
                                      image_udata_copy, image_udata_free, &capture};
    c.check(H5Pset_file_image_callbacks(fapl, &cb), what);
    Hid f = c.hold(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose, what);
    for (const TableSet& s : sets) write_set(c, f, s);
    c.check(f.close(), "cannot finish writing file");
  }
  if (capture.failed || !capture.captured) throw UserError(file.generic_string(), "cannot finish writing file (out of memory)");
  const std::string image = file_image(capture.image, file);
  write_file_atomic(file, image);
}

void write_h5(const fs::path& file, const TableSet& set) { write_h5(file, std::vector<TableSet>{set}); }

std::vector<TableSet> read_h5(const fs::path& file, const ReadH5Options& options) {
  check_input_file(file, "an HDF5 file");
  const std::string name = file.generic_string();
  ReadFile read;
  char msg[2048];
  {
    std::lock_guard lock(g_h5_mutex);
    if (cf_h5_read(file.c_str(), &read.f, msg, sizeof msg) != 0) throw UserError(name, msg);
  }
  std::vector<TableSet> sets;
  for (std::size_t i = 0; i < read.f.nsets; ++i) {
    const cf_ts_set& r = read.f.sets[i];
    TableSet set = to_table_set(r);
    try {
      set.validate();
    } catch (const UserError& e) {
      std::vector<Problem> ps;
      for (const auto& pr : e.problems()) ps.push_back({name, pr.str()});
      throw UserError(ps);
    }
    // After the layout and validity checks, so that their more precise messages come first.
    const int hash = cf_h5_set_check_hash(&r, options.allow_unhashed ? 1 : 0, msg, sizeof msg);
    if (hash < 0) throw UserError(name, msg);
    if (hash > 0) std::cerr << name << ": " << msg << std::endl;
    if (options.on_set) options.on_set(r);
    sets.push_back(std::move(set));
  }
  return sets;
}

TableSet read_h5_single(const fs::path& file, const ReadH5Options& options) {
  std::vector<TableSet> sets = read_h5(file, options);
  if (sets.size() != 1) {
    std::string names;
    for (const auto& s : sets) names += (names.empty() ? "" : ", ") + s.name;
    throw UserError(file.generic_string(),
                    "holds " + std::to_string(sets.size()) + " table sets (" + names + "); expected exactly one");
  }
  return std::move(sets.front());
}

}  // namespace cf
