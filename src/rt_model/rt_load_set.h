/* The runtime's model from a table set in memory (formats/table_set.h),
 * whether read from a table file (calforge-rt's rt_h5.c, calforge validate)
 * or made of the compiled-in headers (rt_embedded.c): rt_load_set, and the
 * checked dataset readers it
 * and rt_load_set_scooter.c (the scooter set) share. Each reader returns 0,
 * or -1 with one line in the context's err naming the source, the
 * set/dataset and the rule broken; the arrays they return are copies owned
 * by the rt_loaded being filled. */
#ifndef RT_LOAD_SET_H
#define RT_LOAD_SET_H

#include "table_set.h"

#include "plant_tables.h"
#include "rt_model.h"
#include "rt_scooter_model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RT_LOAD_MAX_OWNED 64

/* What a table file holds: the EV's regen table and plant, or the scooter's
 * fuzzy energy manager and plant (told apart by the plant's tables). */
typedef enum { RT_KIND_EV = 0, RT_KIND_SCOOTER = 1 } rt_kind;

typedef struct {
  rt_kind kind;
  rt_model model;            /* kind RT_KIND_EV */
  rt_scooter_model scooter;  /* kind RT_KIND_SCOOTER */
  void *owned[RT_LOAD_MAX_OWNED]; /* heap arrays the model points into */
  size_t n_owned;
} rt_loaded;


/* Loads and checks the model from `set`; `source` names it in messages (the
 * table file's path, or what the embedded build holds). 0, or -1 with one
 * line in err (and *out freed). */
int rt_load_set(const char *source, const cf_ts_set *set, rt_loaded *out, char *err, size_t errlen);
void rt_loaded_free(rt_loaded *l);

#define RT_LIST_AXES_MAX 16

typedef struct {
  const char *file;        /* the source, first in every message */
  const char *set;         /* the set's name */
  const cf_ts_set *h5;     /* the set */
  /* The plant's list (plant_ev_table / plant_scooter_table) and the axes of
   * it read so far, each once (the tables over it share its breakpoints). */
  const plant_table_spec *(*list)(int);
  int list_count;
  struct {
    const char *name;
    plant_axis axis;
  } axes[RT_LIST_AXES_MAX];
  size_t naxes;
  rt_loaded *out;
  char *err;
  size_t errlen;
} rt_ctx;

/* err = "<file>: <what>"; returns -1. */
int rt_fail(rt_ctx *c, const char *what);
/* 1 if the set has a table or axis `name`. */
int rt_has(const rt_ctx *c, const char *name);
/* Dataset `name` of rank `rank` (0 scalar, 1 curve, 2 map) with unit
 * `unit`: present, of that rank and unit, finite; dims out. */
int rt_read(rt_ctx *c, const char *name, int rank, const char *unit, size_t dims[3], double **values);
int rt_scalar(rt_ctx *c, const char *name, const char *unit, double *out);
/* An axis: rank 1, strictly increasing. */
int rt_axis_read(rt_ctx *c, const char *name, const char *unit, plant_axis *a);
/* Dimension d of `table` has as many points as its axis (`rt_check_dim`:
 * and that axis is attached to it as its dimension scale). */
int rt_check_size(rt_ctx *c, const char *table, unsigned d, const char *axis, size_t got, size_t want);
int rt_check_dim(rt_ctx *c, const char *table, unsigned d, const char *axis, size_t got, size_t want);
/* A curve over axis x / a map over axes x, y (as rt_axis_read returned them,
 * names set): the sizes match and the file attaches those axes. */
int rt_curve_read(rt_ctx *c, const char *name, const char *unit, const plant_axis *x, plant_curve *out);
int rt_map_read(rt_ctx *c, const char *name, const char *unit, const plant_axis *x, const plant_axis *y, plant_map *out);

/* Plant array `t` of the ctx's list, a curve or a map, over the axes the
 * list names (plant_table_spec::axes), each read as rt_axis_read does. */
int rt_plant_curve(rt_ctx *c, const plant_table_spec *t, plant_curve *out);
int rt_plant_map(rt_ctx *c, const plant_table_spec *t, plant_map *out);

/* The scooter set into c->out->scooter (rt_load_set_scooter.c). */
int rt_load_scooter(rt_ctx *c);

#ifdef __cplusplus
}
#endif

#endif /* RT_LOAD_SET_H */
