/* The runtime's model from a table set in memory (rt_load_set.h): the EV
 * set here, the scooter's in rt_load_set_scooter.c. The set comes from a
 * table file (calforge-rt's rt_h5.c and calforge validate, read by
 * formats/h5/table_set_h5.h) or from calforge-rt's compiled-in headers
 * (rt_embedded.c); either way every dataset the runtime
 * takes is checked here (presence, rank, unit, finite values, strictly
 * increasing axes, the axes attached to each table) and the plant against
 * the bounds of the table list (rt_plant.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rt_load_set.h"
#include "plant_ev_tables.h"
#include "plant_scooter_tables.h"

/* Plant table <id> of the EV's list. */
#define RT_EV(id) plant_ev_table(PLANT_EV_##id)

static void *rt_own(rt_ctx *c, size_t bytes) {
  void *p;
  if (c->out->n_owned >= RT_LOAD_MAX_OWNED) return NULL;
  p = malloc(bytes > 0 ? bytes : 1);
  if (p != NULL) c->out->owned[c->out->n_owned++] = p;
  return p;
}

int rt_fail(rt_ctx *c, const char *what) {
  snprintf(c->err, c->errlen, "%s: %s", c->file, what);
  return -1;
}

/* The set's table or dimension scale `name`, NULL if it has none. */
static const cf_ts_table *rt_dataset(const rt_ctx *c, const char *name) {
  const cf_ts_table *t = cf_ts_table_get(c->h5, name);
  return t != NULL ? t : cf_ts_scale_get(c->h5, name);
}

int rt_has(const rt_ctx *c, const char *name) { return rt_dataset(c, name) != NULL; }

/* Dataset `name` of the set, checked: present, of rank `rank` and unit
 * `unit`, 1 .. 16777216 values, all finite. NULL (err set) otherwise. */
static const cf_ts_table *rt_checked(rt_ctx *c, const char *name, int rank, const char *unit) {
  char msg[512];
  const cf_ts_table *t = rt_dataset(c, name);
  size_t i;
  if (t == NULL) {
    snprintf(msg, sizeof msg, "missing dataset %s/%s: calforge-rt needs it (rebuild the file with calforge run or calforge regen build)", c->set, name);
    rt_fail(c, msg);
    return NULL;
  }
  if (t->rank != rank) {
    snprintf(msg, sizeof msg, "dataset %s/%s has rank %d: expected rank %d (%s)", c->set, name, t->rank, rank,
             rank == 0 ? "a scalar" : (rank == 1 ? "a curve" : (rank == 2 ? "a map" : "a 3-D table")));
  } else if (strcmp(t->unit, unit) != 0) {
    snprintf(msg, sizeof msg, "dataset %s/%s has unit \"%s\": calforge-rt expects \"%s\"", c->set, name, t->unit, unit);
  } else if (t->nvalues < 1 || t->nvalues > 16777216) {
    snprintf(msg, sizeof msg, "dataset %s/%s has %lu values: expected 1 .. 16777216", c->set, name,
             (unsigned long)t->nvalues);
  } else {
    for (i = 0; i < t->nvalues; ++i)
      if (!isfinite(t->values[i])) break;
    if (i == t->nvalues) return t;
    snprintf(msg, sizeof msg, "dataset %s/%s holds %g at index %lu: every value must be finite", c->set, name,
             t->values[i], (unsigned long)i);
  }
  rt_fail(c, msg);
  return NULL;
}

/* A checked dataset (rt_checked) copied into the model's memory; dims out. */
int rt_read(rt_ctx *c, const char *name, int rank, const char *unit, size_t dims[3], double **values) {
  const cf_ts_table *t = rt_checked(c, name, rank, unit);
  double *v;
  int d;
  if (t == NULL) return -1;
  v = (double *)rt_own(c, t->nvalues * sizeof *v);
  if (v == NULL) return rt_fail(c, "out of memory");
  memcpy(v, t->values, t->nvalues * sizeof *v);
  dims[0] = dims[1] = dims[2] = 0;
  for (d = 0; d < t->rank; ++d) dims[d] = t->dims[d];
  *values = v;
  return 0;
}

int rt_scalar(rt_ctx *c, const char *name, const char *unit, double *out) {
  const cf_ts_table *t = rt_checked(c, name, 0, unit);
  if (t == NULL) return -1;
  *out = t->values[0];
  return 0;
}

/* An axis: rank 1, strictly increasing. */
int rt_axis_read(rt_ctx *c, const char *name, const char *unit, plant_axis *a) {
  char msg[512];
  size_t dims[3];
  double *v;
  size_t i;
  if (rt_read(c, name, 1, unit, dims, &v) != 0) return -1;
  for (i = 1; i < (size_t)dims[0]; ++i) {
    if (!(v[i] > v[i - 1])) {
      snprintf(msg, sizeof msg, "axis %s/%s is not strictly increasing: [%lu] = %.17g after %.17g", c->set, name,
               (unsigned long)i, v[i], v[i - 1]);
      return rt_fail(c, msg);
    }
  }
  a->x = v;
  a->n = (size_t)dims[0];
  a->name = name;
  return 0;
}

/* The table's dimension d has as many points as its axis. */
int rt_check_size(rt_ctx *c, const char *table, unsigned d, const char *axis, size_t got, size_t want) {
  char msg[512];
  if (got != want) {
    snprintf(msg, sizeof msg, "dataset %s/%s has %lu points in dimension %u: its axis %s has %lu", c->set, table,
             (unsigned long)got, d, axis, (unsigned long)want);
    return rt_fail(c, msg);
  }
  return 0;
}

/* The table's dimension d must have axis `axis` attached (the reader names it). */
int rt_check_dim(rt_ctx *c, const char *table, unsigned d, const char *axis, size_t got, size_t want) {
  char msg[512];
  const cf_ts_table *t = cf_ts_table_get(c->h5, table);
  if (rt_check_size(c, table, d, axis, got, want) != 0) return -1;
  if (t == NULL || (int)d >= t->rank || strcmp(t->axes[d].name, axis) != 0) {
    snprintf(msg, sizeof msg, "dimension %u of dataset %s/%s is not the axis %s (no such dimension scale attached)", d,
             c->set, table, axis);
    return rt_fail(c, msg);
  }
  return 0;
}

int rt_curve_read(rt_ctx *c, const char *name, const char *unit, const plant_axis *x, plant_curve *out) {
  size_t dims[3];
  double *v;
  if (rt_read(c, name, 1, unit, dims, &v) != 0) return -1;
  if (rt_check_dim(c, name, 0, x->name, dims[0], x->n) != 0) return -1;
  out->x = *x;
  out->v = v;
  return 0;
}

int rt_map_read(rt_ctx *c, const char *name, const char *unit, const plant_axis *x, const plant_axis *y, plant_map *out) {
  size_t dims[3];
  double *v;
  if (rt_read(c, name, 2, unit, dims, &v) != 0) return -1;
  if (rt_check_size(c, name, 0, x->name, dims[0], x->n) || rt_check_size(c, name, 1, y->name, dims[1], y->n)) return -1;
  if (rt_check_dim(c, name, 0, x->name, dims[0], x->n) != 0) return -1;
  if (rt_check_dim(c, name, 1, y->name, dims[1], y->n) != 0) return -1;
  out->x = *x;
  out->y = *y;
  out->z = v;
  return 0;
}

/* The list's axis `name`, read once. */
static int rt_list_axis(rt_ctx *c, const char *name, plant_axis *out) {
  char msg[512];
  size_t k;
  int i;
  for (k = 0; k < c->naxes; ++k)
    if (strcmp(c->axes[k].name, name) == 0) return *out = c->axes[k].axis, 0;
  for (i = 0; i < c->list_count; ++i) {
    const plant_table_spec *a = c->list(i);
    if (strcmp(a->name, name) != 0) continue;
    if (rt_axis_read(c, a->name, a->unit, out) != 0) return -1;
    if (c->naxes < RT_LIST_AXES_MAX) {
      c->axes[c->naxes].name = a->name;
      c->axes[c->naxes++].axis = *out;
    }
    return 0;
  }
  snprintf(msg, sizeof msg, "axis %s is not in the plant's list (plant/plant_*_tables.h)", name);
  return rt_fail(c, msg);
}

int rt_plant_curve(rt_ctx *c, const plant_table_spec *t, plant_curve *out) {
  plant_axis x;
  return rt_list_axis(c, t->axes[0], &x) || rt_curve_read(c, t->name, t->unit, &x, out) ? -1 : 0;
}

int rt_plant_map(rt_ctx *c, const plant_table_spec *t, plant_map *out) {
  plant_axis x, y;
  return rt_list_axis(c, t->axes[0], &x) || rt_list_axis(c, t->axes[1], &y) ||
                 rt_map_read(c, t->name, t->unit, &x, &y, out)
             ? -1
             : 0;
}

/* The EV set: the ECU's regen table and the EV plant (ev/plant_tables.hpp). */
static int rt_load_ev(rt_ctx *c) {
  plant_ev *p = &c->out->model.plant;
  c->list = plant_ev_table;
  c->list_count = PLANT_EV_TABLE_COUNT;
  char msg[512];
  plant_axis soc, rpm, temp;
  size_t dims[3];
  double *tau;
  float *fsoc, *frpm, *ftemp = NULL, *ftau;
  size_t i, n, nt = 1;
  unsigned k;
  int rc, three;
  /* The ECU's regen table: 2-D over (SOC, speed), or 3-D with a first axis
   * battery_temperature_C (issue 21, regen/regen_temperature.hpp). */
  three = rt_has(c, "battery_temperature_C");
  if (rt_axis_read(c, "soc_pct", "%", &soc) || rt_axis_read(c, "motor_speed_rpm", "rpm", &rpm)) return -1;
  if (three && rt_axis_read(c, "battery_temperature_C", "degC", &temp)) return -1;
  if (rt_read(c, "regen_torque_opt_Nm", three ? 3 : 2, "N*m", dims, &tau)) return -1;
  k = three ? 1u : 0u;
  if (three) {
    if (rt_check_dim(c, "regen_torque_opt_Nm", 0, "battery_temperature_C", dims[0], temp.n)) return -1;
    nt = temp.n;
  }
  if (rt_check_size(c, "regen_torque_opt_Nm", k, "soc_pct", dims[k], soc.n) ||
      rt_check_size(c, "regen_torque_opt_Nm", k + 1, "motor_speed_rpm", dims[k + 1], rpm.n))
    return -1;
  if (rt_check_dim(c, "regen_torque_opt_Nm", k, "soc_pct", dims[k], soc.n) ||
      rt_check_dim(c, "regen_torque_opt_Nm", k + 1, "motor_speed_rpm", dims[k + 1], rpm.n))
    return -1;
  n = nt * soc.n * rpm.n;
  for (i = 0; i < n; ++i) {
    if (!(tau[i] >= 0.0) || tau[i] > 3.0e38) {
      snprintf(msg, sizeof msg, "dataset %s/regen_torque_opt_Nm holds %.17g at index %lu: a regen torque magnitude must be in 0 .. 3e38 N*m", c->set, tau[i], (unsigned long)i);
      return rt_fail(c, msg);
    }
  }
  /* As flashed: single precision (the generated header's float arrays). */
  fsoc = (float *)rt_own(c, soc.n * sizeof(float));
  frpm = (float *)rt_own(c, rpm.n * sizeof(float));
  ftau = (float *)rt_own(c, n * sizeof(float));
  if (three) ftemp = (float *)rt_own(c, nt * sizeof(float));
  if (!fsoc || !frpm || !ftau || (three && !ftemp)) return rt_fail(c, "out of memory");
  for (i = 0; i < soc.n; ++i) fsoc[i] = (float)soc.x[i];
  for (i = 0; i < rpm.n; ++i) frpm[i] = (float)rpm.x[i];
  for (i = 0; i < n; ++i) ftau[i] = (float)tau[i];
  if (three) {
    for (i = 0; i < nt; ++i) ftemp[i] = (float)temp.x[i];
    rc = cf_table3_bind(&c->out->model.regen3, ftemp, nt, fsoc, soc.n, frpm, rpm.n, ftau, n);
  } else {
    rc = cf_table2_bind(&c->out->model.regen, fsoc, soc.n, frpm, rpm.n, ftau, n);
  }
  c->out->model.regen_3d = three;
  if (rc != CF_OK) {
    snprintf(msg, sizeof msg, "table %s/regen_torque_opt_Nm rejected by the runtime (in single precision): %s", c->set,
             cf_strerror(rc));
    return rt_fail(c, msg);
  }
  /* The plant (ev/plant_tables.cpp). */
  /* every scalar of the list (plant_ev_tables.h); their bounds: rt_plant.c */
#define RT_EV_SCALAR(kind, field, id, unit, lo, lo_open, hi, desc) \
  rt_scalar(c, plant_ev_table(PLANT_EV_##id)->name, unit, &p->field) ||
  if (PLANT_EV_SCALARS(RT_EV_SCALAR) 0) return -1;
#undef RT_EV_SCALAR
  /* The pack's temperature must lie on the 3-D table's axis: no silent clamp
   * (the toolchain refuses it too, regen_tables_at_temperature). */
  if (three && !(p->battery_temperature_C >= temp.x[0] && p->battery_temperature_C <= temp.x[temp.n - 1])) {
    snprintf(msg, sizeof msg, "plant of %s: plant_battery_temperature_C = %.17g lies outside the regen table's battery_temperature_C axis %.17g .. %.17g C",
             c->set, p->battery_temperature_C, temp.x[0], temp.x[temp.n - 1]);
    return rt_fail(c, msg);
  }
  {
    plant_curve brake;
    if (rt_plant_curve(c, RT_EV(brake_force_N), &brake)) return -1;
    if (brake.x.n < 2 || brake.x.n > CF_BLEND_CURVE_MAX) {
      snprintf(msg, sizeof msg, "axis %s/plant_brake_pedal_frac has %lu points: the runtime takes 2 .. %d", c->set,
               (unsigned long)brake.x.n, CF_BLEND_CURVE_MAX);
      return rt_fail(c, msg);
    }
    p->brake_n = brake.x.n;
    for (i = 0; i < brake.x.n; ++i) {
      p->brake_pedal[i] = brake.x.x[i];
      p->brake_force_N[i] = brake.v[i];
    }
  }
  if (rt_plant_map(c, RT_EV(motor_drive_loss_W), &p->motor_drive_loss_W) ||
      rt_plant_map(c, RT_EV(motor_gen_loss_W), &p->motor_gen_loss_W) ||
      rt_plant_curve(c, RT_EV(motor_drive_torque_max_Nm), &p->motor_drive_torque_max_Nm) ||
      rt_plant_curve(c, RT_EV(battery_voc_V), &p->battery_voc_V) ||
      rt_plant_curve(c, RT_EV(battery_r_dis_ohm), &p->battery_r_dis_ohm) ||
      rt_plant_curve(c, RT_EV(battery_r_chg_ohm), &p->battery_r_chg_ohm) ||
      rt_plant_map(c, RT_EV(battery_voc_by_temperature_V), &p->battery_voc_by_temperature_V) ||
      rt_plant_map(c, RT_EV(battery_r_dis_by_temperature_ohm), &p->battery_r_dis_by_temperature_ohm) ||
      rt_plant_map(c, RT_EV(battery_r_chg_by_temperature_ohm), &p->battery_r_chg_by_temperature_ohm) ||
      rt_plant_curve(c, RT_EV(battery_capacity_by_temperature_Ah), &p->battery_capacity_by_temperature_Ah) ||
      rt_plant_curve(c, RT_EV(battery_coulombic_eff_by_temperature), &p->battery_coulombic_eff_by_temperature))
    return -1;
  {
    char why[256];
    const char *problem = rt_plant_problem(p, why, sizeof why);
    cf_blend_params bp;
    if (problem != NULL) {
      snprintf(msg, sizeof msg, "plant of %s: %s", c->set, problem);
      return rt_fail(c, msg);
    }
    rt_blend_params_of(p, CF_BRAKING_ACTIVE, &bp);
    rc = cf_blend_check_params(&bp);
    if (rc != CF_OK) {
      snprintf(msg, sizeof msg, "brake/blending tables of %s rejected by cf_blend_check_params: %s", c->set,
               cf_strerror(rc));
      return rt_fail(c, msg);
    }
  }
  return 0;
}

int rt_load_set(const char *source, const cf_ts_set *set, rt_loaded *out, char *err, size_t errlen) {
  rt_ctx c;
  int rc;
  memset(out, 0, sizeof *out);
  memset(&c, 0, sizeof c);
  c.file = source;
  c.out = out;
  c.err = err;
  c.errlen = errlen;
  c.h5 = set;
  c.set = set->name;
  if (strlen(set->name) >= sizeof out->model.name) {
    snprintf(err, errlen, "%s: the table set's name is longer than 63 characters", source);
    return -1;
  }
  /* The scooter's set is told by its plant (ems/scooter_plant_tables.hpp). */
  if (rt_has(&c, plant_scooter_table(PLANT_SCOOTER_scooter_mass_kg)->name)) {
    out->kind = RT_KIND_SCOOTER;
    snprintf(out->scooter.name, sizeof out->scooter.name, "%s", c.set);
    rc = rt_load_scooter(&c);
  } else if (rt_has(&c, "fuzzy_battery_power_kW")) {
    snprintf(err, errlen, "%s: %s is a fuzzy energy manager without the scooter's plant_* tables: calforge-rt needs "
             "them (write the file with calforge ems tune or calforge run)", source, c.set);
    rc = -1;
  } else {
    out->kind = RT_KIND_EV;
    snprintf(out->model.name, sizeof out->model.name, "%s", c.set);
    rc = rt_load_ev(&c);
  }
  if (rc != 0) rt_loaded_free(out);
  return rc;
}

void rt_loaded_free(rt_loaded *l) {
  size_t i;
  for (i = 0; i < l->n_owned; ++i) free(l->owned[i]);
  l->n_owned = 0;
}
