#include "ems/fuzzy_state.hpp"

#include <cmath>

#include "core/format.hpp"
#include "ems/fuzzy_io.hpp"

namespace cf {

FuzzyStateSystem FuzzyStateSystem::hand_default() {
  // calib/scooter_rex.toml [fuzzy_state] explains every number. Singletons
  // at half kilowatts so that a row asks for a constant P_re = P_m - P_ba
  // near the optimal line's best point (2.66 kW on scooter_rex).
  FuzzyStateSystem f;
  f.soc_peaks_pct = {0.0, 40.0, 50.0, 52.0, 78.0, 80.0, 100.0};
  f.pm_peaks_kW = {0.0, 1.0, 2.0, 3.0, 4.0, 5.0};
  f.singletons_kW = {-6.0, -5.0, -4.0, -3.0, -2.5, -1.5, -0.5, 0.5, 1.5, 2.5, 3.5, 4.5, 6.0};
  const std::array<int, kFuzzyPmSets> run25 = {4, 5, 6, 7, 8, 9};   // P_re = 2.5 kW
  const std::array<int, kFuzzyPmSets> run15 = {5, 6, 7, 8, 9, 10};  // P_re = 1.5 kW
  const std::array<int, kFuzzyPmSets> rest = {7, 8, 9, 10, 11, 12}; // P_re = -0.5 kW (-1 at 5 kW): off
  const std::array<const std::array<int, kFuzzyPmSets>*, kFuzzySocSets> off = {&run25, &run25, &run25, &rest,
                                                                              &rest,  &rest,  &rest};
  const std::array<const std::array<int, kFuzzyPmSets>*, kFuzzySocSets> on = {&run25, &run25, &run25, &run25,
                                                                             &run15, &rest,  &rest};
  for (std::size_t s = 0; s < kFuzzySocSets; ++s)
    for (std::size_t p = 0; p < kFuzzyPmSets; ++p) {
      f.rules_off[s * kFuzzyPmSets + p] = (*off[s])[p];
      f.rules_on[s * kFuzzyPmSets + p] = (*on[s])[p];
    }
  f.p_start_kW = 1.0;
  f.p_stop_kW = 1.0;
  f.min_on_time_s = 120.0;
  return f;
}

FuzzySystem FuzzyStateSystem::engine(bool running) const {
  FuzzySystem e;
  e.soc_peaks_pct = soc_peaks_pct;
  e.pm_peaks_kW = pm_peaks_kW;
  e.singletons_kW = singletons_kW;
  e.rules = running ? rules_on : rules_off;
  return e;
}

std::vector<Problem> FuzzyStateSystem::check(const std::string& where) const {
  std::vector<Problem> out = engine(false).check(where);
  for (std::size_t j = 0; j < kFuzzyRules; ++j)  // the shared lists were checked with the off engine
    if (rules_on[j] < 0 || rules_on[j] >= static_cast<int>(kFuzzyOutputs))
      out.push_back({where, "fuzzy_state.rules_on[" + std::to_string(j / kFuzzyPmSets) + "][" +
                                std::to_string(j % kFuzzyPmSets) + "] = " + std::to_string(rules_on[j]) +
                                ": must be an output index in 0 .. 12"});
  auto finite = [&](const char* key, double v) {
    if (!std::isfinite(v)) out.push_back({where, std::string("fuzzy_state.") + key + " = " + num(v) + ": must be finite"});
  };
  finite("p_start_kW", p_start_kW);
  finite("p_stop_kW", p_stop_kW);
  if (!(std::isfinite(min_on_time_s) && min_on_time_s >= 0))
    out.push_back({where, "fuzzy_state.min_on_time_s = " + num(min_on_time_s) + ": must be finite and >= 0"});
  return out;
}

FuzzyStateDecision fuzzy_state_step_rules(const FuzzyStateSystem& f, bool on, double on_time_s, double soc_pct,
                                          double pm_kW, double dt_s) {
  // The rules of the present state's table, then the runtime's state machine.
  cf_fuzzy_state_mem g{on ? 1 : 0, on_time_s};
  const double p_re = cf_fuzzy_state_advance(f.p_start_kW, f.p_stop_kW, f.min_on_time_s, &g,
                                             pm_kW - f.engine(on).evaluate_rules(soc_pct, pm_kW), dt_s);
  return {g.on != 0, g.on_time_s, p_re};
}

void add_fuzzy_state_tables(TableSet& s, const FuzzyStateSystem& z) {
  const TableAxis& s_idx = fuzzy_index_axes().soc;
  const TableAxis& p_idx = fuzzy_index_axes().pm;
  const TableAxis& o_idx = fuzzy_index_axes().output;
  auto scalar = [&](const char* n, const char* unit, const char* desc, double v) {
    mark_ecu(s.add_scalar(n, unit, desc, v));
  };
  // The stateful manager (SPEC C.2, ems/fuzzy_state.hpp): its two exact
  // bilinear maps on its own set centres (what cf_fuzzy_state binds), its
  // rule tables and singletons, and the state machine's three scalars.
  const TableAxis zs_ax{"fuzzy_state_soc_pct", "%", "stateful manager: SOC set centres (ON .. SE)",
                        std::vector<double>(z.soc_peaks_pct.begin(), z.soc_peaks_pct.end())};
  const TableAxis zp_ax{"fuzzy_state_motor_power_kW", "kW", "stateful manager: motor electrical power set centres",
                        std::vector<double>(z.pm_peaks_kW.begin(), z.pm_peaks_kW.end())};
  for (const bool running : {false, true}) {
    const FuzzySystem e = z.engine(running);
    const std::array<double, kFuzzyRules> map = e.map_kW();
    std::vector<double> v(map.begin(), map.end()), r(e.rules.begin(), e.rules.end());
    const std::string state = running ? "on" : "off";
    Table& t = s.add("fuzzy_state_" + state + "_battery_power_kW", "kW",
                     "stateful manager, generator " + state + ": battery power P_ba(SOC, P_m), the 42 rules' exact "
                     "bilinear map",
                     {zs_ax, zp_ax}, std::move(v));
    mark_ecu(t);
    t.attributes["sign_convention"] = "> 0 battery discharges; the generator request is P_re = P_m - P_ba";
    t.attributes["interpolation"] = "bilinear, clamped at the edges (identical to the rule form)";
    s.add("fuzzy_state_" + state + "_rule_consequent", "-",
          "stateful manager, generator " + state + ": output singleton index of rule (SOC set, P_m set)",
          {s_idx, p_idx}, std::move(r));
  }
  s.add("fuzzy_state_singletons_kW", "kW", "stateful manager: output singletons NLS .. PLS (battery power)", {o_idx},
        {z.singletons_kW.begin(), z.singletons_kW.end()});
  scalar("fuzzy_state_p_start_kW", "kW", "stateful manager: start when the off-map asks for P_re >= this",
         z.p_start_kW);
  scalar("fuzzy_state_p_stop_kW", "kW", "stateful manager: stop when the on-map asks for P_re < this", z.p_stop_kW);
  scalar("fuzzy_state_min_on_time_s", "s", "stateful manager: minimum generator on-time once started",
         z.min_on_time_s);
}

cf_fuzzy_state fuzzy_state_runtime(const FuzzyStateSystem& f) {
  if (auto problems = f.check("fuzzy_state system"); !problems.empty()) throw UserError(problems);
  const std::array<double, kFuzzyRules> off = f.engine(false).map_kW(), on = f.engine(true).map_kW();
  cf_fuzzy_state rt{};
  const int rc = cf_fuzzy_state_bind(&rt, f.soc_peaks_pct.data(), f.pm_peaks_kW.data(), off.data(), on.data(),
                                     f.p_start_kW, f.p_stop_kW, f.min_on_time_s);
  if (rc != CF_OK) throw UserError("fuzzy_state system", std::string("cf_fuzzy_state_bind: ") + cf_strerror(rc));
  return rt;
}

}  // namespace cf
