/* The scooter's model as the runtime takes it from a table set (SPEC Part
 * B): the tuned fuzzy energy manager bound through the ECU's cf_fuzzy_map
 * (and the stateful manager's cf_fuzzy_state, when the set has it) and the
 * plant of ems/scooter_plant_tables.hpp in SI. Filled and checked by
 * rt_load_set (rt_load_set_scooter.c); run by calforge-rt (rt/rt_scooter.h).
 *
 * Plain C99. The structs only point at arrays; the loader owns them.
 */
#ifndef RT_SCOOTER_MODEL_H
#define RT_SCOOTER_MODEL_H

#include <stddef.h>

#include "cf_fuzzy_map.h"
#include "cf_fuzzy_state.h"
#include "plant_interp.h"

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

/* NULL if the plant is usable, else one line naming the first problem (in
 * buf, or a static sentence): the scalars against their bounds in the table
 * list (plant_scooter_tables.h), then the rules between tables. In rt_plant.c. */
const char *rt_scooter_plant_problem(const rt_scooter_plant *p, char *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* RT_SCOOTER_MODEL_H */
