/* The canonical form of a table set's content: the text whose SHA-256 is the
 * set's content_sha256 attribute in a calforge table file. Written once:
 * calforge (core/table_set.cpp, TableSet::content_sha256) forms it from the
 * set in memory when it writes the file, the table file's reader
 * (h5/table_set_h5.c, for read_h5 and calforge-rt) from the file it reads to
 * check it. A change here changes every hash.
 *
 * The form, fed as it is produced:
 *   "calforge table set content v1\n"
 *   put(set, name) put(description, the set's)   put(k, v) = "k <bytes>:v\n"
 *   "tables <n>\n", then per table:
 *     put(table) put(unit) put(description) "axes <n>\n"
 *     per axis: put(axis) put(unit) put(description) numbers(breakpoints)
 *     numbers(values)                                numbers = "k <n> v1 v2 ...\n", %.17g
 *     "attributes <n>\n", per attribute (in key order): put(key) put(value)
 * Length-prefixed strings, so no two different sets have the same form.
 *
 * Plain C99; no heap; the bytes go to the caller's feed (a string, a digest).
 */
#ifndef CF_FORMATS_TABLE_HASH_FORM_H
#define CF_FORMATS_TABLE_HASH_FORM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef void (*cf_hash_feed)(void *ctx, const char *bytes, size_t n);

typedef struct {
  const char *name;
  const char *unit;
  const char *description;
  const double *breakpoints;
  size_t n;
} cf_hash_axis;

typedef struct {
  const char *key;
  const char *value;
} cf_hash_attribute;

typedef struct {
  const char *name;
  const char *unit;
  const char *description;
  const cf_hash_axis *axes;
  size_t naxes;
  const double *values;
  size_t nvalues;
  const cf_hash_attribute *attributes; /* in key order (strcmp) */
  size_t nattributes;
} cf_hash_table;

/* The form's start: its version line, the set's name and description, and
 * how many tables follow. */
void cf_hash_form_set(cf_hash_feed feed, void *ctx, const char *set, const char *description, size_t ntables);

/* One table, in the set's order. */
void cf_hash_form_table(cf_hash_feed feed, void *ctx, const cf_hash_table *t);

#ifdef __cplusplus
}
#endif

#endif /* CF_FORMATS_TABLE_HASH_FORM_H */
