/* The runtime together with an emitted header (tables/ev_thesis.h), built
 * with the strict flags for the host and for a Cortex-M4F. On the host it runs:
 * binds the regen map through cf_table2_bind, compares bound and raw lookups,
 * and checks that a lookup at every breakpoint returns the stored value. */
#include <stddef.h>

#include "cf_regen_blend.h"
#include "cf_table.h"
#include "ev_thesis.h"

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

int main(void) {
  const int failures = check_tables();
#if !defined(__arm__)
  printf("runtime with ev_thesis.h: %d failures over %d breakpoints\n", failures,
         EV_THESIS_SOC_PCT_N * EV_THESIS_MOTOR_SPEED_RPM_N);
#endif
  return failures == 0 ? 0 : 1;
}
