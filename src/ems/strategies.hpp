// Energy-management strategies of the scooter (SPEC B.3): each turns the state
// at the start of a step (SOC, the traction drive's electrical power P_m, the
// generator's state) into a generator command. Small value types with a
// call operator, so the simulator loop inlines them; the tuner, DP and ECMS of
// issue 6 add their own beside these.
#pragma once

#include <string>
#include <vector>

#include "ems/fuzzy.hpp"
#include "models/genset.hpp"

namespace cf {

struct StrategyInput {
  double soc = 0;        // fraction, at the start of the step
  double p_motor_W = 0;  // electrical demand of the traction drive (< 0: regeneration available)
  GensetState genset;    // output over the previous step
};

// Every strategy: the causal ones, the tuned fuzzy systems (need
// ScooterModel::tuned_fuzzy / tuned_fuzzy_state), and the two benchmarks of issue 6: ECMS
// (ems/ecms.hpp) and the DP optimum (ems/dp.hpp, a non-causal lower bound).
enum class StrategyKind { electric, thermostat, follower, fuzzy, tuned, fuzzy_state, tuned_state, ecms, dp };
// "electric", "thermostat", "follower", "fuzzy", "tuned", "fuzzy_state" (ems/fuzzy_state.hpp), "tuned_state"
// (the tuned stateful system, ScooterModel::tuned_fuzzy_state), "ecms", "dp"
const std::vector<std::string>& strategy_names();
std::string strategy_name(StrategyKind k);
StrategyKind parse_strategy(const std::string& name);  // throws UserError (where "--strategy")

// Battery only: the generator never runs.
struct ElectricStrategy {
  GensetCommand operator()(const StrategyInput&) { return {false, 0.0}; }
};

// Constant power with hysteresis: on when SOC < soc_low, off when SOC > soc_high,
// unchanged in between (SPEC B.3.1).
struct ThermostatStrategy {
  double soc_low = 0.5, soc_high = 0.8, power_W = 0;
  bool on = false;  // the hysteresis state
  void reset(double soc0) { on = soc0 < soc_low; }
  GensetCommand operator()(const StrategyInput& in) {
    if (in.soc < soc_low) on = true;
    else if (in.soc > soc_high) on = false;
    return {on, power_W};
  }
};

// Power follower (SPEC B.3.2): P_re = P_m + P_corr, with the correction as the
// paper's text describes it, steering SOC to the middle of the window:
//   P_corr = P_chg,max * clamp(((hi + lo)/2 - SOC) / ((hi - lo)/2), -1, 1)
// (> 0 below the middle, < 0 above); below P_re,min the generator is off.
struct FollowerStrategy {
  double soc_low = 0.5, soc_high = 0.8, correction_max_W = 0, power_min_W = 0, power_max_W = 0;
  double correction_W(double soc) const {
    double x = (0.5 * (soc_high + soc_low) - soc) / (0.5 * (soc_high - soc_low));
    x = x < -1 ? -1 : (x > 1 ? 1 : x);
    return correction_max_W * x;
  }
  GensetCommand operator()(const StrategyInput& in) {
    const plant_genset_state c = plant_genset_request(in.p_motor_W + correction_W(in.soc), power_min_W, power_max_W);
    return {c.on != 0, c.power_W};
  }
};

// The paper's fuzzy manager (SPEC B.3.3): P_ba = F(SOC %, P_m kW) from the
// 7 x 6 map (identical to the 42-rule form), P_re = P_m - P_ba, clamped to the
// generator's range, off below its minimum.
struct FuzzyStrategy {
  FuzzyMap map;
  double power_min_W = 0, power_max_W = 0;
  GensetCommand operator()(const StrategyInput& in) {
    const double p_ba_W = 1000.0 * map.evaluate(100.0 * in.soc, 0.001 * in.p_motor_W);
    const plant_genset_state c = plant_genset_request(in.p_motor_W - p_ba_W, power_min_W, power_max_W);
    return {c.on != 0, c.power_W};
  }
};

}  // namespace cf
