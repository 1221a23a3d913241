/* calforge-rt, scooter mode: the range-extender scooter of SPEC Part B run
 * through the runtime's fuzzy energy manager (cf_fuzzy_map, the ECU's code)
 * over a backward (quasi-static) plant: the kernels the C++ simulator
 * (src/ems/simulator.hpp) runs (plant_cycle.h's resampler, plant_scooter.h's
 * demand step, plant_scooter_bus.h's bus step), so that both give the same
 * fuel and SOC:
 *
 *   demand profile (once per run, independent of the strategy): the cycle
 *   repeated, at a constant grade, resampled at dt; per step the mean speed,
 *   the wheel power (paper eqs 5-9), the motor's electrical power (drive:
 *   tau w + loss; braking: regeneration under the envelope, tau w - loss,
 *   from the loss maps);
 *   run: fuzzy map P_ba(SOC %, P_m kW) -> generator command P_m - P_ba ->
 *   first-order lag + rate limit + start cost -> bus balance against the
 *   battery's power limits -> Rint current -> SOC.
 *
 * Plain C99. The model (rt_model/rt_scooter_model.h) only points at arrays
 * (the loader owns them); the profile is the one allocation (one block),
 * made by rt_scooter_profile_build.
 */
#ifndef RT_SCOOTER_H
#define RT_SCOOTER_H

#include <stddef.h>

#include "plant_scooter_report.h"
#include "rt_cycle.h"
#include "rt_model.h"
#include "rt_scooter_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Which energy manager a run uses: the file's (tuned) fuzzy map, or the
 * stateful manager (ems/fuzzy_state.hpp FuzzyStateStrategy). */
typedef enum { RT_MANAGER_FUZZY = 0, RT_MANAGER_FUZZY_STATE = 1 } rt_manager;

/* Per step of dt: the demand the strategy sees and what the ledger needs. */
typedef struct {
  size_t n;
  int repeat;        /* copies of the cycle */
  double grade_pct; /* the run's constant grade, % */
  double dt_s, t0_s, distance_m;
  double *speed_mps, *wheel_W, *motor_W, *regen_mech_W, *shaft_brake_W, *transmission_loss_W, *motor_drive_loss_W;
} rt_scooter_profile;

/* Builds the profile of `c` repeated `repeat` times on a constant grade
 * (grade_pct; the file's grade column is replaced, as calforge ems does) at
 * step dt_s. 0 on success; -1 with one line in err if the scooter cannot
 * follow the trace (beyond the top speed or the motor's envelope, naming
 * the time, speed and torques), or out of memory. */
int rt_scooter_profile_build(const rt_scooter_model *m, const rt_cycle *c, int repeat, double grade_pct, double dt_s,
                             rt_scooter_profile *p, char *err, size_t errlen);
void rt_scooter_profile_free(rt_scooter_profile *p);

/* The run's result: plant_scooter_report.h's, the struct ems/simulator.hpp
 * EmsResult is (without the names); the runtime follows the trace or
 * refuses it, so no step is at the motor's envelope. */
typedef plant_scooter_report rt_scooter_result;

/* Runs the energy manager `mgr` over the profile from SOC soc0 (fraction,
 * inside the battery's range). No allocation. CF_OK, or CF_ERR_BADPARAM
 * (soc0, or the stateful manager asked of a model without it). */
int rt_scooter_simulate(const rt_scooter_model *m, const rt_scooter_profile *p, double soc0, rt_manager mgr,
                        rt_scooter_result *r);

/* Chemical energy (J) released going from soc_a down to soc_b: 3600 Q x the
 * integral of V_oc over SOC, exact for the piecewise-linear curve
 * (battery_energy_between_J of models/scooter_battery.hpp). */
double rt_scooter_battery_energy_between_J(const rt_scooter_plant *p, double soc_a, double soc_b);

#ifdef __cplusplus
}
#endif

#endif /* RT_SCOOTER_H */
