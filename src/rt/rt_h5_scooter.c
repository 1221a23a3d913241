/* calforge-rt: the scooter's table set (<name>_fuzzy.h5): the tuned fuzzy
 * energy manager as its exact 7 x 6 map on the set peaks (ems/fuzzy_io.hpp
 * fuzzy_table_set), bound through the runtime's cf_fuzzy_map, and the plant
 * (ems/scooter_plant_tables.hpp). Every dataset is checked as the EV's are
 * (rt_h5_read.h). */
#include <stdio.h>

#include "rt_h5_read.h"

static int rt_load_fuzzy(rt_ctx *c) {
  char msg[512];
  rt_axis soc, pm;
  rt_map map;
  int rc;
  if (rt_axis_read(c, "fuzzy_soc_pct", "%", &soc) || rt_axis_read(c, "fuzzy_motor_power_kW", "kW", &pm)) return -1;
  if (soc.n != CF_FUZZY_SOC_SETS || pm.n != CF_FUZZY_PM_SETS) {
    snprintf(msg, sizeof msg, "axes %s/fuzzy_soc_pct and fuzzy_motor_power_kW have %lu and %lu peaks: the runtime's "
             "fuzzy map has %d SOC sets and %d motor-power sets", c->set, (unsigned long)soc.n, (unsigned long)pm.n,
             CF_FUZZY_SOC_SETS, CF_FUZZY_PM_SETS);
    return rt_fail(c, msg);
  }
  if (rt_map_read(c, "fuzzy_battery_power_kW", "kW", &soc, "fuzzy_soc_pct", &pm, "fuzzy_motor_power_kW", &map))
    return -1;
  rc = cf_fuzzy_map_bind(&c->out->scooter.fuzzy, soc.x, pm.x, map.z);
  if (rc != CF_OK) {
    snprintf(msg, sizeof msg, "map %s/fuzzy_battery_power_kW rejected by the runtime: %s", c->set,
             cf_strerror(rc));
    return rt_fail(c, msg);
  }
  return 0;
}

int rt_load_scooter(rt_ctx *c) {
  rt_scooter_plant *p = &c->out->scooter.plant;
  char msg[512];
  rt_axis w, bsoc, gp;
  const char *problem;
  if (rt_load_fuzzy(c)) return -1;
  if (rt_scalar(c, "plant_scooter_mass_kg", "kg", &p->mass_kg) ||
      rt_scalar(c, "plant_road_load_A_N", "N", &p->road_load_A_N) ||
      rt_scalar(c, "plant_road_load_B_N_per_kmh2", "N/(km/h)^2", &p->road_load_B_N_per_kmh2) ||
      rt_scalar(c, "plant_gravity_mps2", "m/s^2", &p->gravity_mps2) ||
      rt_scalar(c, "plant_gear_ratio", "-", &p->gear_ratio) ||
      rt_scalar(c, "plant_drivetrain_efficiency", "-", &p->drivetrain_efficiency) ||
      rt_scalar(c, "plant_wheel_radius_m", "m", &p->wheel_radius_m) ||
      rt_scalar(c, "plant_motor_torque_max_Nm", "N*m", &p->motor_torque_max_Nm) ||
      rt_scalar(c, "plant_motor_power_max_W", "W", &p->motor_power_max_W) ||
      rt_scalar(c, "plant_motor_speed_max_rad_s", "rad/s", &p->motor_speed_max_rad_s) ||
      rt_flag(c, "plant_motor_regen", &p->motor_regen) ||
      rt_scalar(c, "plant_battery_r_ohm", "ohm", &p->battery_r_ohm) ||
      rt_scalar(c, "plant_battery_capacity_As", "A*s", &p->battery_capacity_As) ||
      rt_scalar(c, "plant_battery_charge_current_max_A", "A", &p->battery_charge_current_max_A) ||
      rt_scalar(c, "plant_battery_discharge_current_max_A", "A", &p->battery_discharge_current_max_A) ||
      rt_scalar(c, "plant_battery_soc_min_frac", "-", &p->battery_soc_min) ||
      rt_scalar(c, "plant_battery_soc_max_frac", "-", &p->battery_soc_max) ||
      rt_scalar(c, "plant_genset_power_min_W", "W", &p->genset_power_min_W) ||
      rt_scalar(c, "plant_genset_power_max_W", "W", &p->genset_power_max_W) ||
      rt_scalar(c, "plant_genset_efficiency", "-", &p->genset_efficiency) ||
      rt_scalar(c, "plant_genset_rate_limit_W_per_s", "W/s", &p->genset_rate_limit_W_per_s) ||
      rt_scalar(c, "plant_genset_time_constant_s", "s", &p->genset_time_constant_s) ||
      rt_scalar(c, "plant_genset_start_fuel_g", "g", &p->genset_start_fuel_g) ||
      rt_scalar(c, "plant_genset_best_fuel_per_elec_g_per_J", "g/J", &p->genset_best_fuel_per_elec_g_per_J) ||
      rt_scalar(c, "plant_ems_soc_low_frac", "-", &p->ems_soc_low) ||
      rt_scalar(c, "plant_ems_soc_high_frac", "-", &p->ems_soc_high) ||
      rt_scalar(c, "plant_sim_dt_s", "s", &p->dt_s) ||
      rt_scalar(c, "plant_sim_initial_soc_frac", "-", &p->initial_soc))
    return -1;
  if (rt_motor_maps_read(c, &w, &p->motor_drive_efficiency, &p->motor_gen_efficiency) ||
      rt_axis_read(c, "plant_battery_soc_frac", "-", &bsoc) ||
      rt_curve_read(c, "plant_battery_voc_V", "V", &bsoc, "plant_battery_soc_frac", &p->battery_voc_V) ||
      rt_axis_read(c, "plant_genset_power_W", "W", &gp) ||
      rt_curve_read(c, "plant_genset_fuel_rate_g_per_s", "g/s", &gp, "plant_genset_power_W",
                    &p->genset_fuel_rate_g_per_s))
    return -1;
  problem = rt_scooter_plant_problem(p);
  if (problem != NULL) {
    snprintf(msg, sizeof msg, "plant of %s: %s", c->set, problem);
    return rt_fail(c, msg);
  }
  return 0;
}
