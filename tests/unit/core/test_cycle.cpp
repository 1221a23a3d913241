#include "core/cycle.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/paths.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

using test::TempDir;
using test::write_text;

constexpr double kKmh = 3.6;

// Writes `text` to a cycle file, expects load_cycle_csv to throw UserError and
// returns it (as what() and the problem list).
struct Failure {
  std::string text;
  std::vector<Problem> problems;
};

Failure load_failure(const TempDir& dir, const std::string& text, const std::string& file = "bad.csv") {
  const auto path = dir / file;
  write_text(path, text);
  try {
    load_cycle_csv(path);
  } catch (const UserError& e) {
    return {e.what(), e.problems()};
  }
  ADD_FAILURE() << "no UserError for:\n" << text;
  return {};
}

// The UserError text contains "<file>:<where>: ..." and `value`.
void expect_problem(const TempDir& dir, const std::string& text, const std::string& where,
                    const std::string& value) {
  const Failure f = load_failure(dir, text);
  const std::string loc = (dir / "bad.csv").generic_string() + ":" + where;
  EXPECT_NE(f.text.find(loc + ": "), std::string::npos) << "want " << loc << " in:\n" << f.text;
  EXPECT_NE(f.text.find(value), std::string::npos) << "want " << value << " in:\n" << f.text;
}

// ---- the shipped cycles -------------------------------------------------------

TEST(Cycle, Ftp75MatchesEpa) {
  const Cycle c = load_cycle("ftp75");
  EXPECT_EQ(c.name, "ftp75");
  const CycleStats s = cycle_stats(c);
  EXPECT_DOUBLE_EQ(s.duration_s, 1874.0);
  CF_EXPECT_CLOSE(s.distance_m / 1000.0, 17.77, 0.01);
  EXPECT_EQ(s.stops, 22);
  EXPECT_EQ(s.samples, 1875u);
}

TEST(Cycle, Ece15MatchesR83Table) {
  const Cycle c = load_cycle("ece15");
  const CycleStats s = cycle_stats(c);
  EXPECT_DOUBLE_EQ(s.duration_s, 195.0);
  CF_EXPECT_CLOSE(s.distance_m / 1000.0, 1.0146, 0.00005);
  EXPECT_EQ(s.stops, 3);
  CF_EXPECT_CLOSE(s.max_speed_mps * kKmh, 50.0, 1e-9);
  // R83 Annex 4a, table 1: 60 s idle of 195 s.
  CF_EXPECT_CLOSE(s.idle_time_s, 60.0, 1e-9);
  CF_EXPECT_CLOSE(s.mean_moving_speed_mps, s.distance_m / 135.0, 1e-12);
  for (double g : c.grade_rad) EXPECT_EQ(g, 0.0);
}

struct Published {
  const char* name;
  double duration_s, distance_km, max_kmh, mean_kmh;
  int stops;
};

// calib/cycles/README.md, "Statistics" table (distance to 3 decimals, speeds to 2).
TEST(Cycle, EveryShippedCycleMatchesItsReadmeTable) {
  const Published table[] = {
      {"ftp75", 1874, 17.769, 91.25, 34.14, 22},  {"udds", 1369, 11.990, 91.25, 31.53, 17},
      {"hwfet", 765, 16.507, 96.40, 77.68, 1},    {"us06", 600, 12.888, 129.23, 77.33, 5},
      {"ece15", 195, 1.0146, 50.0, 18.73, 3},     {"eudc", 400, 6.955, 120.0, 62.59, 1},
      {"nedc", 1180, 11.013, 120.0, 33.60, 13},   {"ece_r40", 1170, 6.088, 50.0, 18.73, 18},
      {"wltc3", 1800, 23.266, 131.3, 46.53, 8},   {"wltc3a", 1800, 23.194, 131.3, 46.39, 8},
      {"wmtc", 1800, 28.915, 125.3, 57.83, 11},
  };
  ASSERT_EQ(std::size(table), known_cycle_names().size());
  for (const auto& p : table) {
    SCOPED_TRACE(p.name);
    const CycleStats s = cycle_stats(load_cycle(p.name));
    EXPECT_DOUBLE_EQ(s.duration_s, p.duration_s);
    EXPECT_EQ(s.samples, static_cast<std::size_t>(p.duration_s) + 1);
    // Half a unit of the last digit, plus a hair: ece_r40's 6.0875 km is printed as 6.088.
    CF_EXPECT_CLOSE(s.distance_m / 1000.0, p.distance_km, 0.0005 + 1e-9);
    CF_EXPECT_CLOSE(s.max_speed_mps * kKmh, p.max_kmh, 0.005);
    CF_EXPECT_CLOSE(s.mean_speed_mps * kKmh, p.mean_kmh, 0.005);
    EXPECT_EQ(s.stops, p.stops);
  }
}

TEST(Cycle, NedcIsFourEce15PlusEudc) {
  const Cycle ece = load_cycle("ece15"), eudc = load_cycle("eudc"), nedc = load_cycle("nedc");
  const double d = cycle_stats(repeated(ece, 4)).distance_m + cycle_stats(eudc).distance_m;
  CF_EXPECT_CLOSE_REL(cycle_stats(nedc).distance_m, d, 1e-12);
}

// ---- resolving names and paths ----------------------------------------------

TEST(Cycle, ResolveKnownNameAndPath) {
  EXPECT_EQ(resolve_cycle("wltc3"), calib_dir() / "cycles" / "wltc3.csv");
  TempDir dir;
  const auto file = dir / "mine.csv";
  write_text(file, "time_s,speed_kmh\n0,0\n1,3.6\n");
  EXPECT_EQ(resolve_cycle(file.string()), file);
  const Cycle c = load_cycle(file.string());
  EXPECT_EQ(c.name, "mine");
  EXPECT_DOUBLE_EQ(c.speed_mps[1], 1.0);
}

TEST(Cycle, UnknownNameListsKnownNames) {
  try {
    resolve_cycle("ftp57");
    FAIL() << "no UserError";
  } catch (const UserError& e) {
    const std::string t = e.what();
    EXPECT_NE(t.find("ftp57"), std::string::npos) << t;
    EXPECT_NE(t.find("ftp75, udds, ece15"), std::string::npos) << t;
  }
  TempDir dir;
  EXPECT_THROW(resolve_cycle(dir.path().string()), UserError);  // a folder
  EXPECT_THROW(resolve_cycle(""), UserError);
  EXPECT_THROW(load_cycle((dir / "missing.csv").string()), UserError);
}

// ---- accepted variations --------------------------------------------------------

TEST(Cycle, ReadsGradeCrlfBomBlanksAndTrailingLines) {
  TempDir dir;
  const auto file = dir / "ok.csv";
  write_text(file,
             "\xEF\xBB\xBFtime_s,speed_kmh,grade_pct\r\n"
             "0, 0 ,0\r\n"
             "0.5,+18,5\r\n"
             "2,36e0,-2.5\r\n"
             "\r\n\n");
  const Cycle c = load_cycle_csv(file, "given");
  EXPECT_EQ(c.name, "given");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.time_s, (std::vector<double>{0.0, 0.5, 2.0}));
  EXPECT_DOUBLE_EQ(c.speed_mps[1], 5.0);
  EXPECT_DOUBLE_EQ(c.speed_mps[2], 10.0);
  EXPECT_DOUBLE_EQ(c.grade_rad[1], std::atan(0.05));
  EXPECT_DOUBLE_EQ(c.grade_rad[2], std::atan(-0.025));
}

TEST(Cycle, NoTrailingNewlineIsFine) {
  TempDir dir;
  write_text(dir / "a.csv", "time_s,speed_kmh\n0,0\n1,1");
  EXPECT_EQ(load_cycle_csv(dir / "a.csv").size(), 2u);
}

// ---- rejected input: every problem names file:line:col and the value ---------

TEST(CycleErrors, NegativeSpeed) {
  TempDir dir;
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1,-3\n2,0\n", "3:3", "speed_kmh = -3: must be >= 0");
}

TEST(CycleErrors, TimeNotIncreasing) {
  TempDir dir;
  expect_problem(dir, "time_s,speed_kmh\n0,0\n12,5\n12,6\n", "4:1",
                 "time_s = 12 is not greater than the previous time 12: time must be strictly "
                 "increasing");
  expect_problem(dir, "time_s,speed_kmh\n0,0\n5,5\n4.5,6\n", "4:1", "time_s = 4.5");
}

TEST(CycleErrors, NotANumber) {
  TempDir dir;
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1,abc\n", "3:3", "\"abc\" is not a number");
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1.5x,1\n", "3:1", "\"1.5x\" is not a number");
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1,0x10\n", "3:3", "\"0x10\" is not a number");
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1, \n", "3:3", "speed_kmh is empty");
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1,  7 kmh\n", "3:5", "\"7 kmh\" is not a number");
}

TEST(CycleErrors, NanInfAndOverflow) {
  TempDir dir;
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1,nan\n", "3:3", "speed_kmh = nan: must be finite");
  expect_problem(dir, "time_s,speed_kmh\n0,0\ninf,1\n", "3:1", "time_s = inf: must be finite");
  expect_problem(dir, "time_s,speed_kmh,grade_pct\n0,0,0\n1,1,-NaN\n", "3:5",
                 "grade_pct = -NaN: must be finite");
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1,1e999\n", "3:3", "speed_kmh = 1e999");
}

TEST(CycleErrors, MissingOrWrongHeader) {
  TempDir dir;
  expect_problem(dir, "0,0\n1,2\n", "1:1", "missing header: expected time_s,speed_kmh[,grade_pct]");
  expect_problem(dir, "time_s,speed_mph\n0,0\n1,2\n", "1:8", "\"speed_mph\"");
  expect_problem(dir, "time_s,speed_kmh,slope\n0,0,0\n1,2,0\n", "1:18", "\"slope\"");
  expect_problem(dir, "time_s,speed_kmh,grade_pct,x\n", "1:28", "header has 4 columns");
  expect_problem(dir, "time;speed\n", "1:1", "\"time;speed\"");
}

TEST(CycleErrors, WrongColumnCount) {
  TempDir dir;
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1,2,3\n", "3:5", "3 values: expected 2");
  expect_problem(dir, "time_s,speed_kmh\n0,0\n1\n", "3:2", "1 value: expected 2");
  expect_problem(dir, "time_s,speed_kmh,grade_pct\n0,0,0\n1,2\n", "3:4", "2 values: expected 3");
}

TEST(CycleErrors, EmptyFileAndTooFewRows) {
  TempDir dir;
  expect_problem(dir, "", "1:1", "empty file");
  expect_problem(dir, "\n  \r\n", "1:1", "empty file");
  expect_problem(dir, "time_s,speed_kmh\n", "2:1", "after 0 rows: a cycle needs at least 2 rows");
  expect_problem(dir, "time_s,speed_kmh\n0,0\n", "3:1", "after 1 row: a cycle needs at least 2 rows");
}

TEST(CycleErrors, BlankLineInTheMiddle) {
  TempDir dir;
  expect_problem(dir, "time_s,speed_kmh\n0,0\n\n1,1\n", "3:1", "blank line");
}

TEST(CycleErrors, ReportsEveryProblemOfTheFile) {
  TempDir dir;
  const Failure f = load_failure(dir, "time_s,speed_kmh\n0,0\n1,-3\n1,abc\n3,0\n4,inf\n");
  const std::string file = (dir / "bad.csv").generic_string();
  ASSERT_EQ(f.problems.size(), 4u) << f.text;
  EXPECT_EQ(f.problems[0].where, file + ":3:3");
  EXPECT_NE(f.problems[0].message.find("-3"), std::string::npos);
  EXPECT_EQ(f.problems[1].where, file + ":4:1");  // t = 1 after t = 1
  EXPECT_NE(f.problems[1].message.find("previous time 1"), std::string::npos);
  EXPECT_EQ(f.problems[2].where, file + ":4:3");
  EXPECT_NE(f.problems[2].message.find("\"abc\""), std::string::npos);
  EXPECT_EQ(f.problems[3].where, file + ":6:3");

  const Failure three = load_failure(dir, "time_s,speed_kmh\n0,-1\n2,x\n1,0\n");
  ASSERT_EQ(three.problems.size(), 3u) << three.text;
  EXPECT_NE(three.text.find(file + ":2:3: speed_kmh = -1"), std::string::npos) << three.text;
  EXPECT_NE(three.text.find(file + ":3:3: speed_kmh: \"x\""), std::string::npos) << three.text;
  EXPECT_NE(three.text.find(file + ":4:1: time_s = 1 is not greater than the previous time 2"),
            std::string::npos)
      << three.text;
}

TEST(CycleErrors, LongListIsCapped) {
  TempDir dir;
  std::string text = "time_s,speed_kmh\n";
  for (int i = 0; i < 30; ++i) text += std::to_string(i) + ",-1\n";
  const Failure f = load_failure(dir, text);
  ASSERT_EQ(f.problems.size(), 21u);
  EXPECT_EQ(f.problems.back().message, "... and 10 more problems");
  EXPECT_EQ(f.problems.back().where, (dir / "bad.csv").generic_string());
}

// ---- resampling, repeating, grade ----------------------------------------------

// A piecewise-linear 1 Hz trace, 0..60 s, with uneven speeds and a grade.
Cycle sample_trace() {
  Cycle c;
  c.name = "trace";
  for (int i = 0; i <= 60; ++i) {
    c.time_s.push_back(static_cast<double>(i));
    const double v = (i == 0 || i == 60) ? 0.0 : 10.0 + 7.0 * std::sin(0.37 * i) + 0.013 * i * i;
    c.speed_mps.push_back(v);
    c.grade_rad.push_back(0.01 * std::cos(0.2 * i));
  }
  return c;
}

TEST(CycleResample, KeepsDistanceAndEverySample) {
  const Cycle c = sample_trace();
  const double d = cycle_stats(c).distance_m;
  for (double dt : {0.01, 0.5}) {
    SCOPED_TRACE(dt);
    const Cycle r = resampled(c, dt);
    const auto per_second = static_cast<std::size_t>(std::lround(1.0 / dt));
    ASSERT_EQ(r.size(), 60 * per_second + 1);
    CF_EXPECT_CLOSE_REL(cycle_stats(r).distance_m, d, 1e-9);
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::size_t k = i * per_second;
      EXPECT_EQ(r.time_s[k], c.time_s[i]);
      EXPECT_EQ(r.speed_mps[k], c.speed_mps[i]);
      EXPECT_EQ(r.grade_rad[k], c.grade_rad[i]);
    }
    for (std::size_t k = 1; k < r.size(); ++k) ASSERT_GT(r.time_s[k], r.time_s[k - 1]);
  }
}

TEST(CycleResample, InterpolatesAndStopsAtTheEnd) {
  Cycle c;
  c.time_s = {0.0, 10.0};
  c.speed_mps = {0.0, 10.0};
  c.grade_rad = {0.0, 0.0};
  const Cycle r = resampled(c, 3.0);  // 10 is not a multiple of 3
  EXPECT_EQ(r.time_s, (std::vector<double>{0.0, 3.0, 6.0, 9.0}));
  EXPECT_DOUBLE_EQ(r.speed_mps[1], 3.0);
  const Cycle ece = resampled(load_cycle("ece15"), 0.1);
  EXPECT_EQ(ece.size(), 1951u);
  EXPECT_EQ(ece.time_s.back(), 195.0);
  CF_EXPECT_CLOSE(ece.time_s[1234], 123.4, 1e-12);
}

TEST(CycleResample, RejectsBadStep) {
  const Cycle c = sample_trace();
  EXPECT_THROW(resampled(c, 0.0), UserError);
  EXPECT_THROW(resampled(c, -1.0), UserError);
  EXPECT_THROW(resampled(c, std::nan("")), UserError);
  EXPECT_THROW(resampled(c, INFINITY), UserError);
  EXPECT_THROW(resampled(c, 1e-12), UserError);  // 6e13 samples
}

TEST(CycleRepeat, ThreeEce15) {
  const Cycle c = load_cycle("ece15");
  const Cycle r = repeated(c, 3);
  const CycleStats s1 = cycle_stats(c), s3 = cycle_stats(r);
  EXPECT_DOUBLE_EQ(s3.duration_s, 3 * s1.duration_s);
  CF_EXPECT_CLOSE_REL(s3.distance_m, 3 * s1.distance_m, 1e-12);
  EXPECT_EQ(r.size(), 3u * 195u + 1u);
  EXPECT_EQ(s3.stops, 3 * s1.stops);
  for (std::size_t k = 1; k < r.size(); ++k) ASSERT_GT(r.time_s[k], r.time_s[k - 1]);
  EXPECT_EQ(r.speed_mps[195 + 20], c.speed_mps[20]);
  EXPECT_EQ(r.time_s[2 * 195 + 20], 2 * 195.0 + 20.0);
  EXPECT_EQ(repeated(c, 1).time_s, c.time_s);
  EXPECT_THROW(repeated(c, 0), UserError);
  EXPECT_THROW(repeated(c, -2), UserError);
}

TEST(CycleGrade, ConstantGrade) {
  const Cycle c = load_cycle("ece15");
  const Cycle g = with_grade(c, 5.0);
  ASSERT_EQ(g.grade_rad.size(), c.size());
  for (double a : g.grade_rad) EXPECT_DOUBLE_EQ(a, std::atan(0.05));
  EXPECT_EQ(g.speed_mps, c.speed_mps);
  EXPECT_EQ(g.time_s, c.time_s);
  EXPECT_EQ(c.grade_rad.front(), 0.0);  // the original is untouched
  EXPECT_DOUBLE_EQ(with_grade(c, -100.0).grade_rad[7], -std::numbers::pi / 4);
  EXPECT_THROW(with_grade(c, std::nan("")), UserError);
  // The paper's long run (SPEC B.4): 300 ECE-15 cycles on a 5 % grade.
  const CycleStats s = cycle_stats(with_grade(repeated(c, 300), 5.0));
  CF_EXPECT_CLOSE(s.distance_m / 1000.0, 300 * 1.0146, 0.01);
  EXPECT_DOUBLE_EQ(s.duration_s, 300 * 195.0);
}

// ---- statistics on a hand-made trace --------------------------------------------

TEST(CycleStatsTest, HandMadeTrace) {
  Cycle c;
  // m/s; a crawl (1 -> 0.5 -> 1) is not a stop, the final 0 is.
  c.time_s = {0, 1, 2, 3, 4, 5, 6, 8};
  c.speed_mps = {0, 2, 2, 1, 0.5, 1, 0, 0};
  c.grade_rad.assign(c.time_s.size(), 0.0);
  const CycleStats s = cycle_stats(c);
  EXPECT_DOUBLE_EQ(s.duration_s, 8.0);
  EXPECT_DOUBLE_EQ(s.distance_m, 1.0 + 2.0 + 1.5 + 0.75 + 0.75 + 0.5);
  EXPECT_EQ(s.stops, 1);
  EXPECT_DOUBLE_EQ(s.idle_time_s, 2.0);
  EXPECT_DOUBLE_EQ(s.max_speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(s.max_accel_mps2, 2.0);
  EXPECT_DOUBLE_EQ(s.max_decel_mps2, 1.0);
  EXPECT_DOUBLE_EQ(s.mean_speed_mps, 6.5 / 8.0);
  EXPECT_DOUBLE_EQ(s.mean_moving_speed_mps, 6.5 / 6.0);
  EXPECT_EQ(s.samples, 8u);
}

}  // namespace
}  // namespace cf
