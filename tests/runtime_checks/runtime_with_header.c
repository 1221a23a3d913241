/* The runtime together with emitted headers (tables/ev_thesis.h,
 * tables/scooter_paper_fuzzy.h), built as an ECU builds it (cf_real = float,
 * runtime/cf_real.h) with the strict flags, for the host and for a Cortex-M4F.
 * On the host it runs:
 *   - binds the regen map through cf_table2_bind, compares bound and raw
 *     lookups, and checks that a lookup at every breakpoint returns the
 *     stored value;
 *   - binds the tuned fuzzy manager's map (cf_fuzzy_map, in float here) and
 *     checks it against the header's own table lookup of the same map (cf_lut2)
 *     on and between the peaks and beyond the ends: within float rounding
 *     (the two interpolate in different forms, a + f(b - a) and
 *     (1 - f)a + fb). */
#include <stddef.h>

#include "cf_fuzzy_map.h"
#include "cf_regen_blend.h"
#include "cf_table.h"
#include "ev_thesis.h"
#include "scooter_paper_fuzzy.h"

#if !defined(__arm__)
#include <stdio.h>
#endif

/* 0 if everything holds, else the number of failures. */
static int check_tables(void) {
  cf_table2 t;
  size_t i, j;
  int failures = 0;
  if (cf_table2_bind(&t, ev_thesis_soc_pct, EV_THESIS_SOC_PCT_N, ev_thesis_motor_speed_rpm,
                     EV_THESIS_MOTOR_SPEED_RPM_N, ev_thesis_regen_torque_opt_Nm,
                     EV_THESIS_SOC_PCT_N * EV_THESIS_MOTOR_SPEED_RPM_N) != CF_OK) {
    return 1;
  }
  for (i = 0u; i < EV_THESIS_SOC_PCT_N; ++i) {
    for (j = 0u; j < EV_THESIS_MOTOR_SPEED_RPM_N; ++j) {
      const float x = ev_thesis_soc_pct[i], y = ev_thesis_motor_speed_rpm[j];
      const float stored = ev_thesis_regen_torque_opt_Nm[i * EV_THESIS_MOTOR_SPEED_RPM_N + j];
      const float bound = cf_table2_lookup(&t, x, y);
      if (bound != stored) ++failures;
      if (bound != ev_thesis_regen_torque_opt_Nm_lookup(x, y)) ++failures;
    }
  }
  if (cf_table2_lookup(&t, 1e30f, -1e30f) !=
      ev_thesis_regen_torque_opt_Nm[(EV_THESIS_SOC_PCT_N - 1u) * EV_THESIS_MOTOR_SPEED_RPM_N]) {
    ++failures;
  }
  return failures;
}

#define FZ_SOC_N SCOOTER_PAPER_FUZZY_FUZZY_SOC_PCT_N
#define FZ_PM_N SCOOTER_PAPER_FUZZY_FUZZY_MOTOR_POWER_KW_N
/* Queries: the peaks, 3 between each two, and 2 beyond each end. */
#define FZ_SUB 4

static cf_real fz_query(const float *peaks, size_t n, size_t k) {
  /* k = 0 .. (n - 1) * FZ_SUB + 4: from two steps below the first peak to two
   * above the last, FZ_SUB steps an interval. */
  const size_t first = 2u;
  if (k < first) return peaks[0] - (cf_real)(first - k);
  k -= first;
  if (k >= (n - 1u) * FZ_SUB) return peaks[n - 1u] + (cf_real)(k - (n - 1u) * FZ_SUB);
  {
    const size_t i = k / FZ_SUB;
    const cf_real f = (cf_real)(k % FZ_SUB) / (cf_real)FZ_SUB;
    return peaks[i] + f * (peaks[i + 1u] - peaks[i]);
  }
}

/* 0 if the float fuzzy map agrees with the header's lookup, else the number
 * of failures; *worst gets the largest difference (kW). */
static int check_fuzzy(cf_real *worst) {
  cf_fuzzy_map m;
  cf_real soc[FZ_SOC_N], pm[FZ_PM_N], map[FZ_SOC_N * FZ_PM_N], scale = CF_REAL_C(0.0);
  size_t i, j;
  int failures = 0;
  *worst = CF_REAL_C(0.0);
  if ((FZ_SOC_N != CF_FUZZY_SOC_SETS) || (FZ_PM_N != CF_FUZZY_PM_SETS)) return 1;
  for (i = 0u; i < FZ_SOC_N; ++i) soc[i] = scooter_paper_fuzzy_fuzzy_soc_pct[i];
  for (j = 0u; j < FZ_PM_N; ++j) pm[j] = scooter_paper_fuzzy_fuzzy_motor_power_kW[j];
  for (i = 0u; i < FZ_SOC_N * FZ_PM_N; ++i) {
    map[i] = scooter_paper_fuzzy_fuzzy_battery_power_kW[i];
    if ((map[i] > scale) || (-map[i] > scale)) scale = (map[i] > 0.0f) ? map[i] : -map[i];
  }
  if (cf_fuzzy_map_bind(&m, soc, pm, map) != CF_OK) return 1;
  for (i = 0u; i <= (FZ_SOC_N - 1u) * FZ_SUB + 4u; ++i) {
    for (j = 0u; j <= (FZ_PM_N - 1u) * FZ_SUB + 4u; ++j) {
      const cf_real s = fz_query(scooter_paper_fuzzy_fuzzy_soc_pct, FZ_SOC_N, i);
      const cf_real p = fz_query(scooter_paper_fuzzy_fuzzy_motor_power_kW, FZ_PM_N, j);
      const cf_real d = cf_fuzzy_map_eval(&m, s, p) - scooter_paper_fuzzy_fuzzy_battery_power_kW_lookup(s, p);
      const cf_real ad = (d > 0.0f) ? d : -d;
      if (ad > *worst) *worst = ad;
      /* a few float roundings of values up to `scale` */
      if (ad > CF_REAL_C(1e-5) * scale) ++failures;
    }
  }
  return failures;
}

int main(void) {
  cf_real worst;
  const int failures = check_tables();
  const int fuzzy_failures = check_fuzzy(&worst);
#if !defined(__arm__)
  printf("runtime with ev_thesis.h: %d failures over %d breakpoints\n", failures,
         EV_THESIS_SOC_PCT_N * EV_THESIS_MOTOR_SPEED_RPM_N);
  printf("float fuzzy map against scooter_paper_fuzzy.h's lookup: %d failures, largest difference %g kW\n",
         fuzzy_failures, (double)worst);
#endif
  return (failures == 0) && (fuzzy_failures == 0) && (sizeof(cf_real) == sizeof(float)) ? 0 : 1;
}
