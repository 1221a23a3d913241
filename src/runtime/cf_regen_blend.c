#include "cf_regen_blend.h"

#include <float.h>
#include <math.h>

/* C99's isfinite: a classification macro (no libm call). */
static int cf_finite(double x) { return isfinite(x) ? 1 : 0; }

static double cf_min(double a, double b) { return a < b ? a : b; }
static double cf_max(double a, double b) { return a > b ? a : b; }

/* Samples that arrive up to this fraction of a period early count as on
 * time: a period summed from steps (20 x 0.01 s) misses 0.2 s by rounding. */
#define CF_BLEND_SAMPLE_SLACK 1e-9

double cf_regen_force_per_torque(double gear_ratio, double wheel_radius_m, double efficiency) {
  if (!cf_finite(gear_ratio) || !cf_finite(wheel_radius_m) || !cf_finite(efficiency)) return 0.0;
  if (!(gear_ratio > 0.0) || !(wheel_radius_m > 0.0) || !(efficiency > 0.0) || efficiency > 1.0) return 0.0;
  return gear_ratio / (wheel_radius_m * efficiency);
}

int cf_blend_check_params(const cf_blend_params *p) {
  size_t i;
  if (p == NULL) return CF_BLEND_ENULL;
  if (p->strategy != CF_BRAKING_PASSIVE && p->strategy != CF_BRAKING_ACTIVE) return CF_BLEND_EBADPARAM;
  if (p->curve_n < 2 || p->curve_n > CF_BLEND_CURVE_MAX) return CF_BLEND_EBADPARAM;
  for (i = 0; i < p->curve_n; ++i) {
    if (!cf_finite(p->curve_pedal[i]) || !cf_finite(p->curve_force_N[i])) return CF_BLEND_EBADPARAM;
    if (p->curve_pedal[i] < 0.0 || p->curve_pedal[i] > 1.0 || p->curve_force_N[i] < 0.0) return CF_BLEND_EBADPARAM;
    if (i > 0 && !(p->curve_pedal[i] > p->curve_pedal[i - 1])) return CF_BLEND_EBADPARAM;
  }
  if (!cf_finite(p->friction_capacity_N) || !(p->friction_capacity_N > 0.0)) return CF_BLEND_EBADPARAM;
  if (!cf_finite(p->sample_time_s) || !(p->sample_time_s > 0.0)) return CF_BLEND_EBADPARAM;
  if (!cf_finite(p->torque_rate_limit_Nm) || !(p->torque_rate_limit_Nm > 0.0)) return CF_BLEND_EBADPARAM;
  if (!cf_finite(p->force_per_torque) || !(p->force_per_torque > 0.0)) return CF_BLEND_EBADPARAM;
  return CF_BLEND_OK;
}

void cf_blend_reset(cf_blend_state *s) {
  if (s == NULL) return;
  s->since_sample_s = 0.0;
  s->held_Nm = 0.0;
  s->applied_Nm = 0.0;
  s->sampled = 0;
}

/* The friction curve, static so that the step inlines it. */
static double cf_friction_curve(const cf_blend_params *p, double pedal) {
  size_t i;
  size_t n;
  double f;
  if (p == NULL || p->curve_n < 1 || p->curve_n > CF_BLEND_CURVE_MAX) return 0.0; /* never out of bounds */
  n = p->curve_n;
  if (!(pedal > p->curve_pedal[0])) {
    f = p->curve_force_N[0];
  } else if (pedal >= p->curve_pedal[n - 1]) {
    f = p->curve_force_N[n - 1];
  } else {
    i = 0;
    while (i + 2 < n && pedal >= p->curve_pedal[i + 1]) ++i; /* n <= 16: a scan is cheapest */
    {
      const double t = (pedal - p->curve_pedal[i]) / (p->curve_pedal[i + 1] - p->curve_pedal[i]);
      f = (1.0 - t) * p->curve_force_N[i] + t * p->curve_force_N[i + 1];
    }
  }
  return cf_min(f, p->friction_capacity_N);
}

double cf_blend_friction_force(const cf_blend_params *p, double pedal) { return cf_friction_curve(p, pedal); }

int cf_blend_step(const cf_blend_params *p, cf_blend_state *s, const cf_blend_input *in,
                  cf_blend_output *out) {
  double f_mech_pedal, regen_wanted_N, limit_Nm, wanted_Nm, applied, since;
  int sample;
  if (out == NULL) return CF_BLEND_ENULL;
  out->regen_torque_Nm = 0.0;
  out->regen_force_N = 0.0;
  out->friction_force_N = 0.0;
  out->request_Nm = 0.0;
  out->sampled_now = 0;
  if (p == NULL || s == NULL || in == NULL) return CF_BLEND_ENULL;
  /* One range test each; NaN fails every comparison and DBL_MAX excludes
   * +inf, so each is "finite and in range" in two comparisons. */
  if (!((in->pedal >= 0.0) && (in->pedal <= 1.0))) return CF_BLEND_EBADINPUT;
  if (!((in->brake_force_cmd_N >= 0.0) && (in->brake_force_cmd_N <= DBL_MAX))) return CF_BLEND_EBADINPUT;
  if (!((in->regen_torque_max_Nm >= 0.0) && (in->regen_torque_max_Nm <= DBL_MAX))) return CF_BLEND_EBADINPUT;
  if (!((in->dt_s > 0.0) && (in->dt_s <= DBL_MAX))) return CF_BLEND_EBADINPUT;

  /* What the driver's demand asks of the motor now (N*m), per strategy. */
  f_mech_pedal = cf_friction_curve(p, in->pedal);
  if (p->strategy == CF_BRAKING_PASSIVE) {
    regen_wanted_N = cf_max(0.0, in->brake_force_cmd_N - f_mech_pedal);
  } else {
    regen_wanted_N = in->brake_force_cmd_N;
  }
  limit_Nm = in->regen_torque_max_Nm;
  wanted_Nm = cf_min(regen_wanted_N / p->force_per_torque, limit_Nm);

  /* Zero-order hold: sample when a period has passed (the first call always). */
  since = s->since_sample_s + in->dt_s;
  sample = ((s->sampled == 0) || (since >= (p->sample_time_s * (1.0 - CF_BLEND_SAMPLE_SLACK)))) ? 1 : 0;
  if (sample != 0) {
    const double prev = s->applied_Nm;
    const double lim = p->torque_rate_limit_Nm;
    double held;
    if (s->sampled == 0) {
      since = 0.0;
    } else {
      since -= p->sample_time_s;
    }
    if ((since >= p->sample_time_s) || (since < 0.0)) {
      since = 0.0; /* dt longer than a period */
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
  applied = cf_max(0.0, cf_min(s->held_Nm, wanted_Nm));
  s->applied_Nm = applied;
  out->regen_torque_Nm = applied;
  out->regen_force_N = applied * p->force_per_torque;
  if (p->strategy == CF_BRAKING_PASSIVE) {
    out->friction_force_N = f_mech_pedal;
  } else {
    out->friction_force_N =
        cf_min(cf_max(0.0, in->brake_force_cmd_N - out->regen_force_N), p->friction_capacity_N);
  }
  return CF_BLEND_OK;
}
