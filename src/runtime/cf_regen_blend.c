#include "cf_regen_blend.h"

#include <math.h>

#include "cf_regen_blend_step.h"

/* C99's isfinite: a classification macro (no libm call). */
static int cf_finite(cf_real x) { return isfinite(x) ? 1 : 0; }

cf_real cf_regen_force_per_torque(cf_real gear_ratio, cf_real wheel_radius_m, cf_real efficiency) {
  if (!cf_finite(gear_ratio) || !cf_finite(wheel_radius_m) || !cf_finite(efficiency)) return CF_REAL_C(0.0);
  if (!(gear_ratio > CF_REAL_C(0.0)) || !(wheel_radius_m > CF_REAL_C(0.0)) || !(efficiency > CF_REAL_C(0.0)) || efficiency > CF_REAL_C(1.0)) return CF_REAL_C(0.0);
  return gear_ratio / (wheel_radius_m * efficiency);
}

int cf_blend_check_params(const cf_blend_params *p) {
  size_t i;
  if (p == NULL) return CF_BLEND_ENULL;
  if (((p->strategy != CF_BRAKING_PASSIVE) && (p->strategy != CF_BRAKING_ACTIVE)) ||
      ((p->passive_model != CF_PASSIVE_SHARE) && (p->passive_model != CF_PASSIVE_CURVE)) ||
      !cf_finite(p->passive_regen_share) || (p->passive_regen_share < CF_REAL_C(0.0)) || (p->passive_regen_share > CF_REAL_C(1.0))) {
    return CF_BLEND_EBADPARAM;
  }
  if (p->curve_n < 2 || p->curve_n > CF_BLEND_CURVE_MAX) return CF_BLEND_EBADPARAM;
  for (i = 0; i < p->curve_n; ++i) {
    if (!cf_finite(p->curve_pedal[i]) || !cf_finite(p->curve_force_N[i])) return CF_BLEND_EBADPARAM;
    if (p->curve_pedal[i] < CF_REAL_C(0.0) || p->curve_pedal[i] > CF_REAL_C(1.0) || p->curve_force_N[i] < CF_REAL_C(0.0)) return CF_BLEND_EBADPARAM;
    if (i > 0 && !(p->curve_pedal[i] > p->curve_pedal[i - 1])) return CF_BLEND_EBADPARAM;
  }
  if (!cf_finite(p->friction_capacity_N) || !(p->friction_capacity_N > CF_REAL_C(0.0))) return CF_BLEND_EBADPARAM;
  if (!cf_finite(p->sample_time_s) || !(p->sample_time_s > CF_REAL_C(0.0))) return CF_BLEND_EBADPARAM;
  if (!cf_finite(p->torque_rate_limit_Nm) || !(p->torque_rate_limit_Nm > CF_REAL_C(0.0))) return CF_BLEND_EBADPARAM;
  if (!cf_finite(p->force_per_torque) || !(p->force_per_torque > CF_REAL_C(0.0))) return CF_BLEND_EBADPARAM;
  return CF_BLEND_OK;
}

void cf_blend_reset(cf_blend_state *s) {
  if (s == NULL) return;
  s->since_sample_s = CF_REAL_C(0.0);
  s->held_Nm = CF_REAL_C(0.0);
  s->applied_Nm = CF_REAL_C(0.0);
  s->sampled = 0;
}

cf_real cf_blend_friction_force(const cf_blend_params *p, cf_real pedal) { return cf_blend_friction_curve_inline(p, pedal); }

int cf_blend_step(const cf_blend_params *p, cf_blend_state *s, const cf_blend_input *in, cf_blend_output *out) {
  return cf_blend_step_inline(p, s, in, out);
}
