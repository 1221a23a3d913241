// FLL / FIS exports of the fuzzy system: exact read-back of our FLL, the
// reader's errors, the FIS structure, the tuned TableSet; and, when the
// Debian `fuzzylite` program is installed, fuzzylite itself evaluates the
// exported FLL on a 41 x 31 grid and must match us to 1e-6.
#include "ems/fuzzy_io.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "core/hdf5_io.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

FuzzySystem moved_system(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.2, 1.8);
  FuzzySystem f = FuzzySystem::paper_default();
  double x = 0.3;
  for (auto& c : f.soc_peaks_pct) c = (x += 13.7 * u(rng));
  x = -0.7;
  for (auto& c : f.pm_peaks_kW) c = (x += u(rng) / 3.0);
  x = -7.1;
  for (auto& c : f.singletons_kW) c = (x += u(rng) / 7.0);
  return f;
}

void expect_same(const FuzzySystem& a, const FuzzySystem& b) {
  EXPECT_EQ(a.soc_peaks_pct, b.soc_peaks_pct);
  EXPECT_EQ(a.pm_peaks_kW, b.pm_peaks_kW);
  EXPECT_EQ(a.singletons_kW, b.singletons_kW);
  EXPECT_EQ(a.rules, b.rules);
}

TEST(FuzzyIo, ExactNumbersReadBack) {
  for (double v : {0.1, 1.0 / 3.0, 16.666666666666668, -6.0, 1e-300, 5.54321098765432e3})
    EXPECT_EQ(std::strtod(exact_number(v).c_str(), nullptr), v) << exact_number(v);
  EXPECT_EQ(exact_number(0.5), "0.5");
}

TEST(FuzzyIo, FllRoundTripIsExact) {
  for (const FuzzySystem& f : {FuzzySystem::paper_default(), moved_system(1), moved_system(2)}) {
    const std::string text = fuzzy_to_fll(f, "t");
    expect_same(fuzzy_from_fll(text, "t.fll"), f);
    EXPECT_EQ(fuzzy_to_fll(fuzzy_from_fll(text, "t.fll"), "t"), text);  // byte-identical re-export
  }
}

TEST(FuzzyIo, FllStructure) {
  const std::string t = fuzzy_to_fll(FuzzySystem::paper_default(), "scooter");
  EXPECT_NE(t.find("Engine: scooter\n"), std::string::npos);
  EXPECT_NE(t.find("  term: ON Triangle 0 0 16.666666666666668\n"), std::string::npos) << t;
  EXPECT_NE(t.find("  term: SE Triangle 83.33333333333333 100 100\n"), std::string::npos) << t;
  EXPECT_NE(t.find("  lock-range: true\n"), std::string::npos);
  EXPECT_NE(t.find("  defuzzifier: WeightedAverage TakagiSugeno\n"), std::string::npos);
  EXPECT_NE(t.find("  rule: if SOC is FO and Pm is P3 then Pba is ZE\n"), std::string::npos);
  std::size_t rules = 0;
  for (std::size_t p = t.find("rule: "); p != std::string::npos; p = t.find("rule: ", p + 1)) ++rules;
  EXPECT_EQ(rules, 42u);
}

TEST(FuzzyIo, FllReaderNamesEveryProblem) {
  std::string t = fuzzy_to_fll(FuzzySystem::paper_default(), "t");
  // Drop one rule, break a partition, corrupt a constant.
  auto replace = [&](const std::string& a, const std::string& b) {
    const auto p = t.find(a);
    ASSERT_NE(p, std::string::npos) << a;
    t.replace(p, a.size(), b);
  };
  replace("  rule: if SOC is ON and Pm is P0 then Pba is NSM\n", "");  // SPEC B.5 table: -4 kW
  replace("term: TW Triangle 0 16.666666666666668 33.333333333333336", "term: TW Triangle 1 16.666666666666668 33.333333333333336");
  replace("term: PLS Constant 6", "term: PLS Constant six");
  try {
    fuzzy_from_fll(t, "bad.fll");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("rule for (ON, P0): missing"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.fll:"), std::string::npos) << m;
    EXPECT_NE(m.find("Constant <number>"), std::string::npos) << m;
  }
  std::string t2 = fuzzy_to_fll(FuzzySystem::paper_default(), "t");
  const auto p = t2.find("term: TW Triangle 0 ");
  t2.replace(p, std::string("term: TW Triangle 0 ").size(), "term: TW Triangle 1 ");
  try {
    fuzzy_from_fll(t2, "p.fll");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("strong partition"), std::string::npos) << e.what();
  }
}

// The stateful FLL reads back exactly (a tuned_state system of
// `calforge run` is reused from it), the thresholds from the description;
// the memoryless reader refuses it and the stateful reader names a missing
// rule of either table and a description without the state machine.
TEST(FuzzyIo, FuzzyStateFllRoundTripIsExactAndTheReaderIsStrict) {
  FuzzyStateSystem z = FuzzyStateSystem::hand_default();
  z.soc_peaks_pct[2] = 1.0 / 3.0 + 49;  // a number with 17 digits
  z.p_start_kW = 2.0046715143861453;
  z.p_stop_kW = 0.07630066592636157;
  z.min_on_time_s = 69.79627712877452;
  z.rules_on[17] = 3;
  const std::string text = fuzzy_state_to_fll(z, "z");
  EXPECT_TRUE(fll_is_stateful(text));
  EXPECT_FALSE(fll_is_stateful(fuzzy_to_fll(FuzzySystem::paper_default(), "f")));
  const FuzzyStateSystem y = fuzzy_state_from_fll(text, "z.fll");
  EXPECT_EQ(y.soc_peaks_pct, z.soc_peaks_pct);
  EXPECT_EQ(y.pm_peaks_kW, z.pm_peaks_kW);
  EXPECT_EQ(y.singletons_kW, z.singletons_kW);
  EXPECT_EQ(y.rules_off, z.rules_off);
  EXPECT_EQ(y.rules_on, z.rules_on);
  EXPECT_EQ(y.p_start_kW, z.p_start_kW);
  EXPECT_EQ(y.p_stop_kW, z.p_stop_kW);
  EXPECT_EQ(y.min_on_time_s, z.min_on_time_s);
  EXPECT_EQ(fuzzy_state_to_fll(y, "z"), text);  // byte-identical re-export
  EXPECT_THROW(fuzzy_from_fll(text, "z.fll"), UserError);
  std::string bad = text;
  const std::string rule = "  rule: if SOC is TW and Pm is P3 and G is on then Pba is PBG\n";
  ASSERT_NE(bad.find(rule), std::string::npos) << text;
  bad.erase(bad.find(rule), rule.size());
  const std::string desc = "start when off and P_re >= ";
  bad.replace(bad.find(desc), desc.size(), "start when P_re >= ");
  try {
    fuzzy_state_from_fll(bad, "bad.fll");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("rule for (TW, P3, on): missing"), std::string::npos) << m;
    EXPECT_NE(m.find("does not state the state machine"), std::string::npos) << m;
  }
}

TEST(FuzzyIo, FisStructure) {
  const std::string t = fuzzy_to_fis(FuzzySystem::paper_default(), "scooter");
  EXPECT_NE(t.find("Type='sugeno'\n"), std::string::npos);
  EXPECT_NE(t.find("NumRules=42\n"), std::string::npos);
  EXPECT_NE(t.find("DefuzzMethod='wtaver'\n"), std::string::npos);
  EXPECT_NE(t.find("MF1='ON':'trimf',[0 0 16.666666666666668]\n"), std::string::npos) << t;
  EXPECT_NE(t.find("MF13='PLS':'constant',[6]\n"), std::string::npos);
  EXPECT_NE(t.find("4 4, 7 (1) : 1\n"), std::string::npos);  // FO, P3 -> ZE (1-based)
}

TEST(FuzzyIo, TunedTableSetReadsBack) {
  const FuzzySystem f = moved_system(4);
  const TableSet s = fuzzy_table_set(f, "scooter_rex_fuzzy", "test", Provenance{});
  s.validate();
  const Table* dense = s.find("fuzzy_battery_power_dense_kW");
  ASSERT_NE(dense, nullptr);
  ASSERT_EQ(dense->values.size(), 101u * 61u);
  const FuzzyMap m(f);
  EXPECT_EQ(dense->values[37 * 61 + 22], m.evaluate(37.0, 0.1 * 22));
  test::TempDir dir;
  const auto file = dir.path() / "f.h5";
  write_h5(file, s);
  expect_same(read_fuzzy_tables(file), f);
  const auto fll = dir.path() / "f.fll";
  std::ofstream(fll) << fuzzy_to_fll(f, "f");
  expect_same(read_fuzzy_tables(fll), f);
}

// The optional oracle: fuzzylite (GPL-3, a separate program; never linked).
TEST(FuzzyIo, FuzzyliteOracleOnA41x31Grid) {
  if (std::system("command -v fuzzylite > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "fuzzylite is not installed (Debian package fuzzylite): oracle skipped";
  for (const FuzzySystem& f : {FuzzySystem::paper_default(), moved_system(9)}) {
    test::TempDir dir;
    const auto fll = dir.path() / "e.fll", in = dir.path() / "in.fld", out = dir.path() / "out.fld";
    std::ofstream(fll) << fuzzy_to_fll(f, "e");
    std::vector<std::pair<double, double>> pts;
    {
      std::ofstream o(in);
      o.precision(17);
      o << "SOC Pm\n";
      for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 30; ++j) {
          const double soc = -5 + 110.0 * i / 40, pm = -1 + 7.0 * j / 30;
          pts.push_back({soc, pm});
          o << soc << " " << pm << "\n";
        }
    }
    const std::string cmd = "fuzzylite -i " + test::shell_quote(fll.string()) + " -of fld -d " +
                            test::shell_quote(in.string()) + " -o " + test::shell_quote(out.string()) +
                            " -decimals 12 > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream r(out);
    std::string line;
    std::getline(r, line);  // header
    const FuzzyMap m(f);
    std::size_t k = 0;
    double worst = 0;
    while (std::getline(r, line) && k < pts.size()) {
      std::istringstream is(line);
      double a, b, y;
      if (!(is >> a >> b >> y)) continue;
      worst = std::max(worst, std::fabs(y - m.evaluate(pts[k].first, pts[k].second)));
      ++k;
    }
    EXPECT_EQ(k, pts.size());
    EXPECT_LE(worst, 1e-6);
  }
}

// The stateful manager's FLL (one engine, third input G): fuzzylite
// evaluates it at G = 0 and G = 1 on the 41 x 31 grid and must give the
// off-map and the on-map of cf_fuzzy_state to 1e-6; the text has 84 rules
// and states the state machine's thresholds; the FIS has 3 inputs.
TEST(FuzzyIo, FuzzyStateFllIsOneEngineWithTheGeneratorStateAndMatchesFuzzylite) {
  const FuzzyStateSystem z = FuzzyStateSystem::hand_default();
  const std::string fll = fuzzy_state_to_fll(z, "s");
  std::size_t rules = 0;
  for (std::size_t p = fll.find("rule: "); p != std::string::npos; p = fll.find("rule: ", p + 1)) ++rules;
  EXPECT_EQ(rules, 84u);
  EXPECT_NE(fll.find("  rule: if SOC is ON and Pm is P0 and G is off then Pba is NLM\n"), std::string::npos) << fll;
  EXPECT_NE(fll.find("  rule: if SOC is SI and Pm is P5 and G is on then Pba is PLS\n"), std::string::npos) << fll;
  EXPECT_NE(fll.find("start when off and P_re >= 1 kW, stop when on and P_re < 1 kW after at least 120 s on"),
            std::string::npos);
  const std::string fis = fuzzy_state_to_fis(z, "s");
  EXPECT_NE(fis.find("NumInputs=3\nNumOutputs=1\nNumRules=84\n"), std::string::npos) << fis;
  EXPECT_NE(fis.find("[Input3]\nName='G'"), std::string::npos);
  if (std::system("command -v fuzzylite > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "fuzzylite is not installed (Debian package fuzzylite): oracle skipped";
  test::TempDir dir;
  const auto file = dir.path() / "s.fll", in = dir.path() / "in.fld", out = dir.path() / "out.fld";
  std::ofstream(file) << fll;
  std::vector<std::array<double, 3>> pts;
  {
    std::ofstream o(in);
    o.precision(17);
    o << "SOC Pm G\n";
    for (int g = 0; g <= 1; ++g)
      for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 30; ++j) {
          const double soc = -5 + 110.0 * i / 40, pm = -1 + 7.0 * j / 30;
          pts.push_back({soc, pm, static_cast<double>(g)});
          o << soc << " " << pm << " " << g << "\n";
        }
  }
  const std::string cmd = "fuzzylite -i " + test::shell_quote(file.string()) + " -of fld -d " +
                          test::shell_quote(in.string()) + " -o " + test::shell_quote(out.string()) +
                          " -decimals 12 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const cf_fuzzy_state rt = fuzzy_state_runtime(z);
  std::ifstream r(out);
  std::string line;
  std::getline(r, line);  // header
  std::size_t k = 0;
  double worst = 0;
  while (std::getline(r, line) && k < pts.size()) {
    std::istringstream is(line);
    double a, b, g, y;
    if (!(is >> a >> b >> g >> y)) continue;
    const cf_fuzzy_map& m = pts[k][2] == 0.0 ? rt.off : rt.on;
    worst = std::max(worst, std::fabs(y - cf_fuzzy_map_eval(&m, pts[k][0], pts[k][1])));
    ++k;
  }
  EXPECT_EQ(k, pts.size());
  EXPECT_LE(worst, 1e-6);
}

}  // namespace
}  // namespace cf
