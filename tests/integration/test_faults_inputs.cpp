// Faults of issue 22 in the inputs: a table file without its content hash (or
// with a hash its tables do not match) is refused by validate, export and
// calforge-rt, --allow-unhashed accepts it saying so; a symbolic link loop is
// named; a too long cycle blames the cycle, not a --dt nobody gave; a run
// over the memory bound is refused at once; ems tune checks --out first.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <chrono>
#include <fstream>

#include "integration/faults_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;
using test::run_calforge;
using test::shell_quote;

// ev_thesis.h5 as `regen build` writes it (tables/*.h5 are not committed),
// built once; the folder also holds the .dcm that `export` should remake.
const fs::path& built_h5() {
  static test::TempDir dir;
  static const fs::path f = [] {
    const auto r = run_calforge("regen build --config " + shell_quote((test::calib_dir() / "ev_thesis.toml").string()) +
                                " --out " + shell_quote(dir.path().string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const auto x = run_calforge("export --in " + shell_quote((dir / "ev_thesis.h5").string()) + " --format dcm --out " +
                                shell_quote((dir / "ev_thesis.dcm").string()));
    EXPECT_EQ(x.exit_code, 0) << x.err;
    return dir / "ev_thesis.h5";
  }();
  return f;
}

// A copy of ev_thesis.h5 with its content hash deleted and/or one value of
// the regen table changed (HDF5 recomputes the Fletcher-32 checksums: only the
// content hash can tell).
fs::path edited_copy(const test::TempDir& dir, bool drop_hash, bool change_value) {
  const fs::path f = dir / "ev_thesis.h5";
  fs::copy_file(built_h5(), f);
  const hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  EXPECT_GE(file, 0);
  const hid_t g = H5Gopen2(file, "ev_thesis", H5P_DEFAULT);
  if (drop_hash) EXPECT_GE(H5Adelete(g, "content_sha256"), 0);
  if (change_value) {
    const hid_t ds = H5Dopen2(g, "regen_torque_opt_Nm", H5P_DEFAULT);
    const hid_t space = H5Dget_space(ds);
    std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    EXPECT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    v[v.size() / 2] += 1.0;
    EXPECT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    H5Sclose(space);
    H5Dclose(ds);
  }
  H5Gclose(g);
  H5Fclose(file);
  return f;
}

const std::string kNoHash = "table set ev_thesis has no content_sha256 attribute";

TEST(FaultsInputs, TableFileWithoutHashIsRefusedByValidateAndExport) {
  test::TempDir d;
  const fs::path f = edited_copy(d, true, true);
  auto r = run_calforge("validate " + shell_quote(f.string()));
  EXPECT_EQ(r.exit_code, 1) << r.out;  // was: "ok ... checksums verified"
  EXPECT_EQ(test::count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(f.generic_string() + ": " + kNoHash), std::string::npos) << r.err;
  r = run_calforge("export --in " + shell_quote(f.string()) + " --format dcm --out " + shell_quote((d / "x.dcm").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(kNoHash), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "x.dcm"));
}

TEST(FaultsInputs, AllowUnhashedAcceptsAForeignFileSayingSo) {
  test::TempDir d;
  const fs::path f = edited_copy(d, true, false);
  const std::string note = f.generic_string() + ": table set ev_thesis has no content_sha256: read unchecked (--allow-unhashed)";
  auto r = run_calforge("validate --allow-unhashed " + shell_quote(f.string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(note), std::string::npos) << r.err;
  r = run_calforge("export --allow-unhashed --in " + shell_quote(f.string()) + " --format dcm --out " +
                   shell_quote((d / "x.dcm").string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(note), std::string::npos) << r.err;
  // The DCM of the hashed file, byte for byte: dropping the hash changed no table.
  EXPECT_EQ(test::read_text(d / "x.dcm"), test::read_text(built_h5().parent_path() / "ev_thesis.dcm"));
}

#ifdef CF_CALFORGE_RT_EXE
test::RunResult run_rt_on(const fs::path& tables) {
  return test::run_shell(std::string("'") + CF_CALFORGE_RT_EXE + "' --tables " + shell_quote(tables.string()) +
                         " --cycle " + shell_quote((test::calib_dir() / "cycles" / "ece15.csv").string()));
}

TEST(FaultsInputs, CalforgeRtRefusesAMissingOrMismatchedHash) {
  {
    test::TempDir d;
    const auto r = run_rt_on(edited_copy(d, true, true));
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.err.find(kNoHash), std::string::npos) << r.err;
  }
  {
    test::TempDir d;
    const auto r = run_rt_on(edited_copy(d, false, true));  // hash kept, a value changed: was accepted
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.err.find("does not match the tables read (file edited or corrupted)"), std::string::npos) << r.err;
  }
  const auto r = run_rt_on(built_h5());  // the file as calforge wrote it passes (the scooter's: test_calforge_rt_scooter)
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(FaultsInputs, CalforgeRtAllowUnhashedReadsAForeignFileSayingSo) {
  test::TempDir d;
  const fs::path f = edited_copy(d, true, false);  // hash removed, tables as written
  const auto refused = run_rt_on(f);
  EXPECT_EQ(refused.exit_code, 1) << refused.out;
  const auto r = test::run_shell(std::string("'") + CF_CALFORGE_RT_EXE + "' --allow-unhashed --json --tables " +
                                 shell_quote(f.string()) + " --cycle " +
                                 shell_quote((test::calib_dir() / "cycles" / "ece15.csv").string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(f.generic_string() + ": table set ev_thesis has no content_sha256: read unchecked (--allow-unhashed)"),
            std::string::npos)
      << r.err;
  // The same run as on the hashed file: dropping the hash changed no table.
  const auto ref = test::run_shell(std::string("'") + CF_CALFORGE_RT_EXE + "' --json --tables " +
                                   shell_quote(built_h5().string()) + " --cycle " +
                                   shell_quote((test::calib_dir() / "cycles" / "ece15.csv").string()));
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  EXPECT_EQ(r.out, ref.out);
  // A hash that does not match is refused all the same.
  test::TempDir d2;
  const auto m = test::run_shell(std::string("'") + CF_CALFORGE_RT_EXE + "' --allow-unhashed --tables " +
                                 shell_quote(edited_copy(d2, false, true).string()) + " --cycle " +
                                 shell_quote((test::calib_dir() / "cycles" / "ece15.csv").string()));
  EXPECT_EQ(m.exit_code, 1) << m.out;
  EXPECT_NE(m.err.find("does not match the tables read"), std::string::npos) << m.err;
}
#endif

TEST(FaultsInputs, SymlinkLoopIsNamedAsSuch) {
  test::TempDir d;
  fs::create_symlink(d / "b.h5", d / "a.h5");
  fs::create_symlink(d / "a.h5", d / "b.h5");
  for (const std::string& args : {"validate " + shell_quote((d / "a.h5").string()),
                                  "regen build --out " + shell_quote((d / "o").string()) + " --config " +
                                      shell_quote((d / "a.h5").string())}) {
    const auto r = run_calforge(args);
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_NE(r.err.find("a.h5: symbolic link loop (too many levels of symbolic links)"), std::string::npos)
        << args << ": " << r.err;
  }
}

TEST(FaultsInputs, TooLongCycleBlamesTheCycleWhenDtWasNotGiven) {
  test::TempDir d;
  const fs::path csv = d / "long.csv";
  test::write_text(csv, "time_s,speed_kmh\n0,0\n100000000,0\n200000000,0\n");  // 2e8 s at rest
  const std::string base = "ev simulate --config " + shell_quote((test::calib_dir() / "ev_thesis.toml").string()) +
                           " --tables " + shell_quote(built_h5().string()) +
                           " --cycle " + shell_quote(csv.string()) + " --braking active";
  auto r = run_calforge(base);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.find("error: --dt"), std::string::npos) << r.err;  // was: "error: --dt: dt = 0.01 s: more than 1e8 steps"
  EXPECT_NE(r.err.find("error: --cycle " + csv.string() + ": 3 rows over "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("(simulation.dt_s of ev_thesis.toml)"), std::string::npos) << r.err;
  r = run_calforge(base + " --dt 0.5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(" s at dt = 0.5 s (--dt) give 400000000 steps: more than the limit of "),
            std::string::npos)
      << r.err;
}

TEST(FaultsInputs, RunOverTheMemoryBoundIsRefusedAtOnce) {
  const std::string cfg = shell_quote((test::calib_dir() / "scooter_rex.toml").string());
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run_calforge("ems simulate --config " + cfg +
                        " --strategy thermostat --cycle ece15 --repeat 400000 --max-memory-GB 4");
  EXPECT_EQ(r.exit_code, 1) << r.err;  // was std::bad_alloc, exit 2, after 15-22 s
  EXPECT_EQ(test::count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("error: --repeat: 400000 x ece15 at dt 1 s needs about "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("over the bound of 4 GB (--max-memory-GB)"), std::string::npos) << r.err;
  r = run_calforge("ems simulate --config " + cfg + " --strategy dp --cycle ece15 --repeat 100000 --max-memory-GB 12");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("DP cost-to-go tables (2 x "), std::string::npos) << r.err;
  // The default bound (half the available memory) refuses the ~1 TB DP too.
  r = run_calforge("ems simulate --config " + cfg + " --strategy dp --cycle ece15 --repeat 1000000");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("(half the available memory; --max-memory-GB sets it)"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  // Under the bound the run goes on.
  r = run_calforge("ems simulate --config " + cfg + " --strategy thermostat --cycle ece15 --max-memory-GB 0.1");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run_calforge("ems simulate --config " + cfg + " --strategy thermostat --cycle ece15 --max-memory-GB 0");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--max-memory-GB"), std::string::npos) << r.err;
}

TEST(FaultsInputs, EmsTuneChecksOutFirst) {
  test::TempDir d;
  test::write_text(d / "file", "x");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_calforge("ems tune --config " + shell_quote((test::calib_dir() / "scooter_rex.toml").string()) +
                              " --out " + shell_quote((d / "file").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("output folder is not a folder"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));  // was 40-80 s of tuning first
}

}  // namespace
}  // namespace cf
