// Support for the calforge-rt tests (tests/integration/test_calforge_rt*.cpp):
// running the binary, the shipped cycle files, and surgery on table files to
// break them in one way at a time.
#pragma once

#include <hdf5.h>
#include <hdf5_hl.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.hpp"

#ifdef CF_CALFORGE_RT_EXE

namespace cf::test {

inline RunResult run_rt(const std::string& args, const char* exe = CF_CALFORGE_RT_EXE) {
  return run_shell(shell_quote(exe) + " " + args);
}

inline std::string cycle_file(const std::string& name) { return (calib_dir() / "cycles" / (name + ".csv")).string(); }

// Opens a copy of a table file read-write for surgery with the HDF5 C API, in
// its one table set (group).
class H5Edit {
 public:
  explicit H5Edit(const std::filesystem::path& file) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    f_ = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(f_, 0);
    char set[256] = {0};
    EXPECT_GT(H5Lget_name_by_idx(f_, ".", H5_INDEX_NAME, H5_ITER_INC, 0, set, sizeof set, H5P_DEFAULT), 0);
    g_ = H5Gopen2(f_, set, H5P_DEFAULT);
    EXPECT_GE(g_, 0);
  }
  ~H5Edit() {
    H5Gclose(g_);
    H5Fclose(f_);
  }
  H5Edit(const H5Edit&) = delete;
  H5Edit& operator=(const H5Edit&) = delete;
  void remove(const char* name) { EXPECT_GE(H5Ldelete(g_, name, H5P_DEFAULT), 0); }
  // Drops the set's content hash: a foreign file (read with --allow-unhashed).
  void drop_hash() { EXPECT_GE(H5Adelete(g_, "content_sha256"), 0); }
  std::vector<double> read(const char* name) {
    hid_t ds = H5Dopen2(g_, name, H5P_DEFAULT);
    hid_t sp = H5Dget_space(ds);
    std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
    EXPECT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    H5Sclose(sp);
    H5Dclose(ds);
    return v;
  }
  void write(const char* name, const std::vector<double>& v) {
    hid_t ds = H5Dopen2(g_, name, H5P_DEFAULT);
    EXPECT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    H5Dclose(ds);
  }
  // Replaces `name` by a plain dataset of other dims, with the set's axes
  // `axes` (by name) attached to its first dimensions (none: no axes).
  void replace(const char* name, std::vector<hsize_t> dims, const std::vector<std::string>& axes = {}) {
    remove(name);
    hsize_t n = 1;
    for (hsize_t d : dims) n *= d;
    std::vector<double> v(n, 1.0);
    hid_t sp = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    hid_t ds = H5Dcreate2(g_, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    for (unsigned d = 0; d < axes.size(); ++d) {
      hid_t scale = H5Dopen2(g_, axes[d].c_str(), H5P_DEFAULT);
      EXPECT_GE(H5DSattach_scale(ds, scale, d), 0) << axes[d];
      H5Dclose(scale);
    }
    set_unit(ds, "N*m");
    H5Dclose(ds);
    H5Sclose(sp);
  }
  void set_unit(const char* name, const std::string& unit) {
    hid_t ds = H5Dopen2(g_, name, H5P_DEFAULT);
    EXPECT_GE(H5Adelete(ds, "unit"), 0);
    set_unit(ds, unit);
    H5Dclose(ds);
  }
  // File offset of the (single) chunk of a chunked dataset.
  haddr_t chunk_address(const char* name) {
    hid_t ds = H5Dopen2(g_, name, H5P_DEFAULT);
    hid_t sp = H5Dget_space(ds);
    unsigned mask = 0;
    haddr_t addr = HADDR_UNDEF;
    hsize_t size = 0;
    std::vector<hsize_t> offset(2, 0);
    EXPECT_GE(H5Dget_chunk_info(ds, sp, 0, offset.data(), &mask, &addr, &size), 0);
    H5Sclose(sp);
    H5Dclose(ds);
    return addr;
  }

 private:
  static void set_unit(hid_t ds, const std::string& unit) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, unit.size() + 1);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(ds, "unit", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(a, t, unit.c_str()), 0);
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
  }
  hid_t f_ = -1, g_ = -1;
};

// Runs calforge-rt on a broken copy (with `args`, by default a cycle and
// --json): exit 1, nothing on stdout, one line on stderr naming the file,
// `expected` in it.
inline void expect_rejected(const std::filesystem::path& file, const std::string& expected,
                            const std::string& args = " --cycle " + shell_quote(cycle_file("udds")) + " --json") {
  const auto r = run_rt("--tables " + shell_quote(file.string()) + args);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << "expected \"" << expected << "\" in:\n" << r.err;
}

// calforge validate runs calforge-rt's loader on a table file: a broken copy
// (its hash dropped, so that the loader, not the content check, speaks) is
// refused with the loader's words, naming the file; nothing on stdout.
inline void expect_validate_rejects(const std::filesystem::path& file, const std::string& expected) {
  H5Edit(file).drop_hash();
  const auto r = run_calforge("validate --allow-unhashed " + shell_quote(file.string()));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find(file.string() + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << "expected \"" << expected << "\" in:\n" << r.err;
}

}  // namespace cf::test

#endif  // CF_CALFORGE_RT_EXE
