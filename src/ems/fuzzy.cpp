#include "ems/fuzzy.hpp"

#include <cmath>

#include "core/format.hpp"

namespace cf {

const std::array<const char*, kFuzzySocSets> kFuzzySocSetNames = {"ON", "TW", "TH", "FO", "FI", "SI", "SE"};
const std::array<const char*, kFuzzyOutputs> kFuzzyOutputNames = {"NLS", "NVS", "NSM", "NMD", "NLM", "NBG", "ZE",
                                                                   "PBG", "PLM", "PMD", "PSM", "PVS", "PLS"};

int FuzzySystem::default_rule(int s, int p) {
  // SPEC B.5, the revised default rule base (both shipped configs): offsets
  // from ZE (offset k -> P_ba = k kW with the default singletons), rows SOC
  // set ON .. SE, columns P_m set 0 .. 5 kW. Reconstructed from what the
  // paper's text says its rules do: the battery is charged below 50 % SOC and
  // discharges above 80 %; at low demand the generator's surplus charges it;
  // at high demand both sources supply; the battery current stays small.
  static const int kOffset[kFuzzySocSets][kFuzzyPmSets] = {
      {-4, -4, -4, -3, -3, -3},  // ON (0 %)
      {-3, -3, -3, -2, -2, -2},  // TW (16.7 %)
      {-2, -2, -2, -1, -1, -1},  // TH (33.3 %)
      {-1, -1, -1, 0, 0, 0},     // FO (50 %)
      {0, 0, 0, 1, 1, 1},        // FI (66.7 %)
      {0, 1, 1, 2, 2, 2},        // SI (83.3 %)
      {1, 2, 3, 4, 5, 5},        // SE (100 %)
  };
  return kOffset[s][p] + 6;
}

FuzzySystem FuzzySystem::paper_default() {
  FuzzySystem f;
  for (std::size_t i = 0; i < kFuzzySocSets; ++i) f.soc_peaks_pct[i] = 100.0 * static_cast<double>(i) / 6.0;
  for (std::size_t i = 0; i < kFuzzyPmSets; ++i) f.pm_peaks_kW[i] = static_cast<double>(i);
  for (std::size_t i = 0; i < kFuzzyOutputs; ++i) f.singletons_kW[i] = static_cast<double>(i) - 6.0;
  for (int s = 0; s < 7; ++s)
    for (int p = 0; p < 6; ++p) f.rules[static_cast<std::size_t>(s * 6 + p)] = default_rule(s, p);
  return f;
}

namespace {
template <std::size_t N>
void check_increasing(const std::array<double, N>& v, const std::string& what, const std::string& where,
                      std::vector<Problem>& out) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) out.push_back({where, what + "[" + std::to_string(i) + "] = " + num(v[i]) + ": must be finite"});
    else if (i > 0 && !(v[i] > v[i - 1]))
      out.push_back({where, what + "[" + std::to_string(i) + "] = " + num(v[i], 10) +
                                ": must be greater than the previous value " + num(v[i - 1], 10) +
                                " (set centres strictly increasing)"});
  }
}
}  // namespace

std::vector<Problem> FuzzySystem::check(const std::string& where) const {
  std::vector<Problem> out;
  check_increasing(soc_peaks_pct, "fuzzy.soc_peaks_pct", where, out);
  check_increasing(pm_peaks_kW, "fuzzy.pm_peaks_kW", where, out);
  check_increasing(singletons_kW, "fuzzy.singletons_kW", where, out);
  for (std::size_t j = 0; j < kFuzzyRules; ++j)
    if (rules[j] < 0 || rules[j] >= static_cast<int>(kFuzzyOutputs))
      out.push_back({where, "fuzzy.rules[" + std::to_string(j / kFuzzyPmSets) + "][" + std::to_string(j % kFuzzyPmSets) +
                                "] = " + std::to_string(rules[j]) + ": must be an output index in 0 .. 12"});
  return out;
}

double strong_partition_membership(const double* c, std::size_t n, std::size_t i, double x) {
  x = x < c[0] ? c[0] : (x > c[n - 1] ? c[n - 1] : x);
  if (x == c[i]) return 1.0;
  if (x < c[i]) {
    if (i == 0) return 1.0;  // left shoulder (unreachable after clamping, kept for clarity)
    return x > c[i - 1] ? (x - c[i - 1]) / (c[i] - c[i - 1]) : 0.0;
  }
  if (i == n - 1) return 1.0;  // right shoulder
  return x < c[i + 1] ? (c[i + 1] - x) / (c[i + 1] - c[i]) : 0.0;
}

double FuzzySystem::evaluate_rules(double soc_pct, double pm_kW) const {
  std::array<double, kFuzzySocSets> ms;
  std::array<double, kFuzzyPmSets> mp;
  for (std::size_t i = 0; i < kFuzzySocSets; ++i)
    ms[i] = strong_partition_membership(soc_peaks_pct.data(), kFuzzySocSets, i, soc_pct);
  for (std::size_t i = 0; i < kFuzzyPmSets; ++i)
    mp[i] = strong_partition_membership(pm_peaks_kW.data(), kFuzzyPmSets, i, pm_kW);
  double num_ = 0.0, den = 0.0;
  for (std::size_t j = 0; j < kFuzzyRules; ++j) {  // rule j: IF SOC is A_s AND P_m is A_p THEN P_ba is B_r
    const double w = ms[j / kFuzzyPmSets] * mp[j % kFuzzyPmSets];
    num_ += w * singletons_kW[static_cast<std::size_t>(rules[j])];
    den += w;
  }
  return num_ / den;  // den = 1 up to rounding: a strong partition always fires some rule
}

FuzzyMap::FuzzyMap(const FuzzySystem& f) {
  auto problems = f.check("fuzzy system");
  if (!problems.empty()) throw UserError(problems);
  const std::array<double, kFuzzyRules> z = f.map_kW();
  const int rc = cf_fuzzy_map_bind(&map_, f.soc_peaks_pct.data(), f.pm_peaks_kW.data(), z.data());
  if (rc != CF_OK) throw UserError("fuzzy system", std::string("cf_fuzzy_map_bind: ") + cf_strerror(rc));
}

}  // namespace cf
