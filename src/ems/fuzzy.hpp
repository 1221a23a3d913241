// The paper's fuzzy energy manager as a small reusable type (SPEC B.3, B.5):
// a zero-order Sugeno system with inputs SOC (%) and P_m (kW, the traction
// drive's electrical power) and output P_ba (kW, battery power, > 0 discharge).
//
//   - SOC: 7 triangular sets (ON, TW, TH, FO, FI, SI, SE) with peaks
//     soc_peaks_pct; P_m: 6 triangular sets with peaks pm_peaks_kW. Each set's
//     feet are its neighbours' peaks (a strong partition: memberships sum to
//     1); inputs are clamped to the end peaks, the end sets are shoulders.
//   - 13 output singletons (NLS ... ZE ... PLS), strictly increasing.
//   - 42 rules, one per (SOC set s, P_m set p): rules[s * 6 + p] = index of
//     the output singleton (0 .. 12).
//   - singleton fuzzifier, product inference, centre-average defuzzifier:
//     P_ba = sum_j y_j mu_s(SOC) mu_p(P_m) / sum_j mu_s(SOC) mu_p(P_m)   (eq 15)
//
// Because the partition is strong and every (s, p) has one rule, the system is
// exactly the bilinear interpolation of the 7 x 6 grid of consequents
// singletons[rules[s*6+p]] on the peaks: FuzzyMap. A test proves the rule form
// and the map form agree to 1e-12. The tuner (issue 6) moves peaks and
// singletons and keeps both orders strict; check() says when a system is not
// a valid one.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "cf_fuzzy_map.h"
#include "core/error.hpp"

namespace cf {

inline constexpr std::size_t kFuzzySocSets = 7;
inline constexpr std::size_t kFuzzyPmSets = 6;
inline constexpr std::size_t kFuzzyOutputs = 13;
inline constexpr std::size_t kFuzzyRules = kFuzzySocSets * kFuzzyPmSets;
static_assert(kFuzzySocSets == CF_FUZZY_SOC_SETS && kFuzzyPmSets == CF_FUZZY_PM_SETS, "runtime map shape");

// Set names, for tables and reports.
extern const std::array<const char*, kFuzzySocSets> kFuzzySocSetNames;      // ON .. SE
extern const std::array<const char*, kFuzzyOutputs> kFuzzyOutputNames;      // NLS .. PLS

struct FuzzySystem {
  std::array<double, kFuzzySocSets> soc_peaks_pct{};
  std::array<double, kFuzzyPmSets> pm_peaks_kW{};
  std::array<double, kFuzzyOutputs> singletons_kW{};
  std::array<int, kFuzzyRules> rules{};  // rules[s * 6 + p] in 0 .. 12

  // SPEC B.5: SOC peaks 0, 16.7, ..., 100 %; P_m peaks 0, 1, ..., 5 kW;
  // singletons -6 .. +6 kW; rule (s, p) -> the SPEC B.5 rule table (default_rule).
  static FuzzySystem paper_default();
  // The SPEC B.5 default rule consequent of (s, p) (0 <= s < 7, 0 <= p < 6):
  // the output index 6 + the table's offset from ZE.
  static int default_rule(int s, int p);

  // Every reason this is not a valid system (peaks or singletons not finite
  // and strictly increasing, rule index out of range), each as a Problem at `where`.
  std::vector<Problem> check(const std::string& where) const;

  // Rule form: the 13 memberships, then all 42 rules with product inference
  // and the centre average. soc in %, pm in kW; returns P_ba in kW.
  double evaluate_rules(double soc_pct, double pm_kW) const;

  // The consequent of the rule for (s, p), kW.
  double consequent_kW(std::size_t s, std::size_t p) const {
    return singletons_kW[static_cast<std::size_t>(rules[s * kFuzzyPmSets + p])];
  }
  // All 42 consequents, [s * 6 + p] (kW): the exact bilinear map's values
  // on the set peaks (cf_fuzzy_map.h's layout).
  std::array<double, kFuzzyRules> map_kW() const {
    std::array<double, kFuzzyRules> z{};
    for (std::size_t j = 0; j < kFuzzyRules; ++j) z[j] = singletons_kW[static_cast<std::size_t>(rules[j])];
    return z;
  }
};

// Membership of x in triangular set i of a strong partition with `peaks`
// (x is clamped to [peaks.front(), peaks.back()] first; end sets are shoulders).
double strong_partition_membership(const double* peaks, std::size_t n, std::size_t i, double x);

// The equivalent 7 x 6 bilinear map over (soc_pct, pm_kW), clamped at the
// edges: a thin owner of the C99 runtime's cf_fuzzy_map (src/runtime/
// cf_fuzzy_map.h), so the simulator evaluates exactly the ECU's code.
class FuzzyMap {
 public:
  FuzzyMap() = default;
  explicit FuzzyMap(const FuzzySystem& f);  // throws UserError if !f.check("").empty()
  double evaluate(double soc_pct, double pm_kW) const { return cf_fuzzy_map_eval(&map_, soc_pct, pm_kW); }
  const cf_fuzzy_map& runtime() const { return map_; }

 private:
  cf_fuzzy_map map_{};
};

}  // namespace cf
