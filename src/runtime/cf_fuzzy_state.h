/* calforge runtime: the scooter's STATEFUL fuzzy energy manager (SPEC C.2,
 * issue 20), the sibling of cf_fuzzy_map.h, as an ECU runs it.
 *
 * A memoryless map P_ba = f(SOC, P_m) can only hold the generator on or
 * switch it at an SOC threshold; the optimum runs it in long on/off episodes.
 * This manager has a third input, the generator's on/off state g, i.e. two
 * zero-order Sugeno systems (two 7 x 6 rule tables) over the same input sets:
 *
 *   g = off: P_re = P_m - F_off(SOC, P_m); start when P_re >= p_start_kW;
 *   g = on:  P_re = P_m - F_on(SOC, P_m);  stop when P_re < p_stop_kW, but
 *            only once the generator has run min_on_time_s since its start.
 *
 * F_off and F_on are each EXACTLY the bilinear map of their 42 rule
 * consequents on the set peaks (cf_fuzzy_map.h says why), so this file binds
 * two cf_fuzzy_map structs on one pair of peak vectors and adds the state
 * machine. calforge's offline simulator (ems/fuzzy_state.hpp) and calforge-rt
 * call this same code, so an offline result is a runtime result.
 *
 * Plain C99, no heap, no globals. The calibration (cf_fuzzy_state) is
 * constant after bind; the state (cf_fuzzy_state_mem) is the caller's, one
 * per generator, set by cf_fuzzy_state_reset and advanced once per control
 * step by cf_fuzzy_state_step.
 *
 * Units: SOC in %, motor electrical power P_m in kW, maps and thresholds in
 * kW (P_ba > 0: the battery discharges; P_re: the generator's electrical
 * output the manager asks for), times in s. The caller clamps the request
 * into the generator's range [P_min, P_max] while it is on.
 *
 * Precision: cf_real throughout, as cf_fuzzy_map (cf_real.h).
 */
#ifndef CF_FUZZY_STATE_H
#define CF_FUZZY_STATE_H

#include "cf_fuzzy_map.h"
#include "cf_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  cf_fuzzy_map off; /* P_ba (kW) used while the generator is off */
  cf_fuzzy_map on;  /* P_ba (kW) used while it runs */
  cf_real p_start_kW;    /* start when the off-map asks for P_re >= this */
  cf_real p_stop_kW;     /* stop when the on-map asks for P_re < this ... */
  cf_real min_on_time_s; /* ... and the generator has run at least this long (>= 0) */
} cf_fuzzy_state;

typedef struct {
  int on;           /* 1: the manager holds the generator on */
  cf_real on_time_s; /* time it has held it on since the start, s */
} cf_fuzzy_state_mem;

/* Checks and copies the 7 SOC peaks (%), the 6 P_m peaks (kW), the two maps
 * of 42 values (kW, layout of cf_fuzzy_map.h) and the three scalars into *s.
 * CF_OK or the first problem's code: CF_ERR_NULL; the peaks' and maps' codes
 * of cf_fuzzy_map_bind (off map checked first); CF_ERR_BADPARAM when a
 * threshold is not finite or min_on_time_s is not finite and >= 0. On error
 * *s is left unchanged. */
int cf_fuzzy_state_bind(cf_fuzzy_state *s, const cf_real *soc_peaks_pct, const cf_real *pm_peaks_kW,
                        const cf_real *off_map_kW, const cf_real *on_map_kW, cf_real p_start_kW, cf_real p_stop_kW,
                        cf_real min_on_time_s);

/* The state machine alone, what cf_fuzzy_state_step does after its map
 * lookup: p_re_kW is the request the map of the present state (g->on) asks
 * for. Off: start when p_re_kW >= p_start_kW. On: stop when p_re_kW <
 * p_stop_kW once g->on_time_s >= min_on_time_s. Advances *g (the on-time
 * counts the step just decided) and returns the request (kW, 0 when the
 * decision is off). No checks: *g valid, the numbers finite, dt_s > 0.
 * calforge's rule-form reference (ems/fuzzy_state.hpp) calls it too, so the
 * state machine is written once. */
cf_real cf_fuzzy_state_advance(cf_real p_start_kW, cf_real p_stop_kW, cf_real min_on_time_s, cf_fuzzy_state_mem *g,
                              cf_real p_re_kW, cf_real dt_s);

/* The state at the start of a run: on (1) or off (0), on for no time yet. */
void cf_fuzzy_state_reset(cf_fuzzy_state_mem *g, int on);

/* One control step of dt_s (> 0) at (soc_pct, pm_kW): decides start / stop,
 * advances *g, and writes the generator request P_re (kW, unclamped; 0 when
 * the decision is off) to *p_re_kW. Returns CF_OK; CF_ERR_NULL; or
 * CF_ERR_BADINPUT when an input is not finite or dt_s is not > 0, in which
 * case *g is unchanged and *p_re_kW is 0. */
int cf_fuzzy_state_step(const cf_fuzzy_state *s, cf_fuzzy_state_mem *g, cf_real soc_pct, cf_real pm_kW, cf_real dt_s,
                        cf_real *p_re_kW);

#ifdef __cplusplus
}
#endif

#endif /* CF_FUZZY_STATE_H */
