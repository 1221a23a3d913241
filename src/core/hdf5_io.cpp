#include "core/hdf5_io.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <cctype>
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

herr_t collect_error(unsigned, const H5E_error2_t* e, void* data) {
  try {
    static_cast<std::vector<std::string>*>(data)->push_back(e->desc ? e->desc : "");
  } catch (...) {
    return -1;
  }
  return 0;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Error reporting for one file. fail() must run right after the failing call:
// any further HDF5 call (closing a handle, too) clears the error stack.
class Ctx {
 public:
  // `reading`: failures are diagnosed as damage to the file (checksum, truncation).
  Ctx(const fs::path& file, bool reading) : file_(file.generic_string()), reading_(reading) {}

  [[noreturn]] void fail(const std::string& what, const std::string& object = "") const {
    std::vector<std::string> stack;  // outermost call first
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &stack);
    std::string all;
    if (reading_) {
      for (const auto& s : stack) all += lower(s) + "\n";
    }
    if (all.find("checksum") != std::string::npos) {
      throw UserError(file_, "checksum mismatch" + (object.empty() ? "" : " in " + object) +
                                 " (file corrupted)");
    }
    if (all.find("truncated") != std::string::npos) {
      throw UserError(file_, "not an HDF5 file or truncated (file ends before its stored size)");
    }
    if (all.find("signature") != std::string::npos) {
      throw UserError(file_, "not an HDF5 file or truncated (no HDF5 signature found)");
    }
    const std::string key = "error message = '";
    for (const auto& s : stack) {  // a system call failed: its strerror text says it best
      if (auto p = s.find(key); p != std::string::npos) {
        p += key.size();
        throw UserError(file_, what + ": " + s.substr(p, s.find('\'', p) - p));
      }
    }
    std::string detail;  // else the innermost HDF5 message
    for (auto it = stack.rbegin(); it != stack.rend() && detail.empty(); ++it) detail = *it;
    throw UserError(file_, what + (detail.empty() ? "" : " (HDF5: " + detail + ")"));
  }

  // Plain failure of our own (no HDF5 error stack involved).
  [[noreturn]] void bad(const std::string& message) const { throw UserError(file_, message); }

  template <class T>
  T check(T result, const std::string& what, const std::string& object = "") const {
    if (result < 0) fail(what, object);
    return result;
  }
  Hid hold(hid_t id, Hid::Closer closer, const std::string& what,
           const std::string& object = "") const {
    return Hid(check(id, what, object), closer);
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  bool reading_;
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

// ---- reading ---------------------------------------------------------------------

std::string read_string_attr(const Ctx& c, hid_t obj, const std::string& object,
                             const std::string& name) {
  const std::string self = "attribute " + name + " of " + object;
  const std::string what = "cannot read " + self;
  Hid attr = c.hold(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, what, self);
  Hid ftype = c.hold(H5Aget_type(attr), H5Tclose, what, self);
  Hid space = c.hold(H5Aget_space(attr), H5Sclose, what, self);
  if (H5Tget_class(ftype) != H5T_STRING || H5Sget_simple_extent_npoints(space) != 1) {
    c.bad(self + " is not a single string");
  }
  if (c.check(H5Tis_variable_str(ftype), what) > 0) {  // e.g. written by h5py
    Hid mtype = c.hold(H5Tcopy(H5T_C_S1), H5Tclose, what);
    c.check(H5Tset_size(mtype, H5T_VARIABLE), what);
    c.check(H5Tset_cset(mtype, H5Tget_cset(ftype)), what);
    char* p = nullptr;
    c.check(H5Aread(attr, mtype, &p), what, self);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t n = H5Tget_size(ftype);
  std::string buf(n + 1, '\0');
  c.check(H5Aread(attr, ftype, buf.data()), what, self);
  buf.resize(std::strlen(buf.c_str()));
  return buf;
}

// Attribute names of an object, in name order.
std::vector<std::string> attr_names(const Ctx& c, hid_t obj, const std::string& object) {
  std::vector<std::string> names;
  auto cb = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    try {
      static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    } catch (...) {
      return -1;
    }
    return 0;
  };
  c.check(H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, nullptr, cb, &names),
          "cannot list attributes of " + object, object);
  return names;
}

bool has_attr(const Ctx& c, hid_t obj, const std::string& object, const std::string& name) {
  return c.check(H5Aexists(obj, name.c_str()), "cannot read attributes of " + object, object) > 0;
}

std::string optional_string_attr(const Ctx& c, hid_t obj, const std::string& object,
                                 const std::string& name) {
  return has_attr(c, obj, object, name) ? read_string_attr(c, obj, object, name) : std::string();
}

// Link names of a group, in creation order when it is tracked (calforge files),
// in name order otherwise.
std::vector<std::string> link_names(const Ctx& c, hid_t group, const std::string& object) {
  const std::string what = "cannot list the contents of " + object;
  Hid gcpl = c.hold(H5Gget_create_plist(group), H5Pclose, what, object);
  unsigned flags = 0;
  c.check(H5Pget_link_creation_order(gcpl, &flags), what, object);
  const H5_index_t index = (flags & H5P_CRT_ORDER_INDEXED) ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
  H5G_info_t info;
  c.check(H5Gget_info(group, &info), what, object);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = c.check(
        H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT), what, object);
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    c.check(H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT),
            what, object);
    name.resize(static_cast<std::size_t>(len));
    names.push_back(std::move(name));
  }
  return names;
}

std::vector<double> read_doubles(const Ctx& c, hid_t ds, const std::string& object,
                                 std::vector<hsize_t>& dims) {
  const std::string self = "dataset " + object;
  const std::string what = "cannot read " + self;
  Hid type = c.hold(H5Dget_type(ds), H5Tclose, what, self);
  const H5T_class_t cls = H5Tget_class(type);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) c.bad(self + " is not numeric");
  Hid space = c.hold(H5Dget_space(ds), H5Sclose, what, self);
  const int rank = c.check(H5Sget_simple_extent_ndims(space), what, self);
  if (rank > 3) c.bad(self + " has rank " + std::to_string(rank) + " (at most 3)");
  dims.assign(static_cast<std::size_t>(rank), 0);
  if (rank > 0) c.check(H5Sget_simple_extent_dims(space, dims.data(), nullptr), what, self);
  const hssize_t n = c.check(H5Sget_simple_extent_npoints(space), what, self);
  std::vector<double> v(static_cast<std::size_t>(n));
  if (n > 0) c.check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), what, self);
  return v;
}

// The dimension scale attached to dimension `dim` of `ds` (exactly one is expected).
Hid attached_scale(const Ctx& c, hid_t ds, unsigned dim, const std::string& object) {
  const std::string what = "cannot read the axis of dimension " + std::to_string(dim) + " of " + object;
  const int n = c.check(H5DSget_num_scales(ds, dim), what, object);
  if (n != 1) {
    c.bad("dimension " + std::to_string(dim) + " of dataset " + object + " has " + std::to_string(n) +
          " dimension scales attached (expected exactly one axis)");
  }
  hid_t scale = -1;
  auto cb = [](hid_t, unsigned, hid_t s, void* data) -> herr_t {
    // Keep the scale open past the iteration, which closes its own reference.
    if (H5Iinc_ref(s) < 0) return -1;
    *static_cast<hid_t*>(data) = s;
    return 1;
  };
  c.check(H5DSiterate_scales(ds, dim, nullptr, cb, &scale), what, object);
  if (scale < 0) c.bad(what);
  return Hid(scale, H5Dclose);
}

TableAxis read_axis(const Ctx& c, hid_t scale, const std::string& set_name, hsize_t expected,
                    const std::string& table_object, unsigned dim) {
  TableAxis a;
  const std::string what = "cannot read the axis of dimension " + std::to_string(dim) + " of " + table_object;
  const ssize_t len = c.check(H5DSget_scale_name(scale, nullptr, 0), what, table_object);
  std::string name(static_cast<std::size_t>(len) + 1, '\0');
  if (len > 0) c.check(H5DSget_scale_name(scale, name.data(), name.size()), what, table_object);
  name.resize(std::strlen(name.c_str()));
  if (name.empty()) c.bad("the axis of dimension " + std::to_string(dim) + " of " + table_object + " has no name");
  a.name = name;
  const std::string object = set_name + "/" + a.name;
  std::vector<hsize_t> dims;
  a.breakpoints = read_doubles(c, scale, object, dims);
  if (dims.size() != 1 || dims[0] != expected) {
    c.bad("axis " + object + " has " + std::to_string(a.breakpoints.size()) + " breakpoints but dimension " +
          std::to_string(dim) + " of " + table_object + " has " + std::to_string(expected) + " points");
  }
  a.unit = optional_string_attr(c, scale, object, "unit");
  a.description = optional_string_attr(c, scale, object, "description");
  return a;
}

Table read_table(const Ctx& c, hid_t ds, const std::string& set_name, const std::string& name) {
  Table t;
  t.name = name;
  const std::string object = set_name + "/" + name;
  std::vector<hsize_t> dims;
  t.values = read_doubles(c, ds, object, dims);
  for (unsigned d = 0; d < dims.size(); ++d) {
    Hid scale = attached_scale(c, ds, d, object);
    t.axes.push_back(read_axis(c, scale, set_name, dims[d], object, d));
  }
  t.unit = optional_string_attr(c, ds, object, "unit");
  t.description = optional_string_attr(c, ds, object, "description");
  const std::string prefix = kAttrPrefix;
  for (const auto& an : attr_names(c, ds, object)) {
    if (an.compare(0, prefix.size(), prefix) == 0) {
      t.attributes[an.substr(prefix.size())] = read_string_attr(c, ds, object, an);
    }
  }
  return t;
}

TableSet read_set(const Ctx& c, hid_t file, const std::string& name, const ReadH5Options& options) {
  TableSet set;
  set.name = name;
  Hid g = c.hold(H5Gopen2(file, name.c_str(), H5P_DEFAULT), H5Gclose, "cannot open group " + name, "group " + name);
  set.description = optional_string_attr(c, g, name, "description");
  Provenance& p = set.provenance;
  p.tool = optional_string_attr(c, g, name, "tool");
  p.tool_version = optional_string_attr(c, g, name, "tool_version");
  p.git_commit = optional_string_attr(c, g, name, "git_commit");
  p.config_name = optional_string_attr(c, g, name, "config_name");
  p.inputs_sha256 = optional_string_attr(c, g, name, "inputs_sha256");
  const bool hashed = has_attr(c, g, name, "content_sha256");
  const std::string stored_hash = hashed ? read_string_attr(c, g, name, "content_sha256") : std::string();
  const std::string prefix = kInputPrefix;
  for (const auto& an : attr_names(c, g, name)) {
    if (an.compare(0, prefix.size(), prefix) == 0) {
      p.inputs[an.substr(prefix.size())] = read_string_attr(c, g, name, an);
    }
    const std::string sprefix = kSettingPrefix;
    if (an.compare(0, sprefix.size(), sprefix) == 0) p.settings[an.substr(sprefix.size())] = read_string_attr(c, g, name, an);
  }

  for (const auto& link : link_names(c, g, name)) {
    const std::string object = name + "/" + link;
    Hid obj = c.hold(H5Oopen(g, link.c_str(), H5P_DEFAULT), H5Oclose, "cannot open " + object, object);
    if (H5Iget_type(obj) != H5I_DATASET) c.bad(object + " is not a dataset (expected tables and axes only)");
    if (c.check(H5DSis_scale(obj), "cannot read " + object, object) > 0) continue;  // an axis
    set.tables.push_back(read_table(c, obj, name, link));
  }

  try {
    set.validate();
  } catch (const UserError& e) {
    std::vector<Problem> ps;
    for (const auto& pr : e.problems()) ps.push_back({c.file(), pr.str()});
    throw UserError(ps);
  }
  // After the layout and validity checks, so that their more precise messages come first.
  if (!hashed && !options.allow_unhashed) {
    c.bad("table set " + name + " has no content_sha256 attribute: not a calforge table file, or its hash was "
          "removed (--allow-unhashed reads a foreign file unchecked)");
  }
  if (hashed && stored_hash != set.content_sha256()) {
    c.bad("table set " + name + ": content_sha256 " + stored_hash +
          " does not match the tables read (file edited or corrupted)");
  }
  if (!hashed) {
    std::cerr << c.file() << ": table set " << name << " has no content_sha256: read unchecked (--allow-unhashed)"
              << std::endl;
  }
  return set;
}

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
    const Ctx c(file, false);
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

  std::lock_guard lock(g_h5_mutex);
  quiet_errors();
  const Ctx c(file, true);
  Hid fapl = c.hold(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot open file");
#if H5_VERSION_GE(1, 10, 7)
  c.check(H5Pset_file_locking(fapl, 0, 1), "cannot open file");
#endif
  Hid f = c.hold(H5Fopen(file.c_str(), H5F_ACC_RDONLY, fapl), H5Fclose, "cannot open file");
  Hid root = c.hold(H5Gopen2(f, "/", H5P_DEFAULT), H5Gclose, "cannot open the root group", "/");
  std::vector<TableSet> sets;
  for (const auto& name : link_names(c, root, "/")) {
    Hid obj = c.hold(H5Oopen(root, name.c_str(), H5P_DEFAULT), H5Oclose, "cannot open " + name, name);
    if (H5Iget_type(obj) != H5I_GROUP) continue;  // not a table set: tolerated
    sets.push_back(read_set(c, f, name, options));
  }
  if (sets.empty()) c.bad("no table sets in file (expected one group per table set)");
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
