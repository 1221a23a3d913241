/* calforge runtime: the body of the brake-blending step (cf_regen_blend.h) as
 * static inline functions, for callers that run it once per simulation step
 * and want it inlined: the offline simulator (src/ev/ev_sim.cpp) and
 * calforge-rt (src/rt/rt_sim.c) include this header; cf_regen_blend.c wraps
 * the same functions as cf_blend_step and cf_blend_friction_force. One body,
 * so an inlined step is the ECU's step: same inputs, same outputs, bit for
 * bit.
 *
 * Plain C99 (also valid C++). Units and rules: cf_regen_blend.h.
 */
#ifndef CF_REGEN_BLEND_STEP_H
#define CF_REGEN_BLEND_STEP_H

#include <stddef.h>

#include "cf_locate.h"
#include "cf_regen_blend.h"

/* Samples that arrive up to this fraction of a period early count as on
 * time: a period summed from steps (20 x 0.01 s) misses 0.2 s by rounding,
 * by ~1e-16 relative in double and ~1e-6 in float. */
#if defined(CF_REAL_DOUBLE)
#define CF_BLEND_SAMPLE_SLACK_ 1e-9
#else
#define CF_BLEND_SAMPLE_SLACK_ CF_REAL_C(1e-5)
#endif

static inline cf_real cf_blend_min_(cf_real a, cf_real b) { return a < b ? a : b; }
static inline cf_real cf_blend_max_(cf_real a, cf_real b) { return a > b ? a : b; }

/* Friction force of the (scaled) curve at a pedal position, clamped to the
 * capacity; 0 for a NULL or malformed parameter struct. */
static inline cf_real cf_blend_friction_curve_inline(const cf_blend_params *p, cf_real pedal) {
  cf_real t;
  size_t i;
  size_t i1;
  if (p == NULL || p->curve_n < 1 || p->curve_n > CF_BLEND_CURVE_MAX) return CF_REAL_C(0.0); /* never out of bounds */
  i = cf_locate_scan(p->curve_pedal, NULL, p->curve_n, pedal, &t);
  i1 = (p->curve_n > 1) ? (i + 1) : i; /* one point: t = 0 on it */
  /* cf_lerp is exact at t = 0 and 1: beyond the curve, its end points */
  return cf_blend_min_(cf_lerp(p->curve_force_N[i], p->curve_force_N[i1], t), p->friction_capacity_N);
}

/* cf_blend_step (cf_regen_blend.h): one call per control step. */
static inline int cf_blend_step_inline(const cf_blend_params *p, cf_blend_state *s, const cf_blend_input *in,
                                        cf_blend_output *out) {
  cf_real f_mech_pedal, regen_wanted_N, limit_Nm, wanted_Nm, applied, since;
  int sample;
  if (out == NULL) return CF_BLEND_ENULL;
  out->regen_torque_Nm = CF_REAL_C(0.0);
  out->regen_force_N = CF_REAL_C(0.0);
  out->friction_force_N = CF_REAL_C(0.0);
  out->request_Nm = CF_REAL_C(0.0);
  out->sampled_now = 0;
  if (p == NULL || s == NULL || in == NULL) return CF_BLEND_ENULL;
  /* One range test each; NaN fails every comparison and CF_REAL_MAX excludes
   * +inf, so each is "finite and in range" in two comparisons. */
  if (!((in->pedal >= CF_REAL_C(0.0)) && (in->pedal <= CF_REAL_C(1.0)))) return CF_BLEND_EBADINPUT;
  if (!((in->brake_force_cmd_N >= CF_REAL_C(0.0)) && (in->brake_force_cmd_N <= CF_REAL_MAX))) return CF_BLEND_EBADINPUT;
  if (!((in->regen_torque_max_Nm >= CF_REAL_C(0.0)) && (in->regen_torque_max_Nm <= CF_REAL_MAX))) return CF_BLEND_EBADINPUT;
  if (!((in->dt_s > CF_REAL_C(0.0)) && (in->dt_s <= CF_REAL_MAX))) return CF_BLEND_EBADINPUT;

  /* What the driver's demand asks of the motor now (N*m), per strategy:
   * passive curve: what the demand asks above the pedal's friction force;
   * passive share: the fixed share BPR_p of the demand; active: all of it. */
  f_mech_pedal = CF_REAL_C(0.0);
  if (p->strategy == CF_BRAKING_ACTIVE) {
    regen_wanted_N = in->brake_force_cmd_N;
  } else if (p->passive_model == CF_PASSIVE_CURVE) {
    f_mech_pedal = cf_blend_friction_curve_inline(p, in->pedal);
    regen_wanted_N = cf_blend_max_(CF_REAL_C(0.0), in->brake_force_cmd_N - f_mech_pedal);
  } else {
    regen_wanted_N = p->passive_regen_share * in->brake_force_cmd_N;
  }
  limit_Nm = in->regen_torque_max_Nm;
  wanted_Nm = cf_blend_min_(regen_wanted_N / p->force_per_torque, limit_Nm);

  /* Zero-order hold: sample when a period has passed (the first call always). */
  since = s->since_sample_s + in->dt_s;
  sample = ((s->sampled == 0) || (since >= (p->sample_time_s * (CF_REAL_C(1.0) - CF_BLEND_SAMPLE_SLACK_)))) ? 1 : 0;
  if (sample != 0) {
    const cf_real prev = s->applied_Nm;
    const cf_real lim = p->torque_rate_limit_Nm;
    cf_real held;
    if (s->sampled == 0) {
      since = CF_REAL_C(0.0);
    } else {
      since -= p->sample_time_s;
    }
    if ((since >= p->sample_time_s) || (since < CF_REAL_C(0.0))) {
      since = CF_REAL_C(0.0); /* dt longer than a period */
    }
    if (((wanted_Nm - prev) < lim) && ((prev - wanted_Nm) < lim)) {
      held = wanted_Nm;
    } else if (wanted_Nm > prev) {
      held = prev + lim;
    } else {
      held = prev - lim;
    }
    s->held_Nm = held;
    s->sampled = 1;
    out->sampled_now = 1;
  }
  s->since_sample_s = since;
  out->request_Nm = wanted_Nm;

  /* Never apply more than the table or the driver allows at this instant. */
  applied = cf_blend_max_(CF_REAL_C(0.0), cf_blend_min_(s->held_Nm, wanted_Nm));
  s->applied_Nm = applied;
  out->regen_torque_Nm = applied;
  out->regen_force_N = applied * p->force_per_torque;
  if ((p->strategy == CF_BRAKING_PASSIVE) && (p->passive_model == CF_PASSIVE_CURVE)) {
    out->friction_force_N = f_mech_pedal;
  } else { /* friction makes up what the motor does not give */
    out->friction_force_N =
        cf_blend_min_(cf_blend_max_(CF_REAL_C(0.0), in->brake_force_cmd_N - out->regen_force_N), p->friction_capacity_N);
  }
  return CF_BLEND_OK;
}

#endif /* CF_REGEN_BLEND_STEP_H */
