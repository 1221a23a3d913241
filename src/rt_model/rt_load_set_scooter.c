/* calforge-rt: the scooter's table set (<name>_fuzzy.h5): the tuned fuzzy
 * energy manager as its exact 7 x 6 map on the set peaks (ems/fuzzy_io.hpp
 * fuzzy_table_set), bound through the runtime's cf_fuzzy_map, and the plant
 * (ems/scooter_plant_tables.hpp). Every dataset is checked as the EV's are
 * (rt_load_set.h). */
#include <stdio.h>

#include "rt_load_set.h"
#include "plant_scooter_tables.h"

/* Plant table <id> of the scooter's list. */
#define RT_SC(id) plant_scooter_table(PLANT_SCOOTER_##id)

static int rt_load_fuzzy(rt_ctx *c) {
  char msg[512];
  plant_axis soc, pm;
  plant_map map;
  int rc;
  if (rt_axis_read(c, "fuzzy_soc_pct", "%", &soc) || rt_axis_read(c, "fuzzy_motor_power_kW", "kW", &pm)) return -1;
  if (soc.n != CF_FUZZY_SOC_SETS || pm.n != CF_FUZZY_PM_SETS) {
    snprintf(msg, sizeof msg, "axes %s/fuzzy_soc_pct and fuzzy_motor_power_kW have %lu and %lu peaks: the runtime's "
             "fuzzy map has %d SOC sets and %d motor-power sets", c->set, (unsigned long)soc.n, (unsigned long)pm.n,
             CF_FUZZY_SOC_SETS, CF_FUZZY_PM_SETS);
    return rt_fail(c, msg);
  }
  if (rt_map_read(c, "fuzzy_battery_power_kW", "kW", &soc, &pm, &map))
    return -1;
  rc = cf_fuzzy_map_bind(&c->out->scooter.fuzzy, soc.x, pm.x, map.z);
  if (rc != CF_OK) {
    snprintf(msg, sizeof msg, "map %s/fuzzy_battery_power_kW rejected by the runtime: %s", c->set,
             cf_strerror(rc));
    return rt_fail(c, msg);
  }
  return 0;
}

/* The stateful manager (SPEC C.2), when the set has it: both maps on its own
 * set centres and the three state-machine scalars, bound through
 * cf_fuzzy_state_bind. Absent: has_state 0 (a file of an older calforge, or
 * a set written without it). */
static int rt_load_fuzzy_state(rt_ctx *c) {
  char msg[512];
  plant_axis soc, pm;
  plant_map off, on;
  double p_start, p_stop, min_on;
  int rc;
  c->out->scooter.has_state = 0;
  if (!rt_has(c, "fuzzy_state_off_battery_power_kW")) return 0;
  if (rt_axis_read(c, "fuzzy_state_soc_pct", "%", &soc) || rt_axis_read(c, "fuzzy_state_motor_power_kW", "kW", &pm))
    return -1;
  if (soc.n != CF_FUZZY_SOC_SETS || pm.n != CF_FUZZY_PM_SETS) {
    snprintf(msg, sizeof msg, "axes %s/fuzzy_state_soc_pct and fuzzy_state_motor_power_kW have %lu and %lu peaks: "
             "the runtime's stateful manager has %d SOC sets and %d motor-power sets", c->set, (unsigned long)soc.n,
             (unsigned long)pm.n, CF_FUZZY_SOC_SETS, CF_FUZZY_PM_SETS);
    return rt_fail(c, msg);
  }
  if (rt_map_read(c, "fuzzy_state_off_battery_power_kW", "kW", &soc, &pm, &off) ||
      rt_map_read(c, "fuzzy_state_on_battery_power_kW", "kW", &soc, &pm, &on) ||
      rt_scalar(c, "fuzzy_state_p_start_kW", "kW", &p_start) || rt_scalar(c, "fuzzy_state_p_stop_kW", "kW", &p_stop) ||
      rt_scalar(c, "fuzzy_state_min_on_time_s", "s", &min_on))
    return -1;
  rc = cf_fuzzy_state_bind(&c->out->scooter.fuzzy_state, soc.x, pm.x, off.z, on.z, p_start, p_stop, min_on);
  if (rc != CF_OK) {
    snprintf(msg, sizeof msg, "stateful manager of %s rejected by the runtime: %s", c->set, cf_strerror(rc));
    return rt_fail(c, msg);
  }
  c->out->scooter.has_state = 1;
  return 0;
}

int rt_load_scooter(rt_ctx *c) {
  rt_scooter_plant *p = &c->out->scooter.plant;
  char msg[512];
  char why[256];
  const char *problem;
  c->list = plant_scooter_table;
  c->list_count = PLANT_SCOOTER_TABLE_COUNT;
  if (rt_load_fuzzy(c) || rt_load_fuzzy_state(c)) return -1;
  /* every scalar of the list (plant_scooter_tables.h); their bounds: rt_plant.c */
#define RT_SCOOTER_SCALAR(kind, field, id, unit, lo, lo_open, hi, desc) \
  rt_scalar(c, plant_scooter_table(PLANT_SCOOTER_##id)->name, unit, &p->field) ||
  if (PLANT_SCOOTER_SCALARS(RT_SCOOTER_SCALAR) 0) return -1;
#undef RT_SCOOTER_SCALAR
  if (rt_plant_map(c, RT_SC(motor_drive_loss_W), &p->motor_drive_loss_W) ||
      rt_plant_map(c, RT_SC(motor_gen_loss_W), &p->motor_gen_loss_W) ||
      rt_plant_curve(c, RT_SC(battery_voc_V), &p->battery_voc_V) ||
      rt_plant_curve(c, RT_SC(genset_fuel_rate_g_per_s), &p->genset_fuel_rate_g_per_s))
    return -1;
  problem = rt_scooter_plant_problem(p, why, sizeof why);
  if (problem != NULL) {
    snprintf(msg, sizeof msg, "plant of %s: %s", c->set, problem);
    return rt_fail(c, msg);
  }
  return 0;
}
