// Component loaders: every shipped map loads; broken maps give located errors.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "components/battery_cells.hpp"
#include "components/engine_map.hpp"
#include "components/motor_map.hpp"
#include "core/error.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

std::string errors_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

// A copy of a shipped component file with one textual replacement.
std::filesystem::path mutated(const test::TempDir& dir, const std::string& name, const std::string& from,
                              const std::string& to) {
  std::string text = test::read_text(test::calib_dir() / "components" / name);
  auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  text.replace(pos, from.size(), to);
  auto f = dir / name;
  test::write_text(f, text);
  return f;
}

TEST(ComponentLoaders, ShippedFilesLoad) {
  auto c = load_cell_table(test::calib_dir() / "components/battery_li7_saft6ah.toml");
  EXPECT_EQ(c.soc.size(), 7u);
  EXPECT_EQ(c.temperature_C.size(), 3u);
  EXPECT_DOUBLE_EQ(c.voc_V[1 * 7 + 4], 3.616);  // [25 C][SOC 0.6]
  auto e = load_engine_map(test::calib_dir() / "components/engine_si41_geo1l.toml");
  EXPECT_EQ(e.speed_rad_s.size(), 9u);
  EXPECT_EQ(e.torque_Nm.size(), 12u);
  EXPECT_DOUBLE_EQ(e.fuel_lhv_J_per_g, 42600.0);
  EXPECT_NO_THROW(load_engine_map(test::calib_dir() / "components/engine_insight_1l.toml"));
  auto m = load_motor_map(test::calib_dir() / "components/motor_pm49_honda.toml");
  EXPECT_EQ(m.speed_rad_s.size(), 18u);
  EXPECT_EQ(m.torque_Nm.size(), 20u);
}

TEST(ComponentLoaders, NonIncreasingAxisIsLocated) {
  test::TempDir dir;
  auto f = mutated(dir, "motor_pm49_honda.toml", "speed_rpm = [0.0, 500.0, 1000.0", "speed_rpm = [0.0, 500.0, 400.0");
  std::string e = errors_of([&] { load_motor_map(f); });
  EXPECT_TRUE(std::regex_search(e, std::regex("motor_pm49_honda\\.toml:[0-9]+:[0-9]+: grid\\.speed_rpm"))) << e;
  EXPECT_NE(e.find("strictly increasing"), std::string::npos) << e;
}

TEST(ComponentLoaders, BadValuesAreAllReported) {
  test::TempDir dir;
  auto f = mutated(dir, "motor_pm49_honda.toml", "[0.5417, 0.5609,", "[1.5417, \"x\",");
  std::string e = errors_of([&] { load_motor_map(f); });
  EXPECT_NE(e.find("map.efficiency[0][1] = \"x\": must be a number"), std::string::npos) << e;
  auto g = mutated(dir, "battery_li7_saft6ah.toml", "capacity_Ah = [5.943, 7.035, 7.405]", "capacity_Ah = [5.943, 7.035]");
  e = errors_of([&] { load_cell_table(g); });
  EXPECT_NE(e.find("capacity.capacity_Ah: has 2 values, must have one per temperature breakpoint (3)"),
            std::string::npos)
      << e;
  auto h = mutated(dir, "engine_si41_geo1l.toml", "lhv_J_per_g = 42600.0", "lhv_J_per_g = -1.0");
  e = errors_of([&] { load_engine_map(h); });
  EXPECT_NE(e.find("fuel.lhv_J_per_g = -1: must be > 0"), std::string::npos) << e;
}

TEST(ComponentLoaders, EfficiencyAboveOneIsRejected) {
  test::TempDir dir;
  auto f = mutated(dir, "motor_pm49_honda.toml", "[0.5417, 0.5609,", "[1.5417, 0.5609,");
  std::string e = errors_of([&] { load_motor_map(f); });
  EXPECT_NE(e.find("map.efficiency[0][0] = 1.5417: efficiency must be in (0, 1]"), std::string::npos) << e;
}

TEST(ComponentLoaders, MissingFileAndMissingKey) {
  test::TempDir dir;
  std::string e = errors_of([&] { load_motor_map(dir / "absent.toml"); });
  EXPECT_NE(e.find("absent.toml: file not found"), std::string::npos) << e;
  auto f = mutated(dir, "motor_pm49_honda.toml", "max_gen_torque_Nm =", "max_gen_torque_xx =");
  e = errors_of([&] { load_motor_map(f); });
  EXPECT_NE(e.find("limits.max_gen_torque_Nm: missing required key"), std::string::npos) << e;
}

}  // namespace
}  // namespace cf
