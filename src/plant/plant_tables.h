/* The plant tables' common shape: one table of a plant set (name, unit,
 * description and, for a scalar, the bounds its value must lie in; for an
 * array, the axes it lies over), and the
 * one bound check both vehicles' problem checks use. The lists themselves are
 * plant_ev_tables.h and plant_scooter_tables.h (X-macros: the writers in
 * ev/plant_tables.cpp and ems/scooter_plant_tables.cpp, calforge-rt's HDF5
 * readers, the embedded builds and the problem checks all expand them).
 *
 * Plain C99, valid C++. */
#ifndef PLANT_TABLES_H
#define PLANT_TABLES_H

#include <math.h>
#include <stdio.h>

/* The kinds of a scalar: a real in bounds, or a 0/1 flag stored as a real. */
#define PLANT_REAL 0
#define PLANT_FLAG 1
/* "no upper bound" */
#define PLANT_NO_MAX HUGE_VAL

typedef struct {
  const char *name;        /* "plant_<id>": the dataset / TableSet name */
  const char *unit;        /* as written into the file ("-": none) */
  const char *description; /* as written into the file */
  int kind;                /* PLANT_REAL or PLANT_FLAG; arrays: PLANT_REAL */
  double min;              /* scalars: min <= v (min < v if min_open) */
  int min_open;
  double max;              /* scalars: v <= max (PLANT_NO_MAX: none) */
  /* Arrays: the names of the axes of dimensions 0 and 1 (NULL past the
   * table's rank; both NULL: the array is itself an axis, a dimension scale
   * of the set). Scalars: both NULL. */
  const char *axes[2];
} plant_table_spec;

/* The rank of array `t` over its axes (0: an axis or a scalar). */
static inline int plant_table_rank(const plant_table_spec *t) { return t->axes[0] == NULL ? 0 : (t->axes[1] == NULL ? 1 : 2); }

/* NULL if scalar `v` keeps the rule of `t`, else `buf` holding
 * "<name> = <v>: must be ..." (one line, the rule with its unit). */
static inline const char *plant_table_bound_problem(const plant_table_spec *t, double v, char *buf, size_t len) {
  const char *u = t->unit[0] == '-' && t->unit[1] == '\0' ? "" : t->unit;
  const char *sp = u[0] != '\0' ? " " : "";
  if (t->kind == PLANT_FLAG) {
    if (v == 0.0 || v == 1.0) return NULL;
    if (buf == NULL || len == 0) return t->name; /* no room for the sentence: the name at least */
    snprintf(buf, len, "%s = %g: must be 0 or 1", t->name, v);
    return buf;
  }
  if (isfinite(v) && (t->min_open ? v > t->min : v >= t->min) && v <= t->max) return NULL;
  if (buf == NULL || len == 0) return t->name; /* no room for the sentence: the name at least */
  if (t->max == PLANT_NO_MAX)
    snprintf(buf, len, "%s = %g: must be finite and %s %g%s%s", t->name, v, t->min_open ? ">" : ">=", t->min, sp, u);
  else if (t->min_open)
    snprintf(buf, len, "%s = %g: must be in (%g, %g]%s%s", t->name, v, t->min, t->max, sp, u);
  else
    snprintf(buf, len, "%s = %g: must be in %g .. %g%s%s", t->name, v, t->min, t->max, sp, u);
  return buf;
}

#endif /* PLANT_TABLES_H */
