// calforge cycle info, run as the real binary.
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace {

using cf::test::run_calforge;
using cf::test::shell_quote;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(CliCycle, InfoJsonFtp75) {
  const auto r = run_calforge("cycle info ftp75 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // the whole stdout is one object
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.at("cycle"), "ftp75");
  EXPECT_DOUBLE_EQ(j.at("duration_s").get<double>(), 1874.0);
  CF_EXPECT_CLOSE(j.at("distance_km").get<double>(), 17.77, 0.01);
  EXPECT_EQ(j.at("stops").get<int>(), 22);
  EXPECT_EQ(j.at("samples").get<int>(), 1875);
  for (const char* key : {"file", "max_speed_kmh", "mean_speed_kmh", "mean_moving_speed_kmh",
                          "idle_time_s", "max_accel_mps2", "max_decel_mps2"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CliCycle, InfoPlain) {
  const auto r = run_calforge("cycle info ece15");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ece15"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("195.0 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1.0146 km"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("50.00 km/h"), std::string::npos) << r.out;
}

TEST(CliCycle, InfoOfAFile) {
  cf::test::TempDir dir;
  const auto file = dir / "mine.csv";
  cf::test::write_text(file, "time_s,speed_kmh,grade_pct\n0,0,1\n10,36,1\n20,0,1\n");
  const auto r = run_calforge("cycle info " + shell_quote(file.string()) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("cycle"), "mine");
  EXPECT_EQ(j.at("file"), file.generic_string());
  CF_EXPECT_CLOSE(j.at("distance_km").get<double>(), 0.1, 1e-12);
  EXPECT_EQ(j.at("stops").get<int>(), 1);
}

TEST(CliCycle, BadFileListsEveryProblem) {
  cf::test::TempDir dir;
  const auto file = dir / "bad.csv";
  cf::test::write_text(file, "time_s,speed_kmh\n0,-1\n2,x\n1,0\n");
  const auto r = run_calforge("cycle info " + shell_quote(file.string()) + " --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  const auto lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 3u) << r.err;
  const std::string f = file.generic_string();
  EXPECT_NE(lines[0].find(f + ":2:3: speed_kmh = -1"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find(f + ":3:3: speed_kmh: \"x\" is not a number"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find(f + ":4:1: time_s = 1"), std::string::npos) << lines[2];
}

TEST(CliCycle, UnknownNameIsAUserError) {
  const auto r = run_calforge("cycle info no_such_cycle_xyz");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("no_such_cycle_xyz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ftp75"), std::string::npos) << r.err;
}

TEST(CliCycle, MissingArgumentIsAUserError) {
  EXPECT_EQ(run_calforge("cycle info").exit_code, 1);
  EXPECT_EQ(run_calforge("cycle").exit_code, 1);
}

}  // namespace
