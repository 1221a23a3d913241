// The equivalent-consumption minimisation strategy (ECMS, issue 6): at each
// step the generator power P of least
//     fuel_rate(P) + s * P_chem(P_m - P)
// over the admissible powers (off, or power_min .. power_max in steps of
// ecms.power_step_kW), where P_chem = V_oc * I is the battery's chemical power
// for the terminal power P_ba = P_m - P (Rint current; > 0 discharge, so
// charging earns a credit) and s (g/J) is the equivalence factor. Powers that
// need more than the battery's discharge limit are not admissible; charge
// beyond its charge limit is valued at the limit (the rest is cut, as the
// simulator does). A myopic ECMS would start and stop the generator at every
// brake; each start costs genset.start_fuel_g, so a switch (a start, or a stop,
// which implies a later start) is charged start_fuel_g / switch_horizon_s in
// the step's cost. And s is scaled by (1 + soc_gain x^3), x = (window middle -
// SOC) / half-window clamped to +-1, so SOC stays near the window's middle
// while the bisection on s makes the run charge-sustaining.
// Ties go to the lower power (off first): deterministic.
//
// s is found by bisection so that the run is charge-sustaining: SOC_end(s)
// rises with s; the bracket [0, s_hi] is widened until SOC_end(s_hi) >= SOC_0,
// then halved until SOC_end is within ecms.soc_tolerance_pct of SOC_0 or
// ecms.iterations_max runs; the reported run is the one at the bracket's upper
// end (SOC_end >= SOC_0). ECMS runs through the simulator with the real
// generator (lag, rate limit, start fuel): it is a causal strategy given s.
#pragma once

#include <vector>

#include "ems/simulator.hpp"

namespace cf {

struct EcmsSettings {
  double power_step_W = 100.0;
  double soc_tolerance = 1e-4;  // fraction (0.01 %)
  int iterations_max = 60;
  double switch_horizon_s = 30;  // a switch's start fuel is spread over this time
  double soc_gain = 1;           // s x (1 + gain x^3), x = (mid - SOC) / half-window, clamped to +-1
};

struct EcmsStrategy {
  const ScooterBattery* battery = nullptr;
  double s_g_per_J = 0;
  double cap_per_dt = 0, half_inv_r = 0;
  double switch_g_per_s = 0;  // start fuel / horizon: the cost of a start, and of a stop (it implies a restart)
  double soc_mid = 0.65, soc_half = 0.15, soc_gain = 0;
  std::vector<double> power_W, fuel_g_per_s;  // candidates, off (0) first
  GensetCommand operator()(const StrategyInput& in);
};
EcmsStrategy make_ecms_strategy(const ScooterModel& m, double dt_s, double s_g_per_J, const EcmsSettings& set);

struct EcmsResult {
  double s_g_per_J = 0;  // the equivalence factor found
  int iterations = 0;    // simulations run by the search
  EmsResult run;         // strategy "ecms"
};
// Throws UserError if no s in [0, 1e3 x the best point's g/J] sustains the charge.
EcmsResult run_ecms(const ScooterModel& m, const EmsDemandProfile& prof, double soc0, const EcmsSettings& set,
                    EmsTrace* trace = nullptr);

}  // namespace cf
