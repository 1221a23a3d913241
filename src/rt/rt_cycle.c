#include "rt_cycle.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RT_KMH_PER_MPS 3.6
#define RT_MAX_SAMPLES 100000000u /* as calforge's limit: 1e8 samples */

static int rt_blank(char c) { return c == ' ' || c == '\t'; }

/* Trims blanks and a trailing CR in place: [*b, *e). */
static void rt_trim(const char **b, const char **e) {
  while (*b < *e && rt_blank(**b)) ++*b;
  while (*e > *b && (rt_blank((*e)[-1]) || (*e)[-1] == '\r')) --*e;
}

/* Full-consumption parse of [b, e); a leading '+' accepted; hex, inf, nan
 * and trailing text are not. 0 on success. */
static int rt_parse_number(const char *b, const char *e, double *out) {
  char buf[128];
  char *end = NULL;
  size_t n = (size_t)(e - b);
  size_t i;
  double v;
  if (n == 0 || n >= sizeof buf) return -1;
  memcpy(buf, b, n);
  buf[n] = '\0';
  for (i = 0; i < n; ++i) {  /* digits, sign, point, exponent only: no hex/inf/nan */
    const char c = buf[i];
    if (!((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E')) return -1;
  }
  errno = 0;
  v = strtod(buf, &end);
  if (end != buf + n || errno == ERANGE || !isfinite(v)) return -1;
  *out = v + 0.0; /* -0 -> +0 */
  return 0;
}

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

static int rt_grow(rt_cycle *c, size_t *cap) {
  size_t nc = *cap ? *cap * 2 : 1024;
  double *t, *v, *g;
  if (nc > RT_MAX_SAMPLES) return -1;
  t = (double *)realloc(c->time_s, nc * sizeof *t);
  if (t) c->time_s = t;
  v = (double *)realloc(c->speed_mps, nc * sizeof *v);
  if (v) c->speed_mps = v;
  g = (double *)realloc(c->grade_rad, nc * sizeof *g);
  if (g) c->grade_rad = g;
  if (!t || !v || !g) return -1;
  *cap = nc;
  return 0;
}

int rt_cycle_load(const char *path, rt_cycle *c, char *err, size_t errlen) {
  FILE *f;
  char line[4096];
  long lineno = 0;
  int ncols = 0;
  size_t cap = 0;
  long blank_at = 0; /* first blank line seen after data (0: none) */
  memset(c, 0, sizeof *c);
  rt_stem(path, c->name, sizeof c->name);
  f = fopen(path, "rb");
  if (f == NULL) {
    snprintf(err, errlen, "%s: cannot open the cycle file: %s", path, strerror(errno));
    return -1;
  }
  while (fgets(line, sizeof line, f) != NULL) {
    const char *b = line, *e;
    size_t len = strlen(line);
    ++lineno;
    if (len == sizeof line - 1 && line[len - 1] != '\n') {
      snprintf(err, errlen, "%s:%ld:1: line longer than %u characters", path, lineno, (unsigned)(sizeof line - 2));
      goto fail;
    }
    if (len > 0 && line[len - 1] == '\n') line[--len] = '\0';
    if (lineno == 1 && len >= 3 && (unsigned char)line[0] == 0xEF && (unsigned char)line[1] == 0xBB &&
        (unsigned char)line[2] == 0xBF)
      b += 3;
    e = line + len;
    {
      const char *tb = b, *te = e;
      rt_trim(&tb, &te);
      if (tb == te) { /* blank */
        if (lineno == 1) {
          snprintf(err, errlen, "%s:1:1: missing header: expected time_s,speed_kmh[,grade_pct]", path);
          goto fail;
        }
        if (blank_at == 0) blank_at = lineno;
        continue;
      }
    }
    if (blank_at != 0) {
      snprintf(err, errlen, "%s:%ld:1: blank line between rows (truncated or pasted-together file?)", path, blank_at);
      goto fail;
    }
    {
      /* split into at most 4 cells */
      const char *cb[4], *ce[4];
      int n = 0;
      const char *p = b;
      while (1) {
        const char *comma = memchr(p, ',', (size_t)(e - p));
        const char *end = comma ? comma : e;
        if (n < 4) {
          cb[n] = p;
          ce[n] = end;
          rt_trim(&cb[n], &ce[n]);
        }
        ++n;
        if (!comma) break;
        p = comma + 1;
      }
      if (lineno == 1) {
        static const char *const cols[3] = {"time_s", "speed_kmh", "grade_pct"};
        int k, ok = (n == 2 || n == 3);
        for (k = 0; ok && k < n; ++k)
          ok = (size_t)(ce[k] - cb[k]) == strlen(cols[k]) && memcmp(cb[k], cols[k], strlen(cols[k])) == 0;
        if (!ok) {
          snprintf(err, errlen, "%s:1:1: header is not a cycle header: expected time_s,speed_kmh[,grade_pct]", path);
          goto fail;
        }
        ncols = n;
        continue;
      }
      if (n != ncols) {
        snprintf(err, errlen, "%s:%ld:1: row has %d cells: expected %d (%s)", path, lineno, n, ncols,
                 ncols == 3 ? "time_s,speed_kmh,grade_pct" : "time_s,speed_kmh");
        goto fail;
      }
      {
        double v[3] = {0.0, 0.0, 0.0};
        int k;
        static const char *const cols[3] = {"time_s", "speed_kmh", "grade_pct"};
        for (k = 0; k < n; ++k) {
          if (rt_parse_number(cb[k], ce[k], &v[k]) != 0) {
            snprintf(err, errlen, "%s:%ld:%ld: %s = \"%.*s\": not a finite number", path, lineno,
                     (long)(cb[k] - line) + 1, cols[k], (int)(ce[k] - cb[k]), cb[k]);
            goto fail;
          }
        }
        if (c->n > 0 && !(v[0] > c->time_s[c->n - 1])) {
          snprintf(err, errlen, "%s:%ld:%ld: time_s = %.17g: must be greater than the previous time %.17g", path,
                   lineno, (long)(cb[0] - line) + 1, v[0], c->time_s[c->n - 1]);
          goto fail;
        }
        if (v[1] < 0.0) {
          snprintf(err, errlen, "%s:%ld:%ld: speed_kmh = %.17g: must be >= 0", path, lineno,
                   (long)(cb[1] - line) + 1, v[1]);
          goto fail;
        }
        if (c->n == cap && rt_grow(c, &cap) != 0) {
          snprintf(err, errlen, "%s:%ld:1: too many samples (out of memory or above 1e8)", path, lineno);
          goto fail;
        }
        c->time_s[c->n] = v[0];
        c->speed_mps[c->n] = v[1] / RT_KMH_PER_MPS;
        c->grade_rad[c->n] = ncols == 3 ? atan(v[2] / 100.0) : 0.0;
        ++c->n;
      }
    }
  }
  if (ferror(f)) {
    snprintf(err, errlen, "%s: read error", path);
    goto fail;
  }
  fclose(f);
  if (lineno == 0) {
    snprintf(err, errlen, "%s:1:1: missing header: expected time_s,speed_kmh[,grade_pct]", path);
    rt_cycle_free(c);
    return -1;
  }
  if (c->n < 2) {
    snprintf(err, errlen, "%s: a cycle needs at least 2 samples, the file has %lu", path, (unsigned long)c->n);
    rt_cycle_free(c);
    return -1;
  }
  return 0;
fail:
  fclose(f);
  rt_cycle_free(c);
  return -1;
}
