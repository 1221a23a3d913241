/* The EV's model as the runtime takes it (calforge-rt runs it; calforge
 * validate loads it to check a table file): the ECU's regen table as the ECU
 * holds it (single-precision floats, bound through the runtime's cf_table2
 * or cf_table3 and interpolated in its cf_real) and the plant (SPEC A.1-A.6:
 * car, driver, friction brake, motor, Rint battery) in double precision, the
 * numbers of the C++ models.
 *
 * Plain C99. The structs only point at arrays; the loader (rt_load_set.c,
 * from a table file's set or the compiled-in headers) owns them. Nothing
 * here allocates.
 */
#ifndef RT_MODEL_H
#define RT_MODEL_H

#include <stddef.h>

#include "cf_regen_blend.h"
#include "cf_table.h"
#include "plant_ev.h"

#ifdef __cplusplus
extern "C" {
#endif

/* rpm -> rad/s (2 pi / 60), as the C++ toolchain's config::kRpmToRadPerS. */
#define RT_RPM_TO_RAD_PER_S 0.10471975511965977


typedef struct {
  char name[64];       /* table set name ("ev_thesis") */
  /* tau*, N*m, bound: over (soc_pct, motor_speed_rpm), or over
   * (battery_temperature_C, soc_pct, motor_speed_rpm) when regen_3d */
  cf_table2 regen;
  cf_table3 regen3;
  int regen_3d;
  plant_ev plant;
} rt_model;


/* Checks the plant: every scalar against its bounds in the table list
 * (plant_ev_tables.h), then what the simulator divides by or indexes (curves
 * bound, axes increasing, values finite, shared axes). Returns NULL if fine,
 * else one line naming the first problem (in buf, or a static sentence). */
const char *rt_plant_problem(const plant_ev *p, char *buf, size_t len);

/* The blending parameters of the runtime (cf_regen_blend.h) for the plant's
 * brake curve, capacity, regen sample time, rate limit and drivetrain, with
 * strategy `braking`: the one place calforge-rt forms them (the loader checks
 * them with cf_blend_check_params, the simulation runs them). */
void rt_blend_params_of(const plant_ev *p, cf_braking_t braking, cf_blend_params *bp);

#ifdef __cplusplus
}
#endif

#endif /* RT_MODEL_H */
