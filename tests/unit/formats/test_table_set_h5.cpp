// The table file's reader in C99 (src/formats/h5/table_set_h5.h), shared by
// calforge's read_h5 (whose tests, tests/unit/core/test_hdf5_io.cpp, cover the
// damaged files) and calforge-rt: what it hands back of a file written by
// write_h5, the hash check's three outcomes, and its messages (no file name:
// the caller adds it).
#include "table_set_h5.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <string>

#include "core/hdf5_io.hpp"
#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cf::test::TempDir;

cf::TableSet demo() {
  const cf::TableAxis soc{"soc_pct", "%", "state of charge", {10, 50, 90}};
  const cf::TableAxis w{"motor_speed_rpm", "rpm", "", {0, 3000}};
  cf::TableSet s;
  s.name = "demo";
  s.description = "two words";
  s.provenance.tool = "calforge";
  s.provenance.settings = {{"regen.method", "grid"}};
  s.provenance.inputs = {{"a.toml", std::string(64, 'b')}};
  s.tables = {{"tau_Nm", "N*m", "torque", {soc, w}, {1, 2, 3, 4, 5, 6}, {{"note", "x"}, {"ecu", "yes"}}},
              {"limit_kW", "kW", "", {}, {60.5}, {}}};
  return s;
}

struct Read {
  cf_ts_file f{};
  char msg[1024] = {0};
  int rc;
  explicit Read(const fs::path& p) : rc(cf_h5_read(p.c_str(), &f, msg, sizeof msg)) {}
  ~Read() { cf_ts_file_free(&f); }
};

TEST(TableSetH5, ReadsTheSetAsWritten) {
  TempDir dir;
  const fs::path p = dir.path() / "demo.h5";
  cf::write_h5(p, demo());
  Read r(p);
  ASSERT_EQ(r.rc, 0) << r.msg;
  ASSERT_EQ(r.f.nsets, 1u);
  const cf_ts_set& s = r.f.sets[0];
  EXPECT_STREQ(s.name, "demo");
  EXPECT_STREQ(cf_ts_attr_get(s.attrs, s.nattrs, "description"), "two words");
  EXPECT_STREQ(cf_ts_attr_get(s.attrs, s.nattrs, "tool"), "calforge");
  EXPECT_STREQ(cf_ts_attr_get(s.attrs, s.nattrs, "setting:regen.method"), "grid");
  EXPECT_STREQ(cf_ts_attr_get(s.attrs, s.nattrs, "input_sha256:a.toml"), std::string(64, 'b').c_str());
  EXPECT_EQ(cf_ts_attr_get(s.attrs, s.nattrs, "absent"), nullptr);
  // Tables in the order written; the axes are the set's dimension scales.
  ASSERT_EQ(s.ntables, 2u);
  EXPECT_STREQ(s.tables[0].name, "tau_Nm");
  EXPECT_STREQ(s.tables[1].name, "limit_kW");
  ASSERT_EQ(s.nscales, 2u);
  const cf_ts_table* tau = cf_ts_table_get(&s, "tau_Nm");
  ASSERT_NE(tau, nullptr);
  EXPECT_EQ(tau->rank, 2);
  EXPECT_EQ(tau->dims[0], 3u);
  EXPECT_EQ(tau->dims[1], 2u);
  EXPECT_STREQ(tau->unit, "N*m");
  EXPECT_STREQ(tau->axes[0].name, "soc_pct");
  EXPECT_STREQ(tau->axes[1].name, "motor_speed_rpm");
  EXPECT_STREQ(tau->axes[1].description, "");
  ASSERT_EQ(tau->axes[0].n, 3u);
  EXPECT_EQ(tau->axes[0].values[2], 90.0);
  ASSERT_EQ(tau->nvalues, 6u);
  EXPECT_EQ(tau->values[5], 6.0);
  ASSERT_EQ(tau->nattrs, 2u);  // "attr:" removed, in key order
  EXPECT_STREQ(tau->attrs[0].key, "ecu");
  EXPECT_STREQ(tau->attrs[1].key, "note");
  const cf_ts_table* lim = cf_ts_table_get(&s, "limit_kW");
  ASSERT_NE(lim, nullptr);
  EXPECT_EQ(lim->rank, 0);
  EXPECT_EQ(lim->values[0], 60.5);
  EXPECT_EQ(cf_ts_table_get(&s, "soc_pct"), nullptr);  // an axis, not a table
  ASSERT_NE(cf_ts_scale_get(&s, "soc_pct"), nullptr);
  EXPECT_STREQ(cf_ts_scale_get(&s, "soc_pct")->unit, "%");
}

// The content hash: matching (0), absent and allowed (1, the note), absent
// (-1), edited (-1): the words calforge and calforge-rt both print.
TEST(TableSetH5, HashCheckHasThreeOutcomes) {
  TempDir dir;
  const fs::path p = dir.path() / "demo.h5";
  cf::write_h5(p, demo());
  char msg[512];
  {
    Read r(p);
    ASSERT_EQ(r.rc, 0) << r.msg;
    EXPECT_EQ(cf_h5_set_check_hash(&r.f.sets[0], 0, msg, sizeof msg), 0) << msg;
    EXPECT_STREQ(msg, "");
    // A value changed in memory is a table the hash no longer covers.
    r.f.sets[0].tables[0].values[0] = 1.5;
    EXPECT_EQ(cf_h5_set_check_hash(&r.f.sets[0], 1, msg, sizeof msg), -1);
    EXPECT_NE(std::string(msg).find("table set demo: content_sha256 "), std::string::npos) << msg;
    EXPECT_NE(std::string(msg).find("does not match the tables read (file edited or corrupted)"), std::string::npos);
  }
  {
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t g = H5Gopen2(f, "demo", H5P_DEFAULT);
    ASSERT_GE(H5Adelete(g, "content_sha256"), 0);
    H5Gclose(g);
    H5Fclose(f);
  }
  Read r(p);
  ASSERT_EQ(r.rc, 0) << r.msg;
  EXPECT_EQ(cf_h5_set_check_hash(&r.f.sets[0], 1, msg, sizeof msg), 1);
  EXPECT_STREQ(msg, "table set demo has no content_sha256: read unchecked (--allow-unhashed)");
  EXPECT_EQ(cf_h5_set_check_hash(&r.f.sets[0], 0, msg, sizeof msg), -1);
  EXPECT_NE(std::string(msg).find("table set demo has no content_sha256 attribute"), std::string::npos) << msg;
}

TEST(TableSetH5, FileProblemsAreOneLineWithoutTheFileName) {
  TempDir dir;
  const fs::path text = dir.path() / "text.h5";
  cf::test::write_text(text, "not an HDF5 file\n");
  Read a(text);
  EXPECT_EQ(a.rc, -1);
  EXPECT_STREQ(a.msg, "not an HDF5 file or truncated (no HDF5 signature found)");
  EXPECT_EQ(a.f.nsets, 0u);
  const fs::path empty = dir.path() / "empty.h5";
  H5Fclose(H5Fcreate(empty.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  Read b(empty);
  EXPECT_EQ(b.rc, -1);
  EXPECT_STREQ(b.msg, "no table sets in file (expected one group per table set)");
  Read c(dir.path() / "absent.h5");
  EXPECT_EQ(c.rc, -1);
  EXPECT_EQ(std::string(c.msg).find(dir.path().string()), std::string::npos) << c.msg;
  EXPECT_NE(std::string(c.msg).find("cannot open file"), std::string::npos) << c.msg;
}

}  // namespace
