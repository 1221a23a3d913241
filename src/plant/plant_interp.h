/* calforge plant kernels: the interval search and the linear interpolation
 * of every double-precision table the toolchain and calforge-rt look up
 * (core/lut.hpp's Axis/Lut1/Lut2, calforge-rt's plant curves and maps).
 *
 * A table is a strictly increasing axis x[0] < ... < x[n-1] (n >= 1, checked
 * by whoever builds it, never here) and its values. A query v maps to a cell
 * {i, t}: the interval [x_i, x_{i+1}] and the fraction t in [0, 1] of the way
 * along it. The rule is CLAMPED, as the ECU's runtime (runtime/cf_lut.h):
 *   v below x[0], or NaN        -> {0, 0}
 *   v at or above x[n-1]        -> {n-2, 1}   ({0, 0} if n == 1)
 *   inside: x_i <= v < x_{i+1}  -> {i, (v - x_i) / (x_{i+1} - x_i)}
 * so a breakpoint x_k gives {k, 0} and the lerp returns the stored value
 * exactly. The inside interval is unique, so every search below (binary,
 * arithmetic guess, hinted walk) finds the same i and, with the one fraction
 * formula, the same t bit for bit: the search changes only the cost.
 *
 * Plain C99 (static inline, also valid C++), no heap, no state beyond the
 * caller's hints.
 */
#ifndef PLANT_INTERP_H
#define PLANT_INTERP_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
  size_t i; /* interval [x_i, x_{i+1}] (0 on a one-point axis) */
  double t; /* fraction along it, [0, 1] */
} plant_cell;

/* The fraction of the way from x_i to x_{i+1}: the one formula of every search. */
static inline double plant_fraction(const double *x, size_t i, double v) {
  return (v - x[i]) / (x[i + 1] - x[i]);
}

/* Whether interval i (any value) holds v strictly inside the axis, x_i <= v <
 * x_{i+1} with i + 1 < n: then {i, plant_fraction} is v's cell. Never true
 * for NaN or at or above the last breakpoint. */
static inline int plant_interval_holds(const double *x, size_t n, size_t i, double v) {
  return i + 1 < n && v >= x[i] && v < x[i + 1];
}

/* The cell of v at or outside an end of the axis: returns 1 and writes *c if
 * !(v > x[0]) or v >= x[n-1], else 0 (then x[0] < v < x[n-1] and n >= 2). */
static inline int plant_locate_edge(const double *x, size_t n, double v, plant_cell *c) {
  if (!(v > x[0])) {
    c->i = 0;
    c->t = 0.0;
    return 1;
  }
  if (v >= x[n - 1]) { /* a one-point axis always ends here: x[0] == x[n-1] */
    c->i = n > 1 ? n - 2 : 0;
    c->t = n > 1 ? 1.0 : 0.0;
    return 1;
  }
  return 0;
}

/* Inside searches: x[0] < v < x[n-1] (so n >= 2); they return the i of
 * x_i <= v < x_{i+1}. */

/* Binary search, branch-free: the largest i in [0, n-2] with x_i <= v. */
static inline size_t plant_search_inside(const double *x, size_t n, double v) {
  const double *base = x;
  size_t len = n - 1;
  while (len > 1) {
    const size_t half = len / 2;
    base = (base[half] <= v) ? base + half : base;
    len -= half;
  }
  return (size_t)(base - x);
}

/* Walk from interval i (any value; clamped to n-2) to v's interval: a guess
 * or a hint near the answer costs a comparison or two. */
static inline size_t plant_walk_inside(const double *x, size_t n, double v, size_t i) {
  if (i > n - 2) i = n - 2;
  while (v < x[i]) --i;         /* stops at 0: x[0] < v */
  while (v >= x[i + 1]) ++i;    /* stops at n-2: v < x[n-1] */
  return i;
}

/* Uniform axes: the interval by arithmetic, inv_step = (n-1) / (x[n-1] - x[0]).
 * 0 < v - x[0] < span, so the product is in [0, n-1] up to rounding; the walk
 * corrects rounding and steps that are only nearly equal. Converted through
 * int64 (one instruction; double -> unsigned 64-bit is a branchy sequence on
 * x86-64). */
static inline size_t plant_guess_inside(const double *x, size_t n, double v, double inv_step) {
  return plant_walk_inside(x, n, v, (size_t)(int64_t)((v - x[0]) * inv_step));
}

/* The clamped cell of v by binary search. */
static inline plant_cell plant_locate(const double *x, size_t n, double v) {
  plant_cell c;
  if (plant_locate_edge(x, n, v, &c)) return c;
  c.i = plant_search_inside(x, n, v);
  c.t = plant_fraction(x, c.i, v);
  return c;
}

/* The clamped cell of v, searching from *hint (the interval of a previous
 * query; any value is safe) and leaving v's interval there. A simulator's
 * queries move little between steps, so the hinted interval usually holds v
 * and the lookup costs two comparisons. */
static inline plant_cell plant_locate_near(const double *x, size_t n, double v, size_t *hint) {
  plant_cell c;
  if (plant_interval_holds(x, n, *hint, v)) {
    c.i = *hint;
    c.t = plant_fraction(x, c.i, v);
    return c;
  }
  if (plant_locate_edge(x, n, v, &c)) return c;
  c.i = plant_walk_inside(x, n, v, *hint);
  c.t = plant_fraction(x, c.i, v);
  *hint = c.i;
  return c;
}

/* Linear interpolation, two-weight form: exact at t = 0 and t = 1, so the
 * ends clamp to the stored values. */
static inline double plant_lerp(double y0, double y1, double t) { return (1.0 - t) * y0 + t * y1; }

/* y(x) in cell c of a curve y[0..n-1]; next = 1, or 0 on a one-point axis. */
static inline double plant_curve_value(const double *y, size_t next, plant_cell c) {
  return plant_lerp(y[c.i], y[c.i + next], c.t);
}

/* z(x, y) in cells cx, cy of a map z[i*ny + j] = z(x_i, y_j); next_x = ny
 * (0 if nx == 1), next_y = 1 (0 if ny == 1). Interpolated along y first. */
static inline double plant_map_value(const double *z, size_t ny, size_t next_x, size_t next_y, plant_cell cx,
                                     plant_cell cy) {
  const double *zc = z + cx.i * ny + cy.i;
  const double lo = plant_lerp(zc[0], zc[next_y], cy.t);
  const double hi = plant_lerp(zc[next_x], zc[next_x + next_y], cy.t);
  return plant_lerp(lo, hi, cx.t);
}

/* The integral of the clamped piecewise-linear curve y(x) (x[0..n-1], n >= 1)
 * from a to b, signed (negative when b < a): split at the breakpoints strictly
 * between a and b, the trapezoid rule on each piece, which is exact there (and
 * beyond the ends, where the curve is constant; a one-point curve is the
 * constant y[0] everywhere). Used for the battery's stored energy between two SOCs (V_oc
 * over SOC), in calforge and calforge-rt alike. */
static inline double plant_curve_integral(const double *x, const double *y, size_t n, double a, double b) {
  const size_t next = n > 1 ? 1 : 0;
  const double lo = a < b ? a : b, hi = a < b ? b : a;
  double sum = 0.0, prev = lo, y_prev;
  size_t i;
  y_prev = plant_curve_value(y, next, plant_locate(x, n, lo));
  for (i = 0; i <= n; ++i) {
    const double xi = i < n ? x[i] : hi;
    double yi;
    if (i < n && !(xi > lo && xi < hi)) continue;
    yi = plant_curve_value(y, next, plant_locate(x, n, xi));
    sum += 0.5 * (y_prev + yi) * (xi - prev);
    prev = xi;
    y_prev = yi;
  }
  return a <= b ? sum : -sum;
}

/* A curve y(x) / map z(x, y) as plain arrays on strictly increasing axes
 * (the plant tables of calforge-rt, and views of the C++ models' Lut1/Lut2
 * for the shared simulation loops), looked up with the functions above. */
typedef struct {
  const double *x;
  size_t n;
  const char *name; /* the axis table's name (for messages; NULL if none) */
} plant_axis;
typedef struct {
  plant_axis x;
  const double *v; /* x.n values */
} plant_curve;
typedef struct {
  plant_axis x, y;
  const double *z; /* x.n * y.n values, y fastest */
} plant_map;


/* Clamped lookups in a curve / map (any axis length >= 1): searched, or
 * hinted (the interval of a previous query; any value is safe, the result
 * is the same bit for bit, only the search's start moves). */
static inline double plant_curve_at(const plant_curve *c, double x) {
  return plant_curve_value(c->v, c->x.n > 1 ? 1 : 0, plant_locate(c->x.x, c->x.n, x));
}
static inline double plant_map_at(const plant_map *m, double x, double y) {
  const size_t ny = m->y.n;
  return plant_map_value(m->z, ny, m->x.n > 1 ? ny : 0, ny > 1 ? 1 : 0, plant_locate(m->x.x, m->x.n, x),
                         plant_locate(m->y.x, ny, y));
}
static inline double plant_curve_at_hint(const plant_curve *c, double x, size_t *hint) {
  return plant_curve_value(c->v, c->x.n > 1 ? 1 : 0, plant_locate_near(c->x.x, c->x.n, x, hint));
}
static inline double plant_map_at_hint(const plant_map *m, double x, double y, size_t *hx, size_t *hy) {
  const size_t ny = m->y.n;
  return plant_map_value(m->z, ny, m->x.n > 1 ? ny : 0, ny > 1 ? 1 : 0, plant_locate_near(m->x.x, m->x.n, x, hx),
                         plant_locate_near(m->y.x, ny, y, hy));
}

/* The hinted lookups of a simulation loop's curves and maps whose axes have
 * at least 2 points (the loop checks it) and whose hints only these
 * functions set (so always <= n - 2): the next breakpoint is +1 and the
 * hinted interval needs no bounds test. The values of plant_locate_near bit
 * for bit. */
static inline plant_cell plant_locate_near2(const plant_axis *a, double x, size_t *hint) {
  const size_t i = *hint;
  plant_cell c;
  if (x >= a->x[i] && x < a->x[i + 1]) {
    c.i = i;
    c.t = plant_fraction(a->x, i, x);
    return c;
  }
  return plant_locate_near(a->x, a->n, x, hint);
}
static inline double plant_curve_at_hint2(const plant_curve *c, double x, size_t *hint) {
  return plant_curve_value(c->v, 1, plant_locate_near2(&c->x, x, hint));
}
static inline double plant_map_at_hint2(const plant_map *m, double x, double y, size_t *hx, size_t *hy) {
  return plant_map_value(m->z, m->y.n, m->y.n, 1, plant_locate_near2(&m->x, x, hx), plant_locate_near2(&m->y, y, hy));
}

#endif /* PLANT_INTERP_H */
