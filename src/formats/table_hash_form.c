/* The canonical form of a table set's content; see table_hash_form.h. */
#include "table_hash_form.h"

#include <stdio.h>
#include <string.h>

static void feed_str(cf_hash_feed feed, void *ctx, const char *s) { feed(ctx, s, strlen(s)); }

/* "key <bytes>:value\n" */
static void put(cf_hash_feed feed, void *ctx, const char *key, const char *value) {
  char head[32];
  const size_t n = strlen(value);
  snprintf(head, sizeof head, " %lu:", (unsigned long)n);
  feed_str(feed, ctx, key);
  feed_str(feed, ctx, head);
  feed(ctx, value, n);
  feed(ctx, "\n", 1);
}

/* "key <n>\n" */
static void put_count(cf_hash_feed feed, void *ctx, const char *key, size_t n) {
  char line[32];
  feed_str(feed, ctx, key);
  snprintf(line, sizeof line, " %lu\n", (unsigned long)n);
  feed_str(feed, ctx, line);
}

/* "key <n> v1 v2 ...\n", each %.17g (round-trips a double) */
static void put_numbers(cf_hash_feed feed, void *ctx, const char *key, const double *v, size_t n) {
  char num[40];
  size_t i;
  feed_str(feed, ctx, key);
  snprintf(num, sizeof num, " %lu", (unsigned long)n);
  feed_str(feed, ctx, num);
  for (i = 0; i < n; ++i) {
    snprintf(num, sizeof num, " %.17g", v[i]);
    feed_str(feed, ctx, num);
  }
  feed(ctx, "\n", 1);
}

void cf_hash_form_set(cf_hash_feed feed, void *ctx, const char *set, const char *description, size_t ntables) {
  feed_str(feed, ctx, "calforge table set content v1\n");
  put(feed, ctx, "set", set);
  put(feed, ctx, "description", description);
  put_count(feed, ctx, "tables", ntables);
}

void cf_hash_form_table(cf_hash_feed feed, void *ctx, const cf_hash_table *t) {
  size_t i;
  put(feed, ctx, "table", t->name);
  put(feed, ctx, "unit", t->unit);
  put(feed, ctx, "description", t->description);
  put_count(feed, ctx, "axes", t->naxes);
  for (i = 0; i < t->naxes; ++i) {
    const cf_hash_axis *a = &t->axes[i];
    put(feed, ctx, "axis", a->name);
    put(feed, ctx, "unit", a->unit);
    put(feed, ctx, "description", a->description);
    put_numbers(feed, ctx, "breakpoints", a->breakpoints, a->n);
  }
  put_numbers(feed, ctx, "values", t->values, t->nvalues);
  put_count(feed, ctx, "attributes", t->nattributes);
  for (i = 0; i < t->nattributes; ++i) {
    put(feed, ctx, "key", t->attributes[i].key);
    put(feed, ctx, "value", t->attributes[i].value);
  }
}
