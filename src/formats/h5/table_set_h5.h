/* Reading a calforge table file (HDF5; its layout: core/hdf5_io.hpp), once,
 * for calforge (core/hdf5_io.cpp read_h5) and calforge-rt (rt/rt_h5.c).
 *
 * cf_h5_read opens the file and reads every table set into memory as the
 * file holds it: each set's string attributes, its tables (datasets that are
 * not dimension scales, in link creation order) with the axis attached to
 * each dimension, and its dimension scales by link name. It checks the
 * layout only (groups of float/integer datasets, one axis a dimension whose
 * length matches, string attributes); what the values must be (finite,
 * increasing axes, units) is each program's to check. A damaged file is
 * named as such: checksum mismatch, truncation, no HDF5 signature.
 *
 * cf_h5_set_check_hash compares a set's content_sha256 attribute with the
 * SHA-256 of its tables in the canonical form (../table_hash_form.h).
 *
 * Messages go to the caller's buffer without the file name (the caller adds
 * it in its own form: "<file>: <message>"). The serial HDF5 library is not
 * thread-safe: callers that read from threads serialise the calls.
 *
 * Plain C99 over the HDF5 C library (and its dimension scales) and
 * libcrypto's SHA-256.
 */
#ifndef CF_FORMATS_TABLE_SET_H5_H
#define CF_FORMATS_TABLE_SET_H5_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CF_H5_MAX_RANK 3

typedef struct {
  char *key;
  char *value;
} cf_h5_attr;

/* The axis (dimension scale) attached to one dimension of a table. */
typedef struct {
  char *name; /* the scale's name */
  char *unit, *description; /* "" where the attribute is absent */
  double *values;
  size_t n;
} cf_h5_axis;

/* A dataset: a table, or (in cf_h5_set.scales) a dimension scale. */
typedef struct {
  char *name; /* link name in the set */
  char *unit, *description; /* "" where absent */
  int rank;  /* 0 (scalar) .. CF_H5_MAX_RANK */
  size_t dims[CF_H5_MAX_RANK];
  double *values; /* row-major, last dimension fastest */
  size_t nvalues;
  cf_h5_axis axes[CF_H5_MAX_RANK]; /* tables: dimension d's axis; scales: none */
  cf_h5_attr *attrs; /* tables: the "attr:<key>" attributes, prefix removed, in key order */
  size_t nattrs;
} cf_h5_table;

typedef struct {
  char *name;
  /* The attributes calforge writes on a set, those present: description,
   * tool, tool_version, git_commit, config_name, inputs_sha256,
   * content_sha256, then "input_sha256:<file>" and "setting:<key>" in name
   * order (prefix kept). */
  cf_h5_attr *attrs;
  size_t nattrs;
  cf_h5_table *tables; /* link creation order (name order in a file without it) */
  size_t ntables;
  cf_h5_table *scales; /* the dimension scales, same order */
  size_t nscales;
} cf_h5_set;

typedef struct {
  cf_h5_set *sets; /* the root's groups, in order; other root objects are skipped */
  size_t nsets;
} cf_h5_file;

/* Reads `path` into *out. 0; or -1 with one line in msg (out left empty). A
 * file without a table set is an error. */
int cf_h5_read(const char *path, cf_h5_file *out, char *msg, size_t msglen);
void cf_h5_file_free(cf_h5_file *f);

/* The value of attribute `key` among a[0..n), NULL if absent. */
const char *cf_h5_attr_get(const cf_h5_attr *a, size_t n, const char *key);
/* Table or scale `name` of the set, NULL if the set has none. */
const cf_h5_table *cf_h5_table_get(const cf_h5_set *s, const char *name);
const cf_h5_table *cf_h5_scale_get(const cf_h5_set *s, const char *name);

/* The content check of a read set:
 *    0  its content_sha256 matches its tables (msg "");
 *    1  it has none and allow_unhashed: msg is the note to print
 *       ("table set <set> has no content_sha256: read unchecked (--allow-unhashed)");
 *   -1  msg is the problem (no content_sha256, or one that does not match). */
int cf_h5_set_check_hash(const cf_h5_set *s, int allow_unhashed, char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif

#endif /* CF_FORMATS_TABLE_SET_H5_H */
