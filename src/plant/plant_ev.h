/* calforge plant kernels: the EV plant as data (SPEC A.1-A.6: car,
 * driver, friction brake and blending parameters, motor loss maps, Rint pack,
 * the pack over temperature and its thermal model), SI units. The fields are
 * the plant tables of plant_ev_tables.h (`field` of PLANT_EV_SCALARS): what
 * calforge writes as <set>_plant and calforge-rt loads, and what the C++
 * simulator fills from its models (views of their arrays) to run the shared
 * loop of plant_ev_sim.h.
 *
 * Plain C99, valid C++. The struct only points at arrays; whoever fills it
 * owns them. */
#ifndef PLANT_EV_H
#define PLANT_EV_H

#include <stddef.h>

#include "cf_regen_blend.h"
#include "plant_interp.h"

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
  plant_curve motor_drive_torque_max_Nm;
  plant_map motor_drive_loss_W, motor_gen_loss_W; /* loss maps, W >= 0: P_dis = tau w + loss, P_reg = tau w - loss */
  /* Rint pack over SOC (fraction): all three share one axis */
  plant_curve battery_voc_V, battery_r_dis_ohm, battery_r_chg_ohm;
  double battery_capacity_Ah, battery_coulombic_eff, battery_voltage_min_V;
  double battery_discharge_current_max_A, battery_connection_resistance_ohm;
  double battery_temperature_C; /* the pack's (fixed): where a 3-D regen table is looked up */
  /* A pack that warms (issue 21): the pack over (data temperature C, SOC),
   * capacity and coulombic efficiency over data temperature, and the lumped
   * thermal model (src/plant/plant_battery_thermal.h; C = 0 when the cell
   * data has none). The embedded build leaves the maps unbound (n = 0). */
  plant_map battery_voc_by_temperature_V, battery_r_dis_by_temperature_ohm, battery_r_chg_by_temperature_ohm;
  plant_curve battery_capacity_by_temperature_Ah, battery_coulombic_eff_by_temperature;
  double thermal_enabled; /* 1: the pack warms by default */
  double thermal_heat_capacity_J_per_K, thermal_conductance_fan_off_W_per_K, thermal_conductance_fan_on_W_per_K;
  double thermal_fan_on_C, thermal_ambient_C;
} plant_ev;

#endif /* PLANT_EV_H */
