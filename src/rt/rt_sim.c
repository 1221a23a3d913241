#include "rt_sim.h"

#include <math.h>
#include <string.h>

#include "plant_ev_sim.h"

/* The run is the shared loop (src/plant/plant_ev_sim.h), not observed (the
 * plant tables carry no charge limits, and the runtime prints no trace); this
 * file gives it the ECU's view: the regen limit from the flashed float32
 * table, and the plant as the table file or the compiled-in headers hold it. */

static plant_cycle rt_plant_cycle(const rt_cycle *c) {
  plant_cycle pc;
  pc.time_s = c->time_s;
  pc.speed_mps = c->speed_mps;
  pc.grade_rad = c->grade_rad;
  pc.n = c->n;
  return pc;
}

size_t rt_find_stops(const rt_cycle *c, rt_stop *buf, size_t cap) {
  const plant_cycle pc = rt_plant_cycle(c);
  return plant_ev_find_stops(&pc, buf, cap);
}

double rt_top_speed_mps(const plant_ev *p) {
  const plant_axis *w = &p->motor_drive_torque_max_Nm.x;
  return plant_vehicle_speed_mps(w->x[w->n - 1], p->gear_ratio, p->wheel_radius_m);
}

/* The ECU's lookups over the flashed float32 table, in the runtime's cf_real
 * (double in this, the simulators' build: runtime/cf_real.h). */
static double rt_limit_2d(void *ctx, double soc, double w, double battery_C) {
  const cf_real lim = cf_table2_lookup((const cf_table2 *)ctx, soc * 100.0, w * (1.0 / RT_RPM_TO_RAD_PER_S));
  (void)battery_C;
  return lim > 0.0 ? lim : 0.0;
}
static double rt_limit_3d(void *ctx, double soc, double w, double battery_C) {
  const cf_real lim =
      cf_table3_lookup((const cf_table3 *)ctx, battery_C, soc * 100.0, w * (1.0 / RT_RPM_TO_RAD_PER_S));
  return lim > 0.0 ? lim : 0.0;
}

/* The pack over temperature: the columns of the plant tables (plant_battery.h). */
static plant_pack_columns rt_pack_columns(const plant_ev *p) {
  plant_pack_columns c;
  c.t_C = p->battery_voc_by_temperature_V.x.x;
  c.nt = p->battery_voc_by_temperature_V.x.n;
  c.soc = p->battery_voc_by_temperature_V.y.x;
  c.ns = p->battery_voc_by_temperature_V.y.n;
  c.voc_V = p->battery_voc_by_temperature_V.z;
  c.r_dis_ohm = p->battery_r_dis_by_temperature_ohm.z;
  c.r_chg_ohm = p->battery_r_chg_by_temperature_ohm.z;
  c.capacity_Ah = p->battery_capacity_by_temperature_Ah.v;
  c.coulombic_eff = p->battery_coulombic_eff_by_temperature.v;
  return c;
}

/* The run's inputs, or CF_ERR_* when the model cannot run. */
static int rt_run_in(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt, double soc0,
                     rt_stop *stops, size_t stops_cap, plant_ev_run_in *in) {
  char why[256];
  cf_blend_params bp;
  if (rt_plant_problem(&m->plant, why, sizeof why) != NULL) return CF_ERR_BADPARAM;
  if ((m->regen_3d ? cf_table3_check(&m->regen3) : cf_table2_check(&m->regen)) != CF_OK) return CF_ERR_UNBOUND;
  if (c == NULL || c->n < 2) return CF_ERR_BADPARAM;
  rt_blend_params_of(&m->plant, braking, &bp);
  if (cf_blend_check_params(&bp) != CF_OK) return CF_ERR_BADPARAM;
  memset(in, 0, sizeof *in);
  in->plant = &m->plant;
  in->cycle = rt_plant_cycle(c);
  in->blend = bp;
  in->dt_s = dt;
  in->soc_start = soc0;
  in->temperature_start_C = m->plant.battery_temperature_C;
  in->ambient_C = m->plant.thermal_ambient_C;
  in->regen_limit = m->regen_3d ? rt_limit_3d : rt_limit_2d;
  in->regen_ctx = m->regen_3d ? (void *)&m->regen3 : (void *)&m->regen;
  in->stops = stops;
  in->n_stops = rt_find_stops(c, stops, stops_cap);
  if (in->n_stops > stops_cap) return CF_ERR_BADPARAM;
  return CF_OK;
}

int rt_simulate(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt, double soc0, rt_stop *stops,
                size_t stops_cap, rt_result *r) {
  plant_ev_run_in in;
  const int rc = rt_run_in(m, c, braking, dt, soc0, stops, stops_cap, &in);
  if (rc != CF_OK) {
    memset(r, 0, sizeof *r);
    return rc;
  }
  return plant_ev_sim_run(&in, 0, 0, r);
}

int rt_simulate_thermal(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt, double soc0,
                        const rt_thermal_run *th, rt_stop *stops, size_t stops_cap, rt_result *r) {
  plant_ev_run_in in;
  plant_pack_thermal kernel;
  plant_pack_columns columns;
  const plant_ev *p = &m->plant;
  int rc;
  if (th == NULL) return rt_simulate(m, c, braking, dt, soc0, stops, stops_cap, r);
  rc = rt_run_in(m, c, braking, dt, soc0, stops, stops_cap, &in);
  if (rc == CF_OK && !(th->ambient_C >= -40.0 && th->ambient_C <= 60.0)) rc = CF_ERR_BADPARAM;
  if (rc != CF_OK) {
    memset(r, 0, sizeof *r);
    return rc;
  }
  kernel.heat_capacity_J_per_K = p->thermal_heat_capacity_J_per_K;
  kernel.conductance_fan_off_W_per_K = p->thermal_conductance_fan_off_W_per_K;
  kernel.conductance_fan_on_W_per_K = p->thermal_conductance_fan_on_W_per_K;
  kernel.fan_on_C = p->thermal_fan_on_C;
  kernel.ambient_C = th->ambient_C;
  columns = rt_pack_columns(p);
  in.thermal = &kernel;
  in.columns = &columns;
  in.temperature_start_C = th->temperature_start_C;
  in.ambient_C = th->ambient_C;
  return plant_ev_sim_run(&in, 1, 0, r);
}
