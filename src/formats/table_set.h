/* A table set in memory as a table file holds it (layout: core/hdf5_io.hpp),
 * in plain C99: what the table file's reader (h5/table_set_h5.h) hands back,
 * and what calforge-rt's embedded build makes of its compiled-in headers, so
 * that one loader (rt_model/rt_load_set.c) checks and binds both. Everything is on
 * the heap and owned by the cf_ts_file; cf_ts_file_free frees it.
 */
#ifndef CF_FORMATS_TABLE_SET_H
#define CF_FORMATS_TABLE_SET_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CF_TS_MAX_RANK 3

typedef struct {
  char *key;
  char *value;
} cf_ts_attr;

/* The axis (dimension scale) attached to one dimension of a table. */
typedef struct {
  char *name; /* the scale's name */
  char *unit, *description; /* "" where the attribute is absent */
  double *values;
  size_t n;
} cf_ts_axis;

/* A dataset: a table, or (in cf_ts_set.scales) a dimension scale. */
typedef struct {
  char *name; /* link name in the set */
  char *unit, *description; /* "" where absent */
  int rank;  /* 0 (scalar) .. CF_TS_MAX_RANK */
  size_t dims[CF_TS_MAX_RANK];
  double *values; /* row-major, last dimension fastest */
  size_t nvalues;
  cf_ts_axis axes[CF_TS_MAX_RANK]; /* tables: dimension d's axis; scales: none */
  cf_ts_attr *attrs; /* tables: the "attr:<key>" attributes, prefix removed, in key order */
  size_t nattrs;
} cf_ts_table;

typedef struct {
  char *name;
  /* The attributes calforge writes on a set, those present: description,
   * tool, tool_version, git_commit, config_name, inputs_sha256,
   * content_sha256, then "input_sha256:<file>" and "setting:<key>" in name
   * order (prefix kept). */
  cf_ts_attr *attrs;
  size_t nattrs;
  cf_ts_table *tables; /* link creation order (name order in a file without it) */
  size_t ntables;
  cf_ts_table *scales; /* the dimension scales, same order */
  size_t nscales;
} cf_ts_set;

typedef struct {
  cf_ts_set *sets; /* the root's groups, in order; other root objects are skipped */
  size_t nsets;
} cf_ts_file;

void cf_ts_file_free(cf_ts_file *f);

/* For whoever builds a set: a table appended to list[0..n), zeroed (NULL if
 * out of memory, the list unchanged), and a heap copy of a string (NULL if
 * out of memory). */
cf_ts_table *cf_ts_append(cf_ts_table **list, size_t *n);
char *cf_ts_strdup(const char *s);

/* The value of attribute `key` among a[0..n), NULL if absent. */
const char *cf_ts_attr_get(const cf_ts_attr *a, size_t n, const char *key);
/* Table or scale `name` of the set, NULL if the set has none. */
const cf_ts_table *cf_ts_table_get(const cf_ts_set *s, const char *name);
const cf_ts_table *cf_ts_scale_get(const cf_ts_set *s, const char *name);

#ifdef __cplusplus
}
#endif

#endif /* CF_FORMATS_TABLE_SET_H */
