#include "core/hdf5_io.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/error.hpp"
#include "support/test_support.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define CF_TEST_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CF_TEST_LSAN 1
#endif
#endif
#ifdef CF_TEST_LSAN
#include <sanitizer/lsan_interface.h>
#endif

namespace {

namespace fs = std::filesystem;
using cf::Table;
using cf::TableAxis;
using cf::TableSet;
using cf::test::read_text;
using cf::test::TempDir;
using cf::test::write_text;

// 3 x 5 map with all values distinct (value(i, j) = 100 i + j + 0.25, so a
// transposed or mis-strided read shows), a curve sharing the speed axis, a
// scalar, attributes and full provenance.
TableSet sample_set(const std::string& name = "ev_thesis") {
  TableAxis soc{"soc_pct", "%", "state of charge", {10, 30.5, 50}};
  TableAxis speed{"motor_speed_rpm", "rpm", "motor shaft speed", {0, 1000, 2500, 4000, 6000}};
  TableSet s;
  s.name = name;
  s.description = "regen tables for the thesis car";
  s.provenance.tool = "calforge";
  s.provenance.tool_version = "0.1.0";
  s.provenance.git_commit = "0123456789ab";
  s.provenance.config_name = "ev_thesis.toml";
  s.provenance.inputs_sha256 = std::string(64, 'a');
  s.provenance.settings = {{"regen.method", "smooth"}, {"regen.smooth.lambda_W_per_Nm2", "10"}};
  s.provenance.inputs = {{"ev_thesis.toml", std::string(64, 'b')},
                         {"cycles/wltp class 3.csv", std::string(64, 'c')}};
  Table map{"regen_torque_opt_Nm", "N*m", "optimal regen torque (°, ü: UTF-8)", {soc, speed}, {}, {}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 5; ++j) map.values.push_back(100.0 * i + j + 0.25);
  }
  map.values[3] = 0.1;
  map.values[4] = -0.0;
  map.attributes = {{"sign_convention", "magnitude, >= 0"}, {"codes", "0 interior, 1 torque limit"}, {"empty", ""}};
  Table curve{"brake_blend_pct", "%", "", {speed}, {90, 60, 1.0 / 3.0, 1e-7, 5}, {}};
  Table scalar{"max_regen_power_kW", "kW", "power limit", {}, {60.123456789}, {{"source", "datasheet"}}};
  s.tables = {map, curve, scalar};
  return s;
}

void expect_same_bits(double a, double b, const std::string& what) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << what << ": " << a << " vs " << b;
}

void expect_same_set(const TableSet& a, const TableSet& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.provenance.tool, b.provenance.tool);
  EXPECT_EQ(a.provenance.tool_version, b.provenance.tool_version);
  EXPECT_EQ(a.provenance.git_commit, b.provenance.git_commit);
  EXPECT_EQ(a.provenance.config_name, b.provenance.config_name);
  EXPECT_EQ(a.provenance.inputs_sha256, b.provenance.inputs_sha256);
  EXPECT_EQ(a.provenance.inputs, b.provenance.inputs);
  EXPECT_EQ(a.provenance.settings, b.provenance.settings);
  ASSERT_EQ(a.tables.size(), b.tables.size());
  for (std::size_t t = 0; t < a.tables.size(); ++t) {
    const Table& x = a.tables[t];
    const Table& y = b.tables[t];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.unit, y.unit);
    EXPECT_EQ(x.description, y.description);
    EXPECT_EQ(x.attributes, y.attributes);
    ASSERT_EQ(x.axes.size(), y.axes.size()) << x.name;
    for (std::size_t d = 0; d < x.axes.size(); ++d) {
      EXPECT_EQ(x.axes[d].name, y.axes[d].name);
      EXPECT_EQ(x.axes[d].unit, y.axes[d].unit);
      EXPECT_EQ(x.axes[d].description, y.axes[d].description);
      EXPECT_EQ(x.axes[d].breakpoints, y.axes[d].breakpoints);
    }
    ASSERT_EQ(x.values.size(), y.values.size()) << x.name;
    for (std::size_t k = 0; k < x.values.size(); ++k) {
      expect_same_bits(x.values[k], y.values[k], x.name + "[" + std::to_string(k) + "]");
    }
  }
  EXPECT_EQ(a.content_sha256(), b.content_sha256());
}

// Open HDF5 identifiers by type. LeakSanitizer cannot see a handle that is
// never closed (the library frees everything at exit), so the error paths
// compare these counts before and after instead.
std::vector<hsize_t> open_ids() {
  std::vector<hsize_t> n;
  for (H5I_type_t t : {H5I_FILE, H5I_GROUP, H5I_DATATYPE, H5I_DATASPACE, H5I_DATASET, H5I_ATTR, H5I_GENPROP_LST}) {
    hsize_t k = 0;
    H5Inmembers(t, &k);
    n.push_back(k);
  }
  return n;
}

// The message of the cf::UserError that f throws; checks that f closed every
// HDF5 handle it opened, also on its error path.
std::string error_text(const std::function<void()>& f) {
  const auto before = open_ids();
  std::string text = "(no cf::UserError)";
  try {
    f();
  } catch (const cf::UserError& e) {
    text = e.what();
  }
  EXPECT_EQ(open_ids(), before) << "HDF5 handles left open (file, group, type, space, dataset, attr, plist)";
  return text;
}

std::vector<std::string> dir_entries(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

// RAII for the HDF5 handles the tests open themselves.
struct H5 {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5() {
    if (id >= 0) close(id);
  }
  operator hid_t() const { return id; }
};

TEST(Hdf5Io, RoundTripIsExact) {
  TempDir tmp;
  const TableSet s = sample_set();
  write_h5(tmp / "t.h5", s);
  const TableSet r = cf::read_h5_single(tmp / "t.h5");
  expect_same_set(s, r);
  // Orientation, element by element.
  const Table& m = r.table("regen_torque_opt_Nm");
  ASSERT_EQ(m.axes.at(0).name, "soc_pct");
  ASSERT_EQ(m.axes.at(1).name, "motor_speed_rpm");
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 5; ++j) {
      if (i == 0 && (j == 3 || j == 4)) continue;  // the awkward values, checked bitwise above
      EXPECT_EQ(m.at(i, j), 100.0 * static_cast<double>(i) + static_cast<double>(j) + 0.25) << i << "," << j;
    }
  }
  EXPECT_TRUE(std::signbit(m.at(0, 4)));
}

// A 3-D table (issue 21: battery temperature x SOC x speed) is a rank-3
// dataset with three dimension scales, element order kept, read back exactly.
TEST(Hdf5Io, ThreeDimensionalTableRoundTripsWithThreeScales) {
  TempDir tmp;
  TableSet s = sample_set();
  const Table m2 = s.table("regen_torque_opt_Nm");  // a copy: push_back below moves the tables
  Table m3 = m2;
  m3.name = "regen_torque_opt_3d_Nm";
  m3.axes.insert(m3.axes.begin(), TableAxis{"battery_temperature_C", "degC", "battery temperature", {0, 25, 41}});
  m3.values.clear();
  for (int k = 0; k < 3; ++k)
    for (double v : m2.values) m3.values.push_back(v + 1000.0 * k);
  s.tables.push_back(m3);
  write_h5(tmp / "t.h5", s);
  const TableSet r = cf::read_h5_single(tmp / "t.h5");
  expect_same_set(s, r);
  const Table& t = r.table("regen_torque_opt_3d_Nm");
  ASSERT_EQ(t.axes.size(), 3u);
  EXPECT_EQ(t.axes[0].name, "battery_temperature_C");
  EXPECT_EQ(t.axes[1].name, "soc_pct");
  EXPECT_EQ(t.axes[2].name, "motor_speed_rpm");
  EXPECT_EQ(t.at(2, 1, 3), m2.at(1, 3) + 2000.0);
}

TEST(Hdf5Io, TwoSetsInOneFileKeepTheirOrder) {
  TempDir tmp;
  TableSet b = sample_set("zz_first");
  b.tables.erase(b.tables.begin());  // no map; only the curve and the scalar
  b.description = "second set";
  const TableSet a = sample_set("aa_second");
  cf::write_h5(tmp / "two.h5", std::vector<TableSet>{b, a});
  const auto sets = cf::read_h5(tmp / "two.h5");
  ASSERT_EQ(sets.size(), 2u);
  expect_same_set(b, sets[0]);
  expect_same_set(a, sets[1]);
  const std::string err = error_text([&] { cf::read_h5_single(tmp / "two.h5"); });
  EXPECT_NE(err.find("holds 2 table sets (zz_first, aa_second); expected exactly one"), std::string::npos) << err;
}

TEST(Hdf5Io, FileLayoutAsDocumented) {
  TempDir tmp;
  write_h5(tmp / "t.h5", sample_set());
  H5 f{H5Fopen((tmp / "t.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  ASSERT_GE(f.id, 0);
  H5 map{H5Dopen2(f, "/ev_thesis/regen_torque_opt_Nm", H5P_DEFAULT), H5Dclose};
  H5 soc{H5Dopen2(f, "/ev_thesis/soc_pct", H5P_DEFAULT), H5Dclose};
  H5 speed{H5Dopen2(f, "/ev_thesis/motor_speed_rpm", H5P_DEFAULT), H5Dclose};
  H5 curve{H5Dopen2(f, "/ev_thesis/brake_blend_pct", H5P_DEFAULT), H5Dclose};
  H5 scalar{H5Dopen2(f, "/ev_thesis/max_regen_power_kW", H5P_DEFAULT), H5Dclose};
  ASSERT_GE(map.id, 0);
  ASSERT_GE(soc.id, 0);
  ASSERT_GE(speed.id, 0);
  ASSERT_GE(curve.id, 0);
  ASSERT_GE(scalar.id, 0);

  // A [3][5] dataset, row-major: element [0][1] is value(0, 1).
  H5 space{H5Dget_space(map), H5Sclose};
  ASSERT_EQ(H5Sget_simple_extent_ndims(space), 2);
  hsize_t dims[2];
  H5Sget_simple_extent_dims(space, dims, nullptr);
  EXPECT_EQ(dims[0], 3u);
  EXPECT_EQ(dims[1], 5u);
  double raw[15];
  ASSERT_GE(H5Dread(map, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw), 0);
  EXPECT_EQ(raw[0 * 5 + 1], 1.25);
  EXPECT_EQ(raw[1 * 5 + 0], 100.25);
  EXPECT_EQ(raw[2 * 5 + 3], 203.25);

  H5 sspace{H5Dget_space(scalar), H5Sclose};
  EXPECT_EQ(H5Sget_simple_extent_ndims(sspace), 0);
  H5 cspace{H5Dget_space(curve), H5Sclose};
  EXPECT_EQ(H5Sget_simple_extent_ndims(cspace), 1);

  // Dimension scales, really attached, in dimension order.
  EXPECT_GT(H5DSis_scale(soc), 0);
  EXPECT_GT(H5DSis_scale(speed), 0);
  EXPECT_EQ(H5DSis_scale(map), 0);
  EXPECT_GT(H5DSis_attached(map, soc, 0), 0);
  EXPECT_GT(H5DSis_attached(map, speed, 1), 0);
  EXPECT_EQ(H5DSis_attached(map, speed, 0), 0);
  EXPECT_GT(H5DSis_attached(curve, speed, 0), 0);
  char name[64] = {};
  ASSERT_GT(H5DSget_scale_name(speed, name, sizeof name), 0);
  EXPECT_STREQ(name, "motor_speed_rpm");

  // Fletcher-32 on every chunked dataset.
  for (hid_t ds : {map.id, soc.id, speed.id, curve.id}) {
    H5 dcpl{H5Dget_create_plist(ds), H5Pclose};
    EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
    const int nf = H5Pget_nfilters(dcpl);
    bool fletcher = false;
    for (int k = 0; k < nf; ++k) {
      unsigned flags = 0, cfg = 0;
      size_t n = 0;
      if (H5Pget_filter2(dcpl, static_cast<unsigned>(k), &flags, &n, nullptr, 0, nullptr, &cfg) ==
          H5Z_FILTER_FLETCHER32) {
        fletcher = true;
      }
    }
    EXPECT_TRUE(fletcher);
  }

  // Attributes.
  for (const char* a : {"unit", "description", "attr:sign_convention", "attr:codes", "attr:empty"}) {
    EXPECT_GT(H5Aexists(map, a), 0) << a;
  }
  EXPECT_GT(H5Aexists(soc, "unit"), 0);
  EXPECT_GT(H5Aexists(scalar, "description"), 0);
  H5 g{H5Gopen2(f, "/ev_thesis", H5P_DEFAULT), H5Gclose};
  for (const char* a : {"description", "tool", "tool_version", "git_commit", "config_name", "inputs_sha256",
                        "content_sha256", "input_sha256:ev_thesis.toml", "input_sha256:cycles/wltp class 3.csv"}) {
    EXPECT_GT(H5Aexists(g, a), 0) << a;
  }
}

TEST(Hdf5Io, SameSetsGiveByteIdenticalFiles) {
  TempDir tmp;
  const std::vector<TableSet> sets{sample_set("a_set"), sample_set("b_set")};
  cf::write_h5(tmp / "1.h5", sets);
  cf::write_h5(tmp / "2.h5", sets);
  const std::string one = read_text(tmp / "1.h5");
  EXPECT_GT(one.size(), 1000u);
  EXPECT_TRUE(one == read_text(tmp / "2.h5"));
  // Rewriting over an existing file gives the same bytes, too.
  cf::write_h5(tmp / "1.h5", sets);
  EXPECT_TRUE(one == read_text(tmp / "1.h5"));
}

void flip_byte(const fs::path& file, std::uint64_t offset) {
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  io.read(&c, 1);
  c = static_cast<char>(c ^ 0x10);
  io.seekp(static_cast<std::streamoff>(offset));
  io.write(&c, 1);
}

TEST(Hdf5Io, FlippedByteInRawDataIsAChecksumError) {
  TempDir tmp;
  const fs::path file = tmp / "t.h5";
  write_h5(file, sample_set());
  haddr_t addr = HADDR_UNDEF;
  {
    H5 f{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    H5 ds{H5Dopen2(f, "/ev_thesis/regen_torque_opt_Nm", H5P_DEFAULT), H5Dclose};
    ASSERT_GE(ds.id, 0);
    // H5Dget_offset is for contiguous data only; a chunked dataset's raw data
    // is located through its chunk index.
    EXPECT_EQ(H5Dget_offset(ds), HADDR_UNDEF);
    H5 space{H5Dget_space(ds), H5Sclose};
    hsize_t nchunks = 0;
    ASSERT_GE(H5Dget_num_chunks(ds, space, &nchunks), 0);
    ASSERT_EQ(nchunks, 1u);
    hsize_t origin[2];
    unsigned mask = 0;
    hsize_t size = 0;
    ASSERT_GE(H5Dget_chunk_info(ds, space, 0, origin, &mask, &addr, &size), 0);
    EXPECT_EQ(size, 15u * 8u + 4u);  // 15 doubles + the Fletcher-32 checksum
  }
  // Sanity: the chunk starts with value(0, 0) in little-endian IEEE 754.
  const std::string bytes = read_text(file);
  const double v00 = 0.25;
  ASSERT_LT(addr + 8, bytes.size());
  ASSERT_EQ(std::memcmp(bytes.data() + addr, &v00, 8), 0);

  flip_byte(file, addr + 5 * 8 + 3);  // inside value(1, 0)
  const std::string err = error_text([&] { cf::read_h5(file); });
  EXPECT_NE(err.find("checksum mismatch in dataset ev_thesis/regen_torque_opt_Nm (file corrupted)"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find(file.generic_string()), std::string::npos) << err;
}

TEST(Hdf5Io, FlippedByteInCompactScalarIsAChecksumError) {
  TempDir tmp;
  const fs::path file = tmp / "t.h5";
  write_h5(file, sample_set());
  const std::string bytes = read_text(file);
  const double v = 60.123456789;
  const std::string pattern(reinterpret_cast<const char*>(&v), 8);
  const auto at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(bytes.find(pattern, at + 1), std::string::npos);
  flip_byte(file, at + 2);
#ifdef CF_TEST_LSAN
  // HDF5 1.10 leaks the object header that fails its checksum (inside the
  // library; our handles are all closed, see error_text). Empty HDF5's free
  // lists first so the leaked block is allocated where LSan ignores it.
  H5garbage_collect();
  __lsan_disable();
#endif
  const std::string err = error_text([&] { cf::read_h5(file); });
#ifdef CF_TEST_LSAN
  __lsan_enable();
#endif
  EXPECT_NE(err.find("checksum mismatch"), std::string::npos) << err;
  EXPECT_NE(err.find("file corrupted"), std::string::npos) << err;
}

TEST(Hdf5Io, TruncatedAndNonHdf5FilesAreClearErrors) {
  TempDir tmp;
  const fs::path file = tmp / "t.h5";
  write_h5(file, sample_set());
  fs::resize_file(file, fs::file_size(file) / 2);
  std::string err = error_text([&] { cf::read_h5(file); });
  EXPECT_NE(err.find("not an HDF5 file or truncated"), std::string::npos) << err;
  EXPECT_NE(err.find(file.generic_string()), std::string::npos) << err;

  write_text(tmp / "text.h5", "soc_pct,value\n10,1\n");
  err = error_text([&] { cf::read_h5(tmp / "text.h5"); });
  EXPECT_NE(err.find("not an HDF5 file"), std::string::npos) << err;

  write_text(tmp / "empty.h5", "");
  err = error_text([&] { cf::read_h5(tmp / "empty.h5"); });
  EXPECT_NE(err.find("not an HDF5 file"), std::string::npos) << err;

  err = error_text([&] { cf::read_h5(tmp / "missing.h5"); });
  EXPECT_NE(err.find("missing.h5: file not found"), std::string::npos) << err;
}

TEST(Hdf5Io, HdfFileWithoutTableSets) {
  TempDir tmp;
  const fs::path file = tmp / "plain.h5";
  {
    H5 f{H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(f.id, 0);
  }
  const std::string err = error_text([&] { cf::read_h5(file); });
  EXPECT_NE(err.find("no table sets in file"), std::string::npos) << err;
}

TEST(Hdf5Io, InvalidSetWritesNothing) {
  TempDir tmp;
  TableSet bad = sample_set();
  bad.tables[0].values[2] = std::nan("");
  bad.tables[1].name = "bad name";
  std::string err = error_text([&] { write_h5(tmp / "new.h5", bad); });
  EXPECT_NE(err.find("must be finite"), std::string::npos) << err;
  EXPECT_NE(err.find("not a C identifier"), std::string::npos) << err;
  EXPECT_TRUE(dir_entries(tmp.path()).empty());

  // An existing good file is left untouched.
  write_h5(tmp / "good.h5", sample_set());
  const std::string before = read_text(tmp / "good.h5");
  EXPECT_THROW(write_h5(tmp / "good.h5", bad), cf::UserError);
  EXPECT_TRUE(before == read_text(tmp / "good.h5"));
  EXPECT_EQ(dir_entries(tmp.path()), std::vector<std::string>{"good.h5"});

  // Duplicate set names and an empty list are refused too.
  err = error_text([&] { cf::write_h5(tmp / "dup.h5", std::vector<TableSet>{sample_set(), sample_set()}); });
  EXPECT_NE(err.find("two table sets named ev_thesis"), std::string::npos) << err;
  EXPECT_THROW(cf::write_h5(tmp / "none.h5", std::vector<TableSet>{}), cf::UserError);
  EXPECT_EQ(dir_entries(tmp.path()), std::vector<std::string>{"good.h5"});
}

TEST(Hdf5Io, UnwritableTargetIsAUserError) {
  TempDir tmp;
  const std::string err = error_text([&] { write_h5(tmp / "no_such_folder" / "t.h5", sample_set()); });
  EXPECT_NE(err.find("t.h5: cannot write file: No such file or directory"), std::string::npos) << err;
  EXPECT_EQ(dir_entries(tmp.path()), std::vector<std::string>{});
}

TEST(Hdf5Io, EditedValuesFailTheContentHash) {
  TempDir tmp;
  const fs::path file = tmp / "t.h5";
  write_h5(file, sample_set());
  {
    // A legal HDF5 edit (checksums updated by the library), but the tables no
    // longer match the content_sha256 recorded when they were written.
    H5 f{H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose};
    H5 ds{H5Dopen2(f, "/ev_thesis/brake_blend_pct", H5P_DEFAULT), H5Dclose};
    const double v[5] = {91, 60, 30, 10, 5};
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v), 0);
  }
  const std::string err = error_text([&] { cf::read_h5(file); });
  EXPECT_NE(err.find("does not match the tables read"), std::string::npos) << err;
}

TEST(Hdf5Io, InvalidContentOnReadIsReported) {
  TempDir tmp;
  const fs::path file = tmp / "t.h5";
  write_h5(file, sample_set());
  {
    H5 f{H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose};
    H5 ds{H5Dopen2(f, "/ev_thesis/soc_pct", H5P_DEFAULT), H5Dclose};
    const double v[3] = {10, 5, 50};  // no longer increasing
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v), 0);
  }
  const std::string err = error_text([&] { cf::read_h5(file); });
  EXPECT_NE(err.find("strictly increasing"), std::string::npos) << err;
  EXPECT_NE(err.find(file.generic_string()), std::string::npos) << err;
}

}  // namespace
