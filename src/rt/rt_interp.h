/* calforge-rt: the plant's clamped lookups with an interval hint, inline so
 * that the simulation step (rt_sim.c) pays no call for them. The values are
 * those of rt_curve_at / rt_map_at (rt_plant.c, binary search) bit for bit:
 * the hint only changes where the interval search starts. A simulator's
 * queries move little from one step to the next, so the hinted interval
 * usually holds the query and the search costs two comparisons.
 *
 * Plain C99 (static inline), no state beyond the caller's hints.
 */
#ifndef RT_INTERP_H
#define RT_INTERP_H

#include <stddef.h>

#include "rt_model.h"

/* The search when the hinted interval does not hold x. */
static inline size_t rt_locate_from(const rt_axis *a, double x, double *t, size_t *hint) {
  const size_t n = a->n;
  const double *ax = a->x;
  size_t i = *hint;
  if (n < 2 || !(x > ax[0])) {
    *t = 0.0;
    return 0;
  }
  if (x >= ax[n - 1]) {
    *t = 1.0;
    return n - 2;
  }
  if (i > n - 2) i = n - 2;
  while (i > 0 && x < ax[i]) --i;
  while (i < n - 2 && x >= ax[i + 1]) ++i;
  *hint = i;
  *t = (x - ax[i]) / (ax[i + 1] - ax[i]);
  return i;
}

/* Interval i and fraction t of x in axis a, clamped as rt_locate does: below
 * the first point (or NaN) {0, 0}, at or above the last {n-2, 1}, one point
 * {0, 0}; inside, x_i <= x < x_{i+1}. *hint is the previous interval
 * (any value is safe: it is clamped to the axis). */
static inline size_t rt_locate_near(const rt_axis *a, double x, double *t, size_t *hint) {
  const size_t i = *hint;
  if (i + 2 <= a->n && x >= a->x[i] && x < a->x[i + 1]) { /* the hinted interval holds x (never NaN) */
    *t = (x - a->x[i]) / (a->x[i + 1] - a->x[i]);
    return i;
  }
  return rt_locate_from(a, x, t, hint);
}

/* The same for an axis of at least 2 points and a hint that only these
 * functions set (so always <= n - 2): the bounds test is not needed. The EV
 * plant's axes qualify (rt_plant_problem checks it). */
static inline size_t rt_locate_near2(const rt_axis *a, double x, double *t, size_t *hint) {
  const size_t i = *hint;
  if (x >= a->x[i] && x < a->x[i + 1]) {
    *t = (x - a->x[i]) / (a->x[i + 1] - a->x[i]);
    return i;
  }
  return rt_locate_from(a, x, t, hint);
}

/* The value in interval i at fraction t (two-weight form of core/lut.hpp:
 * exact at t = 0 and 1, so the ends clamp to the stored values). */
static inline double rt_curve_value(const rt_curve *c, size_t i, double t) {
  const size_t next = c->x.n > 1 ? 1 : 0;
  return (1.0 - t) * c->v[i] + t * c->v[i + next];
}
static inline double rt_map_value(const rt_map *m, size_t ix, double tx, size_t iy, double ty) {
  const size_t ny = m->y.n;
  const size_t next_x = m->x.n > 1 ? ny : 0, next_y = ny > 1 ? 1 : 0;
  const double *z = m->z + ix * ny + iy;
  const double lo = (1.0 - ty) * z[0] + ty * z[next_y];
  const double hi = (1.0 - ty) * z[next_x] + ty * z[next_x + next_y];
  return (1.0 - tx) * lo + tx * hi;
}

/* Two-point-or-more forms (rt_locate_near2): the next breakpoint is always +1. */
static inline double rt_curve_value2(const rt_curve *c, size_t i, double t) {
  return (1.0 - t) * c->v[i] + t * c->v[i + 1];
}
static inline double rt_curve_at_hint2(const rt_curve *c, double x, size_t *hint) {
  double t;
  const size_t i = rt_locate_near2(&c->x, x, &t, hint);
  return rt_curve_value2(c, i, t);
}
static inline double rt_map_at_hint2(const rt_map *m, double x, double y, size_t *hx, size_t *hy) {
  double tx, ty;
  const size_t ix = rt_locate_near2(&m->x, x, &tx, hx);
  const size_t iy = rt_locate_near2(&m->y, y, &ty, hy);
  const size_t ny = m->y.n;
  const double *z = m->z + ix * ny + iy;
  const double lo = (1.0 - ty) * z[0] + ty * z[1];
  const double hi = (1.0 - ty) * z[ny] + ty * z[ny + 1];
  return (1.0 - tx) * lo + tx * hi;
}

static inline double rt_curve_at_hint(const rt_curve *c, double x, size_t *hint) {
  double t;
  const size_t i = rt_locate_near(&c->x, x, &t, hint);
  return rt_curve_value(c, i, t);
}

static inline double rt_map_at_hint(const rt_map *m, double x, double y, size_t *hx, size_t *hy) {
  double tx, ty;
  const size_t ix = rt_locate_near(&m->x, x, &tx, hx);
  const size_t iy = rt_locate_near(&m->y, y, &ty, hy);
  return rt_map_value(m, ix, tx, iy, ty);
}

#endif /* RT_INTERP_H */
