/* calforge plant kernels: the scooter's engine-generator (range extender)
 * over a step (SPEC B.1, B.5), for the C++ models (models/genset.hpp), the
 * scooter simulator and calforge-rt's scooter mode.
 *
 * Off: 0 W. On: an electrical output in [power_min, power_max]. A start gives
 * power_min for its first step (and costs start_fuel_g, counted by the
 * ledger, plant_scooter_bus.h); when running, the output follows the clamped
 * command through a first-order lag (share 1 - exp(-dt / tau) per step, 1
 * when tau = 0) and a rate limit (W/s, 0: none). The fuel rate over the
 * electrical output is a curve looked up by the caller.
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_GENSET_H
#define PLANT_GENSET_H

#include <math.h>

typedef struct {
  double power_min_W, power_max_W; /* electrical, when on: 0 < min < max */
  double rate_limit_W_per_s;       /* >= 0, 0: no limit */
  double time_constant_s;          /* >= 0, 0: no lag */
  double start_fuel_g;             /* >= 0, per start */
  double efficiency;               /* (0, 1]: generator + DC/DC, shaft -> bus */
} plant_genset;

typedef struct {
  int on;
  double power_W; /* electrical output over the last step */
} plant_genset_state;

/* The command for a requested electrical power p_W (W): off below
 * power_min, else on at p_W capped at power_max (the genset kernel clamps
 * the rest). The follower and fuzzy managers ask this way. */
static inline plant_genset_state plant_genset_request(double p_W, double power_min_W, double power_max_W) {
  plant_genset_state c;
  c.on = p_W < power_min_W ? 0 : 1;
  c.power_W = !c.on ? 0.0 : (p_W > power_max_W ? power_max_W : p_W);
  return c;
}

/* The lag's share per step of dt (s): 1 - exp(-dt / tau), or 1 when tau = 0. */
static inline double plant_genset_lag_factor(double time_constant_s, double dt_s) {
  return time_constant_s > 0 ? 1.0 - exp(-dt_s / time_constant_s) : 1.0;
}

/* The output over the next step for command (cmd_on, cmd_W; cmd_W is
 * clamped into the range and ignored when off): off -> 0; a start ->
 * power_min; on -> the lagged, rate-limited move toward the command. */
static inline plant_genset_state plant_genset_step(const plant_genset *g, plant_genset_state s, int cmd_on,
                                                   double cmd_W, double dt_s, double lag_factor) {
  plant_genset_state n;
  double target, d, p;
  n.on = cmd_on ? 1 : 0;
  if (!cmd_on) {
    n.power_W = 0.0;
    return n;
  }
  if (!s.on) {
    n.power_W = g->power_min_W;
    return n;
  }
  target = cmd_W < g->power_min_W ? g->power_min_W : cmd_W;
  if (target > g->power_max_W) target = g->power_max_W;
  d = (target - s.power_W) * lag_factor;
  if (g->rate_limit_W_per_s > 0) {
    const double lim = g->rate_limit_W_per_s * dt_s;
    d = d > lim ? lim : (d < -lim ? -lim : d);
  }
  p = s.power_W + d;
  n.power_W = p < g->power_min_W ? g->power_min_W : (p > g->power_max_W ? g->power_max_W : p);
  return n;
}

/* The ideal generator (the DP's): the clamped command from the first step
 * on, no lag, rate limit or start ramp. */
static inline plant_genset_state plant_genset_ideal_step(const plant_genset *g, int cmd_on, double cmd_W) {
  plant_genset_state n;
  n.on = cmd_on ? 1 : 0;
  n.power_W = !cmd_on ? 0.0
                      : (cmd_W < g->power_min_W ? g->power_min_W : (cmd_W > g->power_max_W ? g->power_max_W : cmd_W));
  return n;
}

#endif /* PLANT_GENSET_H */
