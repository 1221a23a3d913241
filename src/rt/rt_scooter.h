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
 * Plain C99. The model structs only point at arrays (the loader owns them);
 * the profile is the one allocation (one block), made by
 * rt_scooter_profile_build.
 */
#ifndef RT_SCOOTER_H
#define RT_SCOOTER_H

#include <stddef.h>

#include "cf_fuzzy_map.h"
#include "cf_fuzzy_state.h"
#include "plant_scooter_report.h"
#include "rt_cycle.h"
#include "rt_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The plant (ems/scooter_plant_tables.hpp), SI. */
typedef struct {
  /* body, road load F = m a + A cos(alpha) + B V_kmh^2 + m g sin(alpha) */
  double mass_kg, road_load_A_N, road_load_B_N_per_kmh2, gravity_mps2;
  double gear_ratio, drivetrain_efficiency, wheel_radius_m;
  /* motor envelope: torque_max up to corner = power_max / torque_max, then
   * power_max / w, 0 beyond speed_max; regen 1 / 0; ideal 1 (lossless,
   * the maps unused) / 0 (the maps) */
  double motor_torque_max_Nm, motor_power_max_W, motor_speed_max_rad_s, motor_regen, motor_ideal;
  plant_map motor_drive_loss_W, motor_gen_loss_W; /* loss maps (W >= 0) over (rad/s, N*m) */
  /* Rint battery: V_oc over SOC (one point: constant) */
  plant_curve battery_voc_V;
  double battery_r_ohm, battery_capacity_As, battery_charge_current_max_A, battery_discharge_current_max_A;
  double battery_soc_min, battery_soc_max; /* fractions */
  /* engine-generator: electrical range when on, dynamics, fuel curve over electrical power */
  double genset_power_min_W, genset_power_max_W, genset_efficiency;
  double genset_rate_limit_W_per_s, genset_time_constant_s, genset_start_fuel_g;
  double genset_best_fuel_per_elec_g_per_J;
  plant_curve genset_fuel_rate_g_per_s;
  /* energy manager window and the run defaults */
  double ems_soc_low, ems_soc_high, dt_s, initial_soc;
} rt_scooter_plant;

typedef struct {
  char name[64];     /* table set name ("scooter_rex_fuzzy") */
  cf_fuzzy_map fuzzy; /* P_ba (kW) over (SOC %, P_m kW), bound */
  /* The stateful manager (SPEC C.2, cf_fuzzy_state.h), when the file has it
   * (has_state 1): its two maps on its own set centres and the state
   * machine's thresholds, bound. */
  int has_state;
  cf_fuzzy_state fuzzy_state;
  rt_scooter_plant plant;
} rt_scooter_model;

/* Which energy manager a run uses: the file's (tuned) fuzzy map, or the
 * stateful manager (ems/fuzzy_state.hpp FuzzyStateStrategy). */
typedef enum { RT_MANAGER_FUZZY = 0, RT_MANAGER_FUZZY_STATE = 1 } rt_manager;

/* NULL if the plant is usable, else one line naming the first problem (in
 * buf, or a static sentence): the scalars against their bounds in the table
 * list (plant_scooter_tables.h), then the rules between tables. In rt_plant.c. */
const char *rt_scooter_plant_problem(const rt_scooter_plant *p, char *buf, size_t len);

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
