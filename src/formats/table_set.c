/* A table set in memory: table_set.h. */
#include "table_set.h"

#include <stdlib.h>
#include <string.h>

static void ts_attrs_free(cf_ts_attr *a, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i) {
    free(a[i].key);
    free(a[i].value);
  }
  free(a);
}

static void ts_tables_free(cf_ts_table *t, size_t n) {
  size_t i;
  int d;
  for (i = 0; i < n; ++i) {
    free(t[i].name);
    free(t[i].unit);
    free(t[i].description);
    free(t[i].values);
    for (d = 0; d < CF_TS_MAX_RANK; ++d) {
      free(t[i].axes[d].name);
      free(t[i].axes[d].unit);
      free(t[i].axes[d].description);
      free(t[i].axes[d].values);
    }
    ts_attrs_free(t[i].attrs, t[i].nattrs);
  }
  free(t);
}

void cf_ts_file_free(cf_ts_file *f) {
  size_t i;
  for (i = 0; i < f->nsets; ++i) {
    free(f->sets[i].name);
    ts_attrs_free(f->sets[i].attrs, f->sets[i].nattrs);
    ts_tables_free(f->sets[i].tables, f->sets[i].ntables);
    ts_tables_free(f->sets[i].scales, f->sets[i].nscales);
  }
  free(f->sets);
  memset(f, 0, sizeof *f);
}

const char *cf_ts_attr_get(const cf_ts_attr *a, size_t n, const char *key) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (strcmp(a[i].key, key) == 0) return a[i].value;
  return NULL;
}

static const cf_ts_table *ts_find(const cf_ts_table *t, size_t n, const char *name) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (strcmp(t[i].name, name) == 0) return &t[i];
  return NULL;
}

const cf_ts_table *cf_ts_table_get(const cf_ts_set *s, const char *name) { return ts_find(s->tables, s->ntables, name); }
const cf_ts_table *cf_ts_scale_get(const cf_ts_set *s, const char *name) { return ts_find(s->scales, s->nscales, name); }


cf_ts_table *cf_ts_append(cf_ts_table **list, size_t *n) {
  cf_ts_table *grown = (cf_ts_table *)realloc(*list, (*n + 1) * sizeof *grown);
  if (grown == NULL) return NULL;
  *list = grown;
  memset(&grown[*n], 0, sizeof grown[*n]);
  return &grown[(*n)++];
}

char *cf_ts_strdup(const char *s) {
  const size_t n = strlen(s) + 1;
  char *d = (char *)malloc(n);
  if (d != NULL) memcpy(d, s, n);
  return d;
}
