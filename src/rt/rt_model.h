/* calforge-rt: the data of one runtime run — the ECU's regen table (as the
 * ECU holds it: single-precision floats, bound through the runtime's
 * cf_table2) and the plant (SPEC A.1-A.6: car, driver, friction brake,
 * motor, Rint battery) in double precision, the numbers of the C++ models.
 *
 * Plain C99. The structs only point at arrays; whoever loads the model
 * (rt_h5.c from a table file, rt_embedded.c from compiled-in headers) owns
 * them. Nothing here allocates.
 */
#ifndef RT_MODEL_H
#define RT_MODEL_H

#include <stddef.h>

#include "cf_regen_blend.h"
#include "cf_table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* rpm -> rad/s (2 pi / 60), as the C++ toolchain's config::kRpmToRadPerS. */
#define RT_RPM_TO_RAD_PER_S 0.10471975511965977

/* A double-precision plant curve y(x) / map z(x, y) on strictly increasing
 * axes, clamped like the toolchain's Lut1/Lut2 (core/lut.hpp). */
typedef struct {
  const double *x;
  size_t n;
  const char *name; /* the axis table's name (for messages; NULL if none) */
} rt_axis;
typedef struct {
  rt_axis x;
  const double *v; /* x.n values */
} rt_curve;
typedef struct {
  rt_axis x, y;
  const double *z; /* x.n * y.n values, y fastest */
} rt_map;

typedef struct {
  /* vehicle and drivetrain (SI) */
  double mass_kg, rotating_mass_kg, frontal_area_m2, drag_coefficient, wheel_radius_m;
  double rolling_resistance, air_density_kg_m3, gravity_mps2;
  double gear_ratio, drivetrain_efficiency;
  /* PI driver: pedal fraction per m/s and per m; feed-forward on (1) / off (0) */
  double kp_per_mps, ki_per_m, feed_forward;
  /* friction brake (scaled) and regen blending */
  size_t brake_n;
  double brake_pedal[CF_BLEND_CURVE_MAX]; /* fraction, strictly increasing */
  double brake_force_N[CF_BLEND_CURVE_MAX];
  double brake_capacity_N, brake_pedal_gain_N;
  double blend_passive_curve; /* 1: passive curve model, 0: fixed share (cf_passive_model_t) */
  double blend_passive_regen_share, blend_sample_time_s, blend_torque_rate_limit_Nm;
  /* simulation defaults */
  double dt_s, initial_soc;
  /* motor + inverter: speed in rad/s, torque magnitudes in N*m */
  rt_curve motor_drive_torque_max_Nm;
  rt_map motor_drive_loss_W, motor_gen_loss_W; /* loss maps, W >= 0: P_dis = tau w + loss, P_reg = tau w - loss */
  /* Rint pack over SOC (fraction): all three share one axis */
  rt_curve battery_voc_V, battery_r_dis_ohm, battery_r_chg_ohm;
  double battery_capacity_Ah, battery_coulombic_eff, battery_voltage_min_V;
  double battery_discharge_current_max_A, battery_connection_resistance_ohm;
  double battery_temperature_C; /* the pack's (fixed): where a 3-D regen table is looked up */
  /* A pack that warms (issue 21): the pack over (data temperature C, SOC),
   * capacity and coulombic efficiency over data temperature, and the lumped
   * thermal model (src/plant/plant_battery_thermal.h; C = 0 when the cell
   * data has none). The embedded build leaves the maps unbound (n = 0). */
  rt_map battery_voc_by_temperature_V, battery_r_dis_by_temperature_ohm, battery_r_chg_by_temperature_ohm;
  rt_curve battery_capacity_by_temperature_Ah, battery_coulombic_eff_by_temperature;
  double thermal_enabled; /* 1: the pack warms by default */
  double thermal_heat_capacity_J_per_K, thermal_conductance_fan_off_W_per_K, thermal_conductance_fan_on_W_per_K;
  double thermal_fan_on_C, thermal_ambient_C;
} rt_plant;

typedef struct {
  char name[64];       /* table set name ("ev_thesis") */
  /* tau*, N*m, bound: over (soc_pct, motor_speed_rpm), or over
   * (battery_temperature_C, soc_pct, motor_speed_rpm) when regen_3d */
  cf_table2 regen;
  cf_table3 regen3;
  int regen_3d;
  rt_plant plant;
} rt_model;

/* Clamped lookups (the two-weight form of core/lut.hpp: exact at the ends). */
double rt_curve_at(const rt_curve *c, double x);
double rt_map_at(const rt_map *m, double x, double y);

/* Checks the plant: every scalar against its bounds in the table list
 * (plant_ev_tables.h), then what the simulator divides by or indexes (curves
 * bound, axes increasing, values finite, shared axes). Returns NULL if fine,
 * else one line naming the first problem (in buf, or a static sentence). */
const char *rt_plant_problem(const rt_plant *p, char *buf, size_t len);

/* The blending parameters of the runtime (cf_regen_blend.h) for the plant's
 * brake curve, capacity, regen sample time, rate limit and drivetrain, with
 * strategy `braking`: the one place calforge-rt forms them (the loader checks
 * them with cf_blend_check_params, the simulation runs them). */
void rt_blend_params_of(const rt_plant *p, cf_braking_t braking, cf_blend_params *bp);

#ifdef __cplusplus
}
#endif

#endif /* RT_MODEL_H */
