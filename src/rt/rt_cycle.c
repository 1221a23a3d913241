#include "rt_cycle.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cycle_csv.h"
#include "plant_cycle.h"

static void rt_stem(const char *path, char *name, size_t len) {
  const char *s = strrchr(path, '/');
  const char *dot;
  size_t n;
  s = s ? s + 1 : path;
  dot = strrchr(s, '.');
  n = dot && dot != s ? (size_t)(dot - s) : strlen(s);
  if (n >= len) n = len - 1;
  memcpy(name, s, n);
  name[n] = '\0';
}

void rt_cycle_free(rt_cycle *c) {
  free(c->time_s);
  free(c->speed_mps);
  free(c->grade_rad);
  c->time_s = c->speed_mps = c->grade_rad = NULL;
  c->n = 0;
}

/* The parse's sink: the samples into the cycle's arrays, the problems as
 * lines "file:line:col: what" into the caller's buffer. */
typedef struct {
  rt_cycle *c;
  size_t cap;
  const char *path;
  char *err;
  size_t errlen;
  size_t used;
  size_t used_at_limit; /* s->used after the first CF_CYCLE_CSV_LISTED_PROBLEMS */
  long listed;
  int full; /* a line did not fit: nothing more is appended */
  int too_many;
} rt_cycle_sink;

/* Appends one line (the separating '\n' before it); a line that does not fit
 * whole is left out, and so is every line after it. */
static void rt_appendf(rt_cycle_sink *s, const char *fmt, ...) {
  va_list ap;
  int n;
  const size_t sep = s->used > 0 ? 1 : 0;
  if (s->full || s->used + sep >= s->errlen) {
    s->full = 1;
    return;
  }
  if (sep) s->err[s->used] = '\n';
  va_start(ap, fmt);
  n = vsnprintf(s->err + s->used + sep, s->errlen - s->used - sep, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= s->errlen - s->used - sep) {
    s->err[s->used] = '\0';
    s->full = 1;
    return;
  }
  s->used += sep + (size_t)n;
}

static void rt_on_problem(void *ctx, long line, long column, const char *message) {
  rt_cycle_sink *s = (rt_cycle_sink *)ctx;
  if (s->listed == CF_CYCLE_CSV_LISTED_PROBLEMS) s->used_at_limit = s->used;
  if (s->listed++ > CF_CYCLE_CSV_LISTED_PROBLEMS) return;
  rt_appendf(s, "%s:%ld:%ld: %s", s->path, line, column, message);
}

static int rt_on_sample(void *ctx, double t, double v, double g) {
  rt_cycle_sink *s = (rt_cycle_sink *)ctx;
  rt_cycle *c = s->c;
  if (c->n == s->cap) {
    const size_t nc = s->cap ? s->cap * 2 : 1024;
    double *a;
    if (nc > (size_t)PLANT_CYCLE_MAX_SAMPLES) {
      s->too_many = 1;
      return 1;
    }
    if ((a = (double *)realloc(c->time_s, nc * sizeof *a)) == NULL) return 1;
    c->time_s = a;
    if ((a = (double *)realloc(c->speed_mps, nc * sizeof *a)) == NULL) return 1;
    c->speed_mps = a;
    if ((a = (double *)realloc(c->grade_rad, nc * sizeof *a)) == NULL) return 1;
    c->grade_rad = a;
    s->cap = nc;
  }
  c->time_s[c->n] = t;
  c->speed_mps[c->n] = v;
  c->grade_rad[c->n] = g;
  ++c->n;
  return 0;
}

/* The whole file into a heap buffer; NULL (and err) on failure. */
static char *rt_read_file(const char *path, size_t *len, char *err, size_t errlen) {
  FILE *f = fopen(path, "rb");
  char *buf = NULL;
  size_t cap = 0, n = 0;
  if (f == NULL) {
    snprintf(err, errlen, "%s: cannot open the cycle file: %s", path, strerror(errno));
    return NULL;
  }
  for (;;) {
    size_t got;
    if (n == cap) {
      char *b = (char *)realloc(buf, cap = cap ? cap * 2 : 65536);
      if (b == NULL) {
        snprintf(err, errlen, "%s: out of memory reading the cycle file", path);
        break;
      }
      buf = b;
    }
    got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) {
      if (ferror(f)) {
        snprintf(err, errlen, "%s: read error", path);
        break;
      }
      fclose(f);
      *len = n;
      return buf;
    }
  }
  fclose(f);
  free(buf);
  return NULL;
}

int rt_cycle_load(const char *path, rt_cycle *c, char *err, size_t errlen) {
  rt_cycle_sink s;
  cf_cycle_csv_sink sink;
  size_t len = 0;
  long problems;
  char *text;
  memset(c, 0, sizeof *c);
  rt_stem(path, c->name, sizeof c->name);
  text = rt_read_file(path, &len, err, errlen);
  if (text == NULL) return -1;
  memset(&s, 0, sizeof s);
  s.c = c;
  s.path = path;
  s.err = err;
  s.errlen = errlen;
  if (errlen > 0) err[0] = '\0';
  sink.ctx = &s;
  sink.problem = rt_on_problem;
  sink.sample = rt_on_sample;
  problems = cf_cycle_csv_parse(text, len, &sink);
  free(text);
  if (problems == 0) return 0;
  if (problems < 0) {
    snprintf(err, errlen, "%s: %s", path,
             s.too_many ? "too many samples: more than the limit of 1e8" : "out of memory reading the cycle file");
  } else if (problems > CF_CYCLE_CSV_LISTED_PROBLEMS + 1) {
    s.used = s.used_at_limit; /* the 21st goes: the count says it */
    if (errlen > 0) err[s.used] = '\0';
    s.full = 0;
    rt_appendf(&s, "%s: ... and %ld more problems", path, problems - CF_CYCLE_CSV_LISTED_PROBLEMS);
  }
  rt_cycle_free(c);
  return -1;
}
