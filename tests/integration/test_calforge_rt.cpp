// calforge-rt, the C runtime simulator, against the C++ EV simulator and
// against broken table files.
//
// Cross-check: on FTP-75 and UDDS, both braking strategies, calforge-rt (C
// plant + the runtime's float regen lookup and cf_regen_blend) and
// `calforge ev simulate` (C++ plant) agree on E_reg, E_dis and ERR to 0.1 %
// and print the same JSON keys in the same order. The embedded build (tables
// compiled in from tables/ev_thesis.h and tables/ev_thesis_plant.h, float
// plant) agrees with the file-reading build to 0.1 %.
//
// Bad input: every way a table file can be wrong (missing dataset, wrong
// dims, NaN, a failed Fletcher-32 checksum, an axis not increasing, a unit
// not the runtime's) ends with exit 1, exactly one line on stderr naming the
// file and the dataset, and nothing on stdout.
#include <hdf5.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/hdf5_io.hpp"
#include "support/rt_support.hpp"
#include "support/test_support.hpp"

#ifdef CF_CALFORGE_RT_EXE

namespace {

namespace fs = std::filesystem;
using cf::test::run_calforge;
using cf::test::run_shell;
using cf::test::shell_quote;
using cf::test::TempDir;
using cf::test::run_rt;
using cf::test::cycle_file;
using cf::test::H5Edit;
using cf::test::expect_rejected;
using cf::test::expect_validate_rejects;


// One regen build of ev_thesis for the whole suite (the table file with its plant).
class CalforgeRt : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const auto r = run_calforge("regen build --quiet --config " + shell_quote((cf::test::calib_dir() / "ev_thesis.toml").string()) +
                                " --out " + shell_quote(dir_->path().string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path tables() { return dir_->path() / "ev_thesis.h5"; }
  static TempDir* dir_;
};
TempDir* CalforgeRt::dir_ = nullptr;

nlohmann::ordered_json parse(const cf::test::RunResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::ordered_json::parse(r.out);
}

TEST_F(CalforgeRt, AgreesWithTheCppSimulatorOnFtp75AndUddsBothStrategies) {
  for (const char* cycle : {"ftp75", "udds"}) {
    for (const char* braking : {"active", "passive"}) {
      SCOPED_TRACE(std::string(cycle) + " " + braking);
      const std::string common = " --cycle " + shell_quote(cycle_file(cycle)) + " --braking " + braking + " --json";
      const auto cpp = parse(run_calforge("ev simulate --config " +
                                          shell_quote((cf::test::calib_dir() / "ev_thesis.toml").string()) +
                                          " --tables " + shell_quote(tables().string()) + common));
      const auto rt = parse(run_rt("--tables " + shell_quote(tables().string()) + common));
      // Same keys, same order: a consumer reads either.
      std::vector<std::string> kc, kr;
      for (auto it = cpp.begin(); it != cpp.end(); ++it) kc.push_back(it.key());
      for (auto it = rt.begin(); it != rt.end(); ++it) kr.push_back(it.key());
      EXPECT_EQ(kc, kr);
      EXPECT_EQ(rt["cycle"], cpp["cycle"]);
      EXPECT_EQ(rt["braking"], cpp["braking"]);
      EXPECT_EQ(rt["steps"], cpp["steps"]);
      const double scale = cpp["e_dis_J"].get<double>();  // the yardstick for a zero E_reg
      ASSERT_GT(scale, 1e6);
      for (const char* key : {"e_reg_J", "e_dis_J"}) {
        const double a = rt[key].get<double>(), b = cpp[key].get<double>();
        EXPECT_TRUE(cf::test::IsClose(a, b, 1e-9 * scale, 1e-3)) << key;
      }
      EXPECT_TRUE(cf::test::IsClose(rt["err_pct"].get<double>(), cpp["err_pct"].get<double>(), 1e-9, 1e-3));
      // The rest of the ledger follows the same physics.
      for (const char* key : {"e_traction_J", "e_brake_friction_J", "e_brake_regen_wheel_J", "soc_end_pct",
                              "distance_km", "e_battery_chemical_J"}) {
        EXPECT_TRUE(cf::test::IsClose(rt[key].get<double>(), cpp[key].get<double>(), 1e-9 * scale, 1e-3)) << key;
      }
      EXPECT_LT(rt["energy_balance_rel_error"].get<double>(), 1e-9);
      EXPECT_LT(rt["powertrain_balance_rel_error"].get<double>(), 1e-9);
      EXPECT_TRUE(rt["tracking_ok"].get<bool>());
    }
  }
}

// SPEC A.6's second passive model ("curve", for a measured pedal map), on a
// curve that recovers (half the thesis's forces under a 4000 N demand): the
// model travels in the plant tables, and calforge-rt runs it as the C++ does,
// to every digit of every number both print.
TEST_F(CalforgeRt, AgreesWithTheCppSimulatorInThePassiveCurveModel) {
  TempDir d;
  fs::copy(cf::test::calib_dir(), d.path(), fs::copy_options::recursive);
  const fs::path config = d.path() / "ev_thesis.toml";
  std::string text;
  {
    std::ifstream in(config);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"passive_model = \"share\"", "passive_model = \"curve\""},
                                 {"friction_scale = 1.0", "friction_scale = 0.5"}}) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  std::ofstream(config) << text;
  const auto b = run_calforge("regen build --quiet --config " + shell_quote(config.string()) + " --out " +
                              shell_quote((d.path() / "out").string()));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string t = shell_quote((d.path() / "out" / "ev_thesis.h5").string());
  const std::string common = " --cycle " + shell_quote(cycle_file("udds")) + " --braking passive --json";
  const auto cpp = parse(run_calforge("ev simulate --config " + shell_quote(config.string()) + " --tables " + t + common));
  const auto rt = parse(run_rt("--tables " + t + common));
  EXPECT_GT(cpp["e_reg_J"].get<double>(), 1e4);
  for (auto it = cpp.begin(); it != cpp.end(); ++it) {
    if (!it.value().is_number()) continue;
    ASSERT_TRUE(rt.contains(it.key())) << it.key();
    EXPECT_EQ(rt[it.key()].get<double>(), it.value().get<double>()) << it.key();
  }
}

// Issue 21: a 3-D regen table over battery temperature (ev_realistic's,
// 0/25/41 C) with the pack at 12.5 C, between two planes: calforge-rt looks
// it up trilinearly in single precision (cf_table3) as the ECU would, the
// C++ simulator in double; both give the same run. A pack temperature off
// the table's axis is refused, not clamped.
TEST_F(CalforgeRt, ReadsA3dTableAndLooksItUpAtThePacksTemperature) {
  TempDir d;
  fs::copy(cf::test::calib_dir(), d.path(), fs::copy_options::recursive);
  const fs::path config = d.path() / "ev_realistic.toml";
  std::string text = cf::test::read_text(config);
  const std::string from = "temperature_C = 25.0  ";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "temperature_C = 12.5  ");
  cf::test::write_text(config, text);
  const auto b = run_calforge("regen build --quiet --method grid --config " + shell_quote(config.string()) +
                              " --out " + shell_quote((d.path() / "out").string()));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const fs::path h5 = d.path() / "out" / "ev_realistic.h5";
  for (const char* braking : {"active", "passive"}) {
    SCOPED_TRACE(braking);
    const std::string common = " --cycle " + shell_quote(cycle_file("ftp75")) + " --braking " + braking + " --json";
    const auto cpp = parse(run_calforge("ev simulate --config " + shell_quote(config.string()) + " --tables " +
                                        shell_quote(h5.string()) + common));
    const auto rt = parse(run_rt("--tables " + shell_quote(h5.string()) + common));
    for (const char* key : {"e_reg_J", "e_dis_J", "e_brake_friction_J", "e_brake_regen_wheel_J", "soc_end_pct",
                            "e_battery_chemical_J"})
      EXPECT_TRUE(cf::test::IsClose(rt[key].get<double>(), cpp[key].get<double>(), 1.0, 1e-6)) << key;
  }
  H5Edit(h5).write("plant_battery_temperature_C", {45.0});
  expect_rejected(h5, "plant of ev_realistic: plant_battery_temperature_C = 45 lies outside the regen table's "
                      "battery_temperature_C axis 0 .. 41 C");
}

// Issue 21: a pack that warms up, in calforge-rt as in ev simulate: the pack
// over the data's temperatures and its thermal model travel in the plant
// tables; FTP-75 and UDDS from 0 and 41 C ambient, both strategies, on
// ev_realistic's 3-D tables: every number both print, the heat balance too.
TEST_F(CalforgeRt, AgreesWithTheCppSimulatorOnAPackThatWarms) {
  TempDir d;
  const auto b = run_calforge("regen build --quiet --method grid --config " +
                              shell_quote((cf::test::calib_dir() / "ev_realistic.toml").string()) + " --out " +
                              shell_quote(d.path().string()));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string h5 = shell_quote((d.path() / "ev_realistic.h5").string());
  for (const char* cycle : {"ftp75", "udds"})
    for (const char* ambient : {"0", "41"})
      for (const char* braking : {"active", "passive"}) {
        SCOPED_TRACE(std::string(cycle) + " " + ambient + " C " + braking);
        const std::string common = " --cycle " + shell_quote(cycle_file(cycle)) + " --braking " + braking +
                                   " --thermal on --ambient-C " + ambient + " --json";
        const auto cpp = parse(run_calforge("ev simulate --config " +
                                            shell_quote((cf::test::calib_dir() / "ev_realistic.toml").string()) +
                                            " --tables " + h5 + common));
        const auto rt = parse(run_rt("--tables " + h5 + common));
        ASSERT_TRUE(rt.contains("battery_thermal"));
        for (const auto* obj : {&cpp, &cpp["battery_thermal"]}) {
          const auto& other = obj == &cpp ? rt : rt["battery_thermal"];
          for (auto it = obj->begin(); it != obj->end(); ++it) {
            if (!it.value().is_number()) continue;
            ASSERT_TRUE(other.contains(it.key())) << it.key();
            EXPECT_TRUE(cf::test::IsClose(other[it.key()].get<double>(), it.value().get<double>(), 1e-12, 1e-9))
                << it.key() << ": rt " << other[it.key()] << ", C++ " << it.value();
          }
        }
        EXPECT_GT(rt["battery_thermal"]["temperature_end_C"].get<double>(), std::stod(ambient));
        EXPECT_LT(rt["battery_thermal"]["heat_balance_rel_error"].get<double>(), 1e-6);
      }
  // Bad temperature options: one line, exit 1.
  const std::string ftp = " --cycle " + shell_quote(cycle_file("ftp75"));
  auto r = run_rt("--tables " + h5 + ftp + " --thermal on --battery-temperature-C 50");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--battery-temperature-C: battery temperature 50 C: outside the cell data's 0 .. 41 C"),
            std::string::npos) << r.err;
  r = run_rt("--tables " + h5 + ftp + " --ambient-C 5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("without the thermal model the pack stays at the plant's 25 C"), std::string::npos) << r.err;
  r = run_rt("--tables " + h5 + ftp + " --thermal warm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--thermal = warm: must be on or off"), std::string::npos) << r.err;
}

TEST_F(CalforgeRt, ActiveBrakingRecoversEnergyPassiveLess) {
  const std::string t = "--tables " + shell_quote(tables().string()) + " --cycle " + shell_quote(cycle_file("udds"));
  const auto a = parse(run_rt(t + " --braking active --json"));
  const auto p = parse(run_rt(t + " --braking passive --json"));
  EXPECT_GT(a["e_reg_J"].get<double>(), 1e5);
  EXPECT_GT(a["e_reg_J"].get<double>(), p["e_reg_J"].get<double>());
  // Text report without --json.
  const auto txt = run_rt(t + " --braking active");
  EXPECT_EQ(txt.exit_code, 0) << txt.err;
  EXPECT_NE(txt.out.find("ERR"), std::string::npos);
}

#ifdef CF_CALFORGE_RT_EMBEDDED_EXE
TEST_F(CalforgeRt, EmbeddedBuildAgreesWithTheTableFile) {
  // The committed header tables/ev_thesis.h is the main job's: the same config as the file built here.
  for (const char* braking : {"active", "passive"}) {
    const std::string common = " --cycle " + shell_quote(cycle_file("ftp75")) + " --braking " + braking + " --json";
    const auto file = parse(run_rt("--tables " + shell_quote(tables().string()) + common));
    const auto emb = parse(run_rt(common, CF_CALFORGE_RT_EMBEDDED_EXE));
    const double scale = file["e_dis_J"].get<double>();
    for (const char* key : {"e_reg_J", "e_dis_J", "err_pct", "soc_end_pct"})
      EXPECT_TRUE(cf::test::IsClose(emb[key].get<double>(), file[key].get<double>(), 1e-9 * scale, 1e-3)) << key;
  }
  // The embedded build's tables go through the file build's loader
  // (rt_load_set.c), so it carries the pack over temperature too: its warming
  // run agrees with the file's.
  const std::string warm = " --cycle " + shell_quote(cycle_file("ftp75")) + " --braking active --thermal on --json";
  const auto file = parse(run_rt("--tables " + shell_quote(tables().string()) + warm));
  const auto emb = parse(run_rt(warm, CF_CALFORGE_RT_EMBEDDED_EXE));
  ASSERT_TRUE(emb.contains("battery_thermal"));
  EXPECT_GT(file["battery_thermal"]["temperature_end_C"].get<double>(),
            file["battery_thermal"]["temperature_start_C"].get<double>());
  EXPECT_NEAR(emb["battery_thermal"]["temperature_end_C"].get<double>(),
              file["battery_thermal"]["temperature_end_C"].get<double>(), 1e-4);
  EXPECT_TRUE(cf::test::IsClose(emb["e_reg_J"].get<double>(), file["e_reg_J"].get<double>(),
                                1e-9 * file["e_dis_J"].get<double>(), 1e-3));
  const auto r = run_rt("--tables x.h5 --cycle " + shell_quote(cycle_file("ftp75")), CF_CALFORGE_RT_EMBEDDED_EXE);
  EXPECT_EQ(r.exit_code, 1);
}
#endif

// ---- broken table files -------------------------------------------------------

class CalforgeRtBadTables : public CalforgeRt {
 protected:
  fs::path copy(const std::string& name) {
    const fs::path p = tmp_ / (name + ".h5");
    fs::copy_file(tables(), p);
    return p;
  }
  TempDir tmp_;
};

TEST_F(CalforgeRtBadTables, MissingDataset) {
  const fs::path f = copy("missing");
  H5Edit(f).remove("plant_battery_voc_V");
  expect_rejected(f, "missing dataset ev_thesis/plant_battery_voc_V");
  const fs::path g = copy("missing_regen");
  H5Edit(g).remove("regen_torque_opt_Nm");
  expect_rejected(g, "missing dataset ev_thesis/regen_torque_opt_Nm");
}

// The layout is checked by calforge's reader (formats/h5/table_set_h5.h), in
// calforge's words; the rank the runtime needs, by calforge-rt.
TEST_F(CalforgeRtBadTables, WrongDims) {
  const fs::path f = copy("dims");
  H5Edit(f).replace("regen_torque_opt_Nm", {21, 170}, {"soc_pct", "motor_speed_rpm"});
  expect_rejected(f, "axis ev_thesis/motor_speed_rpm has 171 breakpoints but dimension 1 of "
                     "ev_thesis/regen_torque_opt_Nm has 170 points");
  const fs::path g = copy("rank");
  H5Edit(g).replace("regen_torque_opt_Nm", {171}, {"motor_speed_rpm"});
  expect_rejected(g, "dataset ev_thesis/regen_torque_opt_Nm has rank 1: expected rank 2");
  const fs::path h = copy("no_axes");
  H5Edit(h).replace("regen_torque_opt_Nm", {21, 171});
  expect_rejected(h, "dimension 0 of dataset ev_thesis/regen_torque_opt_Nm has 0 dimension scales attached "
                     "(expected exactly one axis)");
  const fs::path k = copy("other_axis");
  H5Edit(k).replace("regen_torque_opt_Nm", {21, 21}, {"soc_pct", "soc_pct"});
  expect_rejected(k, "regen_torque_opt_Nm has 21 points in dimension 1: its axis motor_speed_rpm has 171");
}

TEST_F(CalforgeRtBadTables, NaNInATableOrTheRegenMap) {
  const fs::path f = copy("nan");
  {
    H5Edit e(f);
    auto v = e.read("regen_torque_opt_Nm");
    v[500] = std::numeric_limits<double>::quiet_NaN();
    e.write("regen_torque_opt_Nm", v);
  }
  expect_rejected(f, "regen_torque_opt_Nm holds nan at index 500: every value must be finite");
  const fs::path g = copy("nan_plant");
  {
    H5Edit e(g);
    auto v = e.read("plant_motor_gen_loss_W");
    v[3] = std::numeric_limits<double>::infinity();
    e.write("plant_motor_gen_loss_W", v);
  }
  expect_rejected(g, "plant_motor_gen_loss_W holds inf at index 3");
  const fs::path h = copy("negative");
  {
    H5Edit e(h);
    auto v = e.read("regen_torque_opt_Nm");
    v[7] = -1.0;
    e.write("regen_torque_opt_Nm", v);
  }
  expect_rejected(h, "regen_torque_opt_Nm holds -1 at index 7");
  // A rule of the runtime's alone (the reader takes a negative number): validate says it too.
  expect_validate_rejects(h, "regen_torque_opt_Nm holds -1 at index 7: a regen torque magnitude must be in 0 .. 3e38 N*m");
}

TEST_F(CalforgeRtBadTables, FailedChecksum) {
  const fs::path f = copy("checksum");
  haddr_t addr;
  {
    H5Edit e(f);
    addr = e.chunk_address("regen_torque_opt_Nm");
  }
  ASSERT_NE(addr, HADDR_UNDEF);
  {
    std::fstream io(f, std::ios::in | std::ios::out | std::ios::binary);
    io.seekg(static_cast<std::streamoff>(addr + 1000));
    char c = 0;
    io.read(&c, 1);
    c = static_cast<char>(c ^ 0x5A);
    io.seekp(static_cast<std::streamoff>(addr + 1000));
    io.write(&c, 1);
  }
  expect_rejected(f, "checksum mismatch in dataset ev_thesis/regen_torque_opt_Nm (file corrupted)");
}

TEST_F(CalforgeRtBadTables, AxisNotIncreasing) {
  const fs::path f = copy("axis");
  {
    H5Edit e(f);
    auto v = e.read("soc_pct");
    std::swap(v[3], v[4]);
    e.write("soc_pct", v);
  }
  expect_rejected(f, "axis ev_thesis/soc_pct is not strictly increasing: [4] = 15 after 20");
  const fs::path g = copy("axis_plant");
  {
    H5Edit e(g);
    auto v = e.read("plant_battery_soc_frac");
    v[1] = v[0];
    e.write("plant_battery_soc_frac", v);
  }
  expect_rejected(g, "axis ev_thesis/plant_battery_soc_frac is not strictly increasing: [1]");
}

TEST_F(CalforgeRtBadTables, UnitNotTheRuntimes) {
  const fs::path f = copy("unit");
  H5Edit(f).set_unit("motor_speed_rpm", "rad/s");
  expect_rejected(f, "ev_thesis/motor_speed_rpm has unit \"rad/s\": calforge-rt expects \"rpm\"");
  const fs::path g = copy("unit_plant");
  H5Edit(g).set_unit("plant_vehicle_mass_kg", "lb");
  expect_rejected(g, "plant_vehicle_mass_kg has unit \"lb\": calforge-rt expects \"kg\"");
  expect_validate_rejects(g, "plant_vehicle_mass_kg has unit \"lb\": calforge-rt expects \"kg\"");
}

// The plant's scalars are checked against the bounds of the table list
// (plant/plant_ev_tables.h), which are the config schema's: gravity 9.7 .. 9.9.
TEST_F(CalforgeRtBadTables, PlantScalarOutsideTheSchemasRange) {
  const fs::path f = copy("gravity");
  H5Edit(f).write("plant_gravity_mps2", {9.6});
  expect_rejected(f, "plant of ev_thesis: plant_gravity_mps2 = 9.6: must be in 9.7 .. 9.9 m/s^2");
  expect_validate_rejects(f, "plant of ev_thesis: plant_gravity_mps2 = 9.6: must be in 9.7 .. 9.9 m/s^2");
  const fs::path g = copy("feed_forward");
  H5Edit(g).write("plant_driver_feed_forward", {0.5});
  expect_rejected(g, "plant of ev_thesis: plant_driver_feed_forward = 0.5: must be 0 or 1");
  expect_validate_rejects(g, "plant of ev_thesis: plant_driver_feed_forward = 0.5: must be 0 or 1");
}

// calforge validate loads a table file's runtime sets with calforge-rt's own
// loader (src/rt_model): a file it passes is one calforge-rt runs, and it
// says which set and kind. A rule only the runtime has (a unit, a plant
// bound, a regen torque >= 0) fails validate as it fails calforge-rt: the
// tests above run both (expect_validate_rejects).
TEST_F(CalforgeRtBadTables, ValidateRunsTheRuntimesLoader) {
  auto r = run_calforge("validate " + shell_quote(tables().string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("checksums verified; calforge-rt runs ev_thesis (EV))"), std::string::npos) << r.out;
  // A file of two sets (as a study writes): each loads, but calforge-rt
  // reads a file of one set, and validate says so.
  cf::TableSet a = cf::read_h5_single(tables()), b = a;
  b.name = "ev_thesis_copy";
  const fs::path two = tmp_ / "two_sets.h5";
  cf::write_h5(two, std::vector<cf::TableSet>{a, b});
  r = run_calforge("validate " + shell_quote(two.string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 table set(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("; calforge-rt's loader takes ev_thesis (EV), ev_thesis_copy (EV) (calforge-rt reads a file "
                       "of one set))"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(run_rt("--tables " + shell_quote(two.string()) + " --cycle " + shell_quote(cycle_file("udds"))).exit_code, 1);
}

TEST_F(CalforgeRtBadTables, NotAFileOrNotHdf5) {
  expect_rejected(tmp_ / "absent.h5", "cannot open the table file");
  cf::test::write_text(tmp_ / "text.h5", "not an HDF5 file\n");
  expect_rejected(tmp_ / "text.h5", "not an HDF5 file or truncated");
  const fs::path t = copy("truncated");
  fs::resize_file(t, fs::file_size(t) / 2);
  const auto r = run_rt("--tables " + shell_quote(t.string()) + " --cycle " + shell_quote(cycle_file("udds")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

// One parser (src/formats/cycle_csv.h) for both programs: a cycle file with
// problems of every kind gets the same lines from calforge-rt as from calforge,
// in the same order, and both list 21 problems at most (the first 20 and a
// count of the rest).
TEST_F(CalforgeRtBadTables, BadCycleGetsCalforgesProblemLines) {
  const auto lines_after = [](const std::string& text, const std::string& prefix) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) {
      if (l.rfind(prefix, 0) == 0) out.push_back(l.substr(prefix.size()));
    }
    return out;
  };
  const auto compare = [&](const std::string& name, const std::string& csv, std::size_t expected) {
    const fs::path f = tmp_ / name;
    cf::test::write_text(f, csv);
    const auto cpp = run_calforge("ev simulate --braking active --config " +
                                  shell_quote((cf::test::calib_dir() / "ev_thesis.toml").string()) + " --cycle " +
                                  shell_quote(f.string()));
    const auto rt = run_rt("--tables " + shell_quote(tables().string()) + " --cycle " + shell_quote(f.string()));
    EXPECT_EQ(cpp.exit_code, 1);
    EXPECT_EQ(rt.exit_code, 1);
    const auto a = lines_after(cpp.err, "error: ");
    const auto b = lines_after(rt.err, "calforge-rt: ");
    EXPECT_EQ(a.size(), expected) << cpp.err;
    EXPECT_EQ(a, b) << cpp.err << "\n---\n" << rt.err;
  };
  compare("mixed.csv", "\xEF\xBB\xBFtime_s,speed_kmh,grade_pct\r\n0,0,0\n1,-3,0\n\n\n1,abc,nan\n3,0\n4,1e999,+2\n5,7 kmh,0\n", 9);
  compare("header.csv", "time_s,speed_mph,slope\n0,0,0\n", 2);
  std::string many = "time_s,speed_kmh\n";
  for (int k = 0; k < 21; ++k) many += std::to_string(k) + ",-1\n";
  compare("twentyone.csv", many, 21);  // 21: every one listed
  many += "21,-1\n";
  compare("twentytwo.csv", many, 21);  // 22: 20 and "... and 2 more problems"
  const auto rt = run_rt("--tables " + shell_quote(tables().string()) + " --cycle " +
                         shell_quote((tmp_ / "twentytwo.csv").string()));
  EXPECT_NE(rt.err.find("twentytwo.csv: ... and 2 more problems"), std::string::npos) << rt.err;
}

TEST_F(CalforgeRtBadTables, BadCycleAndOptions) {
  cf::test::write_text(tmp_ / "neg.csv", "time_s,speed_kmh\n0,0\n1,-3\n2,0\n");
  auto r = run_rt("--tables " + shell_quote(tables().string()) + " --cycle " + shell_quote((tmp_ / "neg.csv").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("neg.csv:3:3: speed_kmh = -3: must be >= 0"), std::string::npos) << r.err;
  cf::test::write_text(tmp_ / "fast.csv", "time_s,speed_kmh\n0,0\n10,300\n20,0\n");
  r = run_rt("--tables " + shell_quote(tables().string()) + " --cycle " + shell_quote((tmp_ / "fast.csv").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("reaches 300 km/h"), std::string::npos) << r.err;
  r = run_rt("--tables " + shell_quote(tables().string()) + " --cycle " + shell_quote(cycle_file("udds")) +
             " --braking sideways");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--braking = sideways: must be active or passive"), std::string::npos) << r.err;
  r = run_rt("--tables " + shell_quote(tables().string()) + " --cycle " + shell_quote(cycle_file("udds")) + " --dt 0");
  EXPECT_EQ(r.exit_code, 1);
  r = run_rt("--cycle " + shell_quote(cycle_file("udds")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--tables FILE.h5 is required"), std::string::npos) << r.err;
  r = run_rt("--tables " + shell_quote(tables().string()) + " --cycle " + shell_quote(cycle_file("udds")) +
             " --repeat 3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--repeat: only for a scooter table file"), std::string::npos) << r.err;
}

}  // namespace

#endif  // CF_CALFORGE_RT_EXE
