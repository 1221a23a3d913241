// The stateful fuzzy energy manager `fuzzy_state` (SPEC C.2, issue 20): the
// generator's on/off state g is a third input. Two zero-order Sugeno systems
// of the paper's structure (ems/fuzzy.hpp), one used while the generator is
// off and one while it runs, each asking for a battery power P_ba(SOC, P_m),
// so for a generator power P_re = P_m - P_ba, and a state machine:
//
//   off: start when the off-system asks for P_re >= p_start_kW;
//   on:  run at the on-system's P_re (the plant clamps it into [P_min, P_max])
//        and stop when it asks for P_re < p_stop_kW, once the generator has
//        run min_on_time_s since its start.
//
// Design choice: the two systems SHARE their membership functions (the 7 SOC
// sets, the 6 P_m sets and the 13 output singletons) and differ in their two
// 42-rule tables and the thresholds. Why: (1) the hysteresis an optimum needs
// (long on/off episodes) is carried by the two tables and the start / stop
// thresholds, not by where the sets sit; (2) one partition makes the system
// one fuzzy engine with a third input g (FLL/FIS, ems/fuzzy_state_io.hpp) and
// two maps on the same axes in every ECU export, exactly; (3) the tuner's
// continuous vector stays that of the memoryless system (26 values) plus the
// 3 thresholds, and the discrete pass has 84 consequents. The runtime
// (cf_fuzzy_state.h) would take separate partitions too: it binds two maps.
//
// The map form is the C runtime's cf_fuzzy_state (the ECU's code: two exact
// bilinear maps plus the state machine); the rule form below evaluates the
// 84 rules and runs the same state machine, and a test proves they agree to
// 1e-12 along whole runs.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "cf_fuzzy_state.h"
#include "core/table_set.hpp"
#include "ems/fuzzy.hpp"
#include "ems/strategies.hpp"

namespace cf {

struct FuzzyStateSystem {
  std::array<double, kFuzzySocSets> soc_peaks_pct{};
  std::array<double, kFuzzyPmSets> pm_peaks_kW{};
  std::array<double, kFuzzyOutputs> singletons_kW{};
  std::array<int, kFuzzyRules> rules_off{}, rules_on{};  // rules_x[s * 6 + p] in 0 .. 12
  double p_start_kW = 0;     // start when the off-system asks for P_re >= this, kW
  double p_stop_kW = 0;      // stop when the on-system asks for P_re < this, kW
  double min_on_time_s = 0;  // the generator runs at least this long once started, s (>= 0)

  // The hand-built default of calib/scooter_rex.toml [fuzzy_state] (the
  // config states it in full; this is its schema's default).
  static FuzzyStateSystem hand_default();

  // The memoryless system used in state g (false: off, true: running).
  FuzzySystem engine(bool running) const;

  // Every reason this is not a valid system (each engine's check, the
  // thresholds finite, min_on_time_s finite and >= 0), each at `where`.
  std::vector<Problem> check(const std::string& where) const;
};

// The state machine's memory and one decision, in the rule form (84 rules,
// product inference, centre average): what cf_fuzzy_state_step computes
// from the maps. p_re_kW: the request (0 when the decision is off).
struct FuzzyStateDecision {
  bool on = false;
  double on_time_s = 0;
  double p_re_kW = 0;
};
FuzzyStateDecision fuzzy_state_step_rules(const FuzzyStateSystem& f, bool on, double on_time_s, double soc_pct,
                                          double pm_kW, double dt_s);

// Adds the calibration to a TableSet (the scooter's and the tuned system's,
// so the HDF5 file calforge-rt reads, the C header, DCM, A2L, CDFX and CSV
// carry it): fuzzy_state_{off,on}_battery_power_kW, each the exact bilinear
// map of its 42 rules on fuzzy_state_soc_pct x fuzzy_state_motor_power_kW
// (ECU tables), fuzzy_state_{off,on}_rule_consequent,
// fuzzy_state_singletons_kW, and the ECU scalars fuzzy_state_p_start_kW,
// fuzzy_state_p_stop_kW, fuzzy_state_min_on_time_s.
void add_fuzzy_state_tables(TableSet& s, const FuzzyStateSystem& z);

// The runtime's calibration struct bound from f (throws UserError if
// !f.check("").empty() or the runtime refuses it).
cf_fuzzy_state fuzzy_state_runtime(const FuzzyStateSystem& f);

// The strategy the simulator runs: the ECU's cf_fuzzy_state_step per step,
// the request in W, on/off from the state machine (the plant clamps the
// power into the generator's range while it is on).
struct FuzzyStateStrategy {
  cf_fuzzy_state sys{};
  cf_fuzzy_state_mem mem{};
  double dt_s = 1;
  FuzzyStateStrategy() = default;
  FuzzyStateStrategy(const FuzzyStateSystem& f, double dt) : sys(fuzzy_state_runtime(f)), dt_s(dt) { reset(); }
  void reset() { cf_fuzzy_state_reset(&mem, 0); }  // every run starts with the generator off
  GensetCommand operator()(const StrategyInput& in) {
    double p_re_kW = 0;
    cf_fuzzy_state_step(&sys, &mem, 100.0 * in.soc, 0.001 * in.p_motor_W, dt_s, &p_re_kW);
    return {mem.on != 0, 1000.0 * p_re_kW};
  }
};

}  // namespace cf
