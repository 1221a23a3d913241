/* calforge-rt, embedded build: the model from the emitted C headers compiled
 * in — tables/<set>.h (the ECU's tables, as flashed) and tables/<set>_plant.h
 * (the plant, written by calforge beside it). No HDF5, no file. CF_RT_SET /
 * CF_RT_SET_UC name the set (lower / upper case), CF_RT_TABLES_HEADER /
 * CF_RT_PLANT_HEADER the two header files. An EV's set (the 2-D regen table)
 * by default; with CF_RT_SCOOTER defined, a scooter's (<name>_fuzzy: the
 * tuned fuzzy map, and the tuned stateful manager's two maps and scalars).
 *
 * The headers' arrays become a table set in memory (formats/table_set.h),
 * named, with units and axes, as the table file holds them, and the file
 * build's loader (rt_model/rt_load_set.c) checks and binds it: one loader, the same
 * checks, whichever way the tables arrive.
 *
 * The headers hold single-precision floats: they are widened back to double
 * here, so the plant (and the fuzzy map, which the ECU evaluates in cf_real)
 * carry float rounding (~6e-8 relative); the regen table is exactly the
 * flashed one either way (the loader narrows it back to the same floats).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plant_ev_tables.h"
#include "plant_scooter_tables.h"
#include "rt_load.h"
#include "rt_load_set.h"

#define RT_STR_(a) #a
#define RT_STR(a) RT_STR_(a)
#define RT_CAT_(a, b) a##b
#define RT_CAT(a, b) RT_CAT_(a, b)

/* CF_RT_TABLES_HEADER / CF_RT_PLANT_HEADER: "<set>.h" and "<set>_plant.h". */
#include CF_RT_TABLES_HEADER
#include CF_RT_PLANT_HEADER

int rt_load_reads_files(void) { return 0; }

/* A float of the header back to double: the shortest decimal that reads back
 * as this float, then parsed as a double. The header's floats are doubles
 * rounded once, so a parameter written as 0.2 or 9.525 comes back as exactly
 * that double rather than as 0.200000003 (which would, e.g., make 20 steps of
 * 0.01 s fall short of one 0.2 s blending sample and shift the hold). */
static double rt_widen1(float f) {
  char buf[32];
  int digits;
  for (digits = 1; digits <= 9; ++digits) {
    double d;
    snprintf(buf, sizeof buf, "%.*g", digits, (double)f);
    d = strtod(buf, NULL);
    if ((float)d == f) return d;
  }
  return (double)f;
}

/* The set being made; failed: out of memory. */
typedef struct {
  cf_ts_set *s;
  int failed;
} rt_emb;

static char *rt_dup(rt_emb *e, const char *s) {
  char *d = cf_ts_strdup(s);
  if (d == NULL) e->failed = 1;
  return d;
}

static double *rt_widened(rt_emb *e, const float *f, size_t n) {
  double *d = (double *)malloc((n ? n : 1) * sizeof *d);
  size_t i;
  if (d == NULL) {
    e->failed = 1;
    return NULL;
  }
  for (i = 0; i < n; ++i) d[i] = rt_widen1(f[i]);
  return d;
}

static cf_ts_table *rt_grow(rt_emb *e, cf_ts_table **list, size_t *n) {
  cf_ts_table *t = cf_ts_append(list, n);
  if (t == NULL) e->failed = 1;
  return t;
}

/* An axis (a dimension scale of the set): n breakpoints. */
static void rt_axis(rt_emb *e, const char *name, const char *unit, const float *v, size_t n) {
  cf_ts_table *t = e->failed ? NULL : rt_grow(e, &e->s->scales, &e->s->nscales);
  if (t == NULL) return;
  t->name = rt_dup(e, name);
  t->unit = rt_dup(e, unit);
  t->description = rt_dup(e, "");
  t->rank = 1;
  t->dims[0] = t->nvalues = n;
  t->values = rt_widened(e, v, n);
}

/* A table over the set's axes x (and y; NULL for a curve, both NULL for a
 * scalar), its n values row-major. An axis the set lacks is left out of the
 * table's axes, for the loader to report. */
static void rt_table(rt_emb *e, const char *name, const char *unit, const float *v, size_t n, const char *x,
                     const char *y) {
  const char *axes[2];
  cf_ts_table *t = e->failed ? NULL : rt_grow(e, &e->s->tables, &e->s->ntables);
  int d;
  if (t == NULL) return;
  axes[0] = x;
  axes[1] = y;
  t->name = rt_dup(e, name);
  t->unit = rt_dup(e, unit);
  t->description = rt_dup(e, "");
  t->nvalues = n;
  t->values = rt_widened(e, v, n);
  for (d = 0; d < 2 && axes[d] != NULL; ++d) {
    const cf_ts_table *a = cf_ts_scale_get(e->s, axes[d]);
    cf_ts_axis *ax = &t->axes[t->rank];
    if (a == NULL) continue;
    ax->name = rt_dup(e, a->name);
    ax->unit = rt_dup(e, a->unit);
    ax->description = rt_dup(e, "");
    ax->n = a->nvalues;
    ax->values = (double *)malloc(a->nvalues * sizeof *ax->values);
    if (ax->values == NULL) e->failed = 1;
    else memcpy(ax->values, a->values, a->nvalues * sizeof *ax->values);
    t->dims[t->rank++] = a->nvalues;
  }
}

static void rt_scalar_table(rt_emb *e, const char *name, const char *unit, float v) {
  rt_table(e, name, unit, &v, 1, NULL, NULL);
}

#define RT_COUNT(a) (sizeof(a) / sizeof((a)[0]))
/* ECU table <set>_<name>; plant table plant_<id> of the set <set>_plant. */
#define RT_T(name) RT_CAT(CF_RT_SET, RT_CAT(_, name))
#define RT_P(id) RT_CAT(CF_RT_SET, RT_CAT(_plant_plant_, id))

#ifndef CF_RT_SCOOTER
#define RT_LIST(id) plant_ev_table(PLANT_EV_##id)
#define RT_SCALARS PLANT_EV_SCALARS
#define RT_ARRAYS PLANT_EV_ARRAYS
#else
#define RT_LIST(id) plant_scooter_table(PLANT_SCOOTER_##id)
#define RT_SCALARS PLANT_SCOOTER_SCALARS
#define RT_ARRAYS PLANT_SCOOTER_ARRAYS
#endif

/* Plant array `t` of the list: an axis, or a table over the axes the list
 * names (added before it: the list puts an axis first). */
static void rt_plant_array(rt_emb *e, const plant_table_spec *t, const float *v, size_t n) {
  if (plant_table_rank(t) == 0) rt_axis(e, t->name, t->unit, v, n);
  else rt_table(e, t->name, t->unit, v, n, t->axes[0], t->axes[1]);
}

/* Every table of the plant's list, from the header's plant_<id>. */
#define RT_PLANT_SCALAR(kind, field, id, unit, lo, lo_open, hi, desc) rt_scalar_table(e, RT_LIST(id)->name, unit, RT_P(id));
#define RT_PLANT_ARRAY(id, unit, x, y, desc) rt_plant_array(e, RT_LIST(id), RT_P(id), RT_COUNT(RT_P(id)));

/* The compiled-in set, as the table file of the same set holds what the
 * runtime takes of it: the plant's list, then the ECU's tables. */
static void rt_make_set(rt_emb *e) {
  RT_SCALARS(RT_PLANT_SCALAR)
  RT_ARRAYS(RT_PLANT_ARRAY)
#ifndef CF_RT_SCOOTER
  rt_axis(e, "soc_pct", "%", RT_T(soc_pct), RT_COUNT(RT_T(soc_pct)));
  rt_axis(e, "motor_speed_rpm", "rpm", RT_T(motor_speed_rpm), RT_COUNT(RT_T(motor_speed_rpm)));
  rt_table(e, "regen_torque_opt_Nm", "N*m", RT_T(regen_torque_opt_Nm), RT_COUNT(RT_T(regen_torque_opt_Nm)), "soc_pct",
           "motor_speed_rpm");
#else
  rt_axis(e, "fuzzy_soc_pct", "%", RT_T(fuzzy_soc_pct), RT_COUNT(RT_T(fuzzy_soc_pct)));
  rt_axis(e, "fuzzy_motor_power_kW", "kW", RT_T(fuzzy_motor_power_kW), RT_COUNT(RT_T(fuzzy_motor_power_kW)));
  rt_table(e, "fuzzy_battery_power_kW", "kW", RT_T(fuzzy_battery_power_kW), RT_COUNT(RT_T(fuzzy_battery_power_kW)),
           "fuzzy_soc_pct", "fuzzy_motor_power_kW");
  rt_axis(e, "fuzzy_state_soc_pct", "%", RT_T(fuzzy_state_soc_pct), RT_COUNT(RT_T(fuzzy_state_soc_pct)));
  rt_axis(e, "fuzzy_state_motor_power_kW", "kW", RT_T(fuzzy_state_motor_power_kW),
          RT_COUNT(RT_T(fuzzy_state_motor_power_kW)));
  rt_table(e, "fuzzy_state_off_battery_power_kW", "kW", RT_T(fuzzy_state_off_battery_power_kW),
           RT_COUNT(RT_T(fuzzy_state_off_battery_power_kW)), "fuzzy_state_soc_pct", "fuzzy_state_motor_power_kW");
  rt_table(e, "fuzzy_state_on_battery_power_kW", "kW", RT_T(fuzzy_state_on_battery_power_kW),
           RT_COUNT(RT_T(fuzzy_state_on_battery_power_kW)), "fuzzy_state_soc_pct", "fuzzy_state_motor_power_kW");
  rt_scalar_table(e, "fuzzy_state_p_start_kW", "kW", RT_T(fuzzy_state_p_start_kW));
  rt_scalar_table(e, "fuzzy_state_p_stop_kW", "kW", RT_T(fuzzy_state_p_stop_kW));
  rt_scalar_table(e, "fuzzy_state_min_on_time_s", "s", RT_T(fuzzy_state_min_on_time_s));
#endif
}

int rt_load(const char *path, const rt_load_options *opt, rt_loaded *out, char *err, size_t errlen) {
  cf_ts_file file;
  rt_emb e;
  int rc = -1;
  (void)path;
  (void)opt;
  memset(out, 0, sizeof *out);
  file.nsets = 1;
  file.sets = (cf_ts_set *)calloc(1, sizeof *file.sets);
  e.s = file.sets;
  e.failed = file.sets == NULL;
  if (!e.failed) {
    file.sets->name = rt_dup(&e, RT_STR(CF_RT_SET));
    rt_make_set(&e);
  }
  if (e.failed)
    snprintf(err, errlen, "compiled-in tables of %s: out of memory", RT_STR(CF_RT_SET));
  else
    rc = rt_load_set("compiled-in tables", file.sets, out, err, errlen);
  if (file.sets != NULL) cf_ts_file_free(&file);
  return rc;
}
