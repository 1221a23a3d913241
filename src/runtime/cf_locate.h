/* calforge runtime: the interval search over the runtime's own short cf_real
 * arrays (the fuzzy sets' peaks, the pedal -> friction curve), written once.
 *
 * Calibration memory (float32, read through volatile pointers) has its own
 * search, cf_lut_locate (cf_lut.h): a branch-free bisection for the long
 * table axes. The arrays here are RAM copies of 6 to 16 points, where a
 * linear scan beats a bisection.
 *
 * Plain C99, static inline (for cf_fuzzy_map.c and cf_regen_blend_step.h);
 * not part of the emitted files.
 */
#ifndef CF_LOCATE_H
#define CF_LOCATE_H

#include <stddef.h>

#include "cf_real.h"

/* Interval i (0 .. n-2) of x among the n >= 2 strictly increasing points c,
 * and the fraction *f in [0, 1] of x within it, with x clamped to
 * [c[0], c[n-1]] (a NaN x gives the first point). inv_w: NULL, or the n-1
 * reciprocal widths 1 / (c[i+1] - c[i]), which turn the fraction's division
 * into a product (the fuzzy map precomputes them; the bits are then the
 * product's). For n < 2: i = 0, *f = 0. */
static inline size_t cf_locate_scan(const cf_real *c, const cf_real *inv_w, size_t n, cf_real x, cf_real *f) {
  size_t i = 0u;
  if ((n < 2u) || !(x > c[0])) {
    *f = CF_REAL_C(0.0);
  } else if (!(x < c[n - 1u])) {
    i = n - 2u;
    *f = CF_REAL_C(1.0);
  } else {
    while (((i + 2u) < n) && (x >= c[i + 1u])) {
      ++i;
    }
    *f = (inv_w != NULL) ? ((x - c[i]) * inv_w[i]) : ((x - c[i]) / (c[i + 1u] - c[i]));
  }
  return i;
}

#endif /* CF_LOCATE_H */
