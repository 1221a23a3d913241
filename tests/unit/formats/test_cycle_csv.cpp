// The drive-cycle CSV parser that calforge and calforge-rt share
// (src/formats/cycle_csv.h), called directly: what it delivers, what it
// reports and when it stops. The messages' wording is tested through
// calforge's loader (tests/unit/core/test_cycle.cpp) and calforge-rt
// (tests/integration/test_calforge_rt.cpp).
#include "cycle_csv.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

namespace {

struct Got {
  std::vector<std::string> problems;  // "line:col: message"
  std::vector<std::vector<double>> samples;
  int refuse_after = -1;  // refuse the sample with this index (-1: never)
};

long parse(const std::string& text, Got& g) {
  cf_cycle_csv_sink s;
  s.ctx = &g;
  s.problem = [](void* ctx, long line, long col, const char* msg) {
    static_cast<Got*>(ctx)->problems.push_back(std::to_string(line) + ":" + std::to_string(col) + ": " + msg);
  };
  s.sample = [](void* ctx, double t, double v, double a) {
    Got& k = *static_cast<Got*>(ctx);
    if (static_cast<int>(k.samples.size()) == k.refuse_after) return 1;
    k.samples.push_back({t, v, a});
    return 0;
  };
  return cf_cycle_csv_parse(text.data(), text.size(), &s);
}

TEST(CycleCsv, DeliversEverySampleInSi) {
  Got g;
  ASSERT_EQ(parse("\xEF\xBB\xBFtime_s , speed_kmh,grade_pct\r\n0,0,0\r\n +0.5 ,\t36,5\r\n2e0,72,-2.5\n\n \n", g), 0);
  ASSERT_EQ(g.samples.size(), 3u);
  EXPECT_EQ(g.samples[1][0], 0.5);
  EXPECT_DOUBLE_EQ(g.samples[1][1], 10.0);
  EXPECT_DOUBLE_EQ(g.samples[1][2], std::atan(0.05));
  EXPECT_DOUBLE_EQ(g.samples[2][2], std::atan(-0.025));
  // -0 is read as +0 (a cycle's numbers never carry a sign of zero).
  Got z;
  ASSERT_EQ(parse("time_s,speed_kmh\n-0,-0\n1,0\n", z), 0);
  EXPECT_FALSE(std::signbit(z.samples[0][0]));
  EXPECT_FALSE(std::signbit(z.samples[0][1]));
}

TEST(CycleCsv, NumbersAsFromCharsReadsThem) {
  // Subnormals are numbers; below the least subnormal and beyond the largest
  // double are out of range; inf, infinity and nan(...) in any case are
  // numbers that are not finite; '+' once, never twice or before '-'.
  const struct {
    const char* cell;
    const char* problem;  // nullptr: accepted
  } cases[] = {
      {"1e-310", nullptr},      {".5", nullptr},          {"5.", nullptr},     {"+7", nullptr},
      {"1E+02", nullptr},       {"1e-400", "out of the range of a double"},    {"1e999", "out of the range"},
      {"Infinity", "must be finite"}, {"-INF", "must be finite"}, {"nan(0x1)", "must be finite"}, {"nan(", "not a number"},
      {"nan(abc_1)", "must be finite"}, {"infin", "not a number"}, {"++7", "not a number"},
      {"+-7", "not a number"},  {"1e", "not a number"},   {".", "not a number"}, {"0x10", "not a number"},
      {"1 2", "not a number"},  {"", "is empty"},
  };
  for (const auto& c : cases) {
    Got g;
    const long n = parse(std::string("time_s,speed_kmh,grade_pct\n0,0,") + c.cell + "\n1,0,0\n", g);
    if (c.problem == nullptr) {
      EXPECT_EQ(n, 0) << c.cell << (g.problems.empty() ? "" : g.problems[0]);
    } else {
      ASSERT_EQ(n, 1) << c.cell;
      EXPECT_EQ(g.problems[0].rfind("2:5: grade_pct", 0), 0u) << g.problems[0];
      EXPECT_NE(g.problems[0].find(c.problem), std::string::npos) << c.cell << ": " << g.problems[0];
    }
  }
}

// calforge read numbers with std::from_chars before the parser was shared;
// the C parser (strtod behind a from_chars grammar) must accept exactly what
// from_chars accepts whole, with the same value (blanks around a cell are the
// format's, trimmed before either sees the number).
TEST(CycleCsv, AcceptsWhatFromCharsAcceptsWithTheSameValue) {
  const char* cells[] = {"0",     "-0",     "12",    "1.5",     ".25",     "7.",     "1e3",     "1E-3",  "1e+3",
                         "-2.5e-3", "1e-310", "4.9e-324", "2e-324", "1e-400", "1.7976931348623157e308",
                         "1.8e308", "1e", "1e+", "e5", ".", "-", "--1", "1..2", "1.2.3", "0x1p3", "0x10",
                         "inf",   "-Inf",   "INFINITY", "infinit", "nan", "NaN(x_9)", "nan()", "nan(", "nan(-)",
                         "1;",    "١",       "1f",      "1d",     "00012",   "0.000000000000000000001"};
  for (const char* cell : cells) {
    const std::string text = cell;
    double ref = 0.0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), ref);
    const bool whole = r.ptr == text.data() + text.size();
    const bool cpp_ok = whole && r.ec == std::errc() && std::isfinite(ref);
    Got g;
    const long n = parse("time_s,speed_kmh,grade_pct\n0,0,0\n1,0," + text + "\n", g);
    EXPECT_EQ(n == 0, cpp_ok) << "\"" << text << "\": " << (g.problems.empty() ? "" : g.problems[0]);
    if (cpp_ok && n == 0) EXPECT_EQ(g.samples[1][2], std::atan(ref / 100.0)) << text;
    if (!cpp_ok && n == 1) {
      const std::string& m = g.problems[0];
      if (whole && r.ec == std::errc::result_out_of_range) {
        EXPECT_NE(m.find("out of the range of a double"), std::string::npos) << text << ": " << m;
      } else if (whole && r.ec == std::errc()) {
        EXPECT_NE(m.find("must be finite"), std::string::npos) << text << ": " << m;
      } else {
        EXPECT_NE(m.find("is not a number"), std::string::npos) << text << ": " << m;
      }
    }
  }
}

TEST(CycleCsv, ReportsEveryProblemInFileAndColumnOrder) {
  Got g;
  const long n = parse("time_s,speed_kmh\n0,0\n\n\n1,x\n0.5,-1\n1,2,3\n2,1\n", g);
  EXPECT_EQ(n, 6);
  ASSERT_EQ(g.problems.size(), 6u);
  EXPECT_EQ(g.problems[0].rfind("3:1: blank line", 0), 0u);
  EXPECT_EQ(g.problems[1].rfind("4:1: blank line", 0), 0u);
  EXPECT_EQ(g.problems[2].rfind("5:3: speed_kmh: \"x\"", 0), 0u);
  EXPECT_EQ(g.problems[3].rfind("6:1: time_s = 0.5 is not greater than the previous time 1", 0), 0u);
  EXPECT_EQ(g.problems[4].rfind("6:5: speed_kmh = -1", 0), 0u);
  EXPECT_EQ(g.problems[5].rfind("7:5: 3 values: expected 2", 0), 0u);
  // Samples stop at the first problem: only the row before it arrived.
  EXPECT_EQ(g.samples.size(), 1u);
}

TEST(CycleCsv, ABadHeaderStopsTheReading) {
  Got g;
  EXPECT_EQ(parse("time_s,speed_mph\n0,x\n1,y\n", g), 1);
  ASSERT_EQ(g.problems.size(), 1u);
  EXPECT_EQ(g.problems[0].rfind("1:8: header column 2 is \"speed_mph\"", 0), 0u) << g.problems[0];
  EXPECT_TRUE(g.samples.empty());
}

TEST(CycleCsv, ALongCellIsQuotedWhole) {
  const std::string cell(3000, 'z');
  Got g;
  EXPECT_EQ(parse("time_s,speed_kmh\n0,0\n1," + cell + "\n", g), 1);
  ASSERT_EQ(g.problems.size(), 1u);
  EXPECT_NE(g.problems[0].find("\"" + cell + "\" is not a number"), std::string::npos);
}

TEST(CycleCsv, ARefusedSampleStopsTheParse) {
  Got g;
  g.refuse_after = 2;
  EXPECT_EQ(parse("time_s,speed_kmh\n0,0\n1,1\n2,2\n3,x\n", g), -1);
  EXPECT_EQ(g.samples.size(), 2u);
  EXPECT_TRUE(g.problems.empty());  // it stopped before row 5
}

TEST(CycleCsv, EmptyAndShortFiles) {
  Got a, b, c;
  EXPECT_EQ(parse("", a), 1);
  EXPECT_EQ(a.problems[0].rfind("1:1: empty file", 0), 0u);
  EXPECT_EQ(parse("\xEF\xBB\xBF \r\n\t\n", b), 1);
  EXPECT_EQ(b.problems[0].rfind("1:1: empty file", 0), 0u);
  EXPECT_EQ(parse("time_s,speed_kmh\n0,0\n\n", c), 1);
  EXPECT_EQ(c.problems[0], "3:1: end of file after 1 row: a cycle needs at least 2 rows");
}

}  // namespace
