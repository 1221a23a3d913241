/* calforge runtime: clamped table lookups for the arrays in generated headers.
 *
 * Plain C99, no heap, no state. Axes are strictly increasing float arrays
 * (checked by calforge when the tables were generated). Outside an axis the
 * lookup CLAMPS to the end breakpoint: the value at the edge is returned, the
 * table is never extrapolated.
 *
 * These raw lookups trust their arguments (the generated headers pass arrays
 * whose sizes the generator checked); a NULL array or a zero size returns 0
 * rather than reading anything. For tables that arrive at run time (a file, a
 * calibration tool) bind them first: cf_table.h checks sizes, order and
 * finiteness once, so that lookups can never read out of bounds.
 *
 * 2-D layout: z is row-major with the SECOND axis varying fastest:
 *   z[ix * ny + iy] is the value at (x[ix], y[iy]).
 * 3-D layout: w is row-major with the LAST axis varying fastest:
 *   w[(ix * ny + iy) * nz + iz] is the value at (x[ix], y[iy], z[iz]).
 *
 * The arrays are read through pointers to const volatile float, so the same
 * functions serve the static const arrays of a generated header (converted
 * implicitly) and the const volatile calibration records of a _calib.h
 * (read as volatile, every call, with no cast that drops the qualifier:
 * MISRA C:2012 rule 11.8). Each element is read once per call.
 *
 * Precision (cf_real.h): the arrays are float32 in every build (calibration
 * memory); queries, interpolation and results are cf_real (float on an ECU,
 * double in calforge's simulators).
 */
#ifndef CF_LUT_H
#define CF_LUT_H

#include <stddef.h>

#include "cf_real.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Linear interpolation of y over breakpoints x (n >= 1), clamped at the ends. */
cf_real cf_lut1(const volatile float *x, size_t n, const volatile float *y, cf_real xq);

/* Bilinear interpolation of z over (x, y), clamped at the edges. */
cf_real cf_lut2(const volatile float *x, size_t nx, const volatile float *y, size_t ny,
                const volatile float *z, cf_real xq, cf_real yq);

/* Trilinear interpolation of w over (x, y, z), clamped at the edges: the
 * bilinear lookups (cf_lut2) of the planes x[ix] and x[ix+1], blended in x,
 * so on an x breakpoint it is cf_lut2 of that plane bit for bit. */
cf_real cf_lut3(const volatile float *x, size_t nx, const volatile float *y, size_t ny, const volatile float *z,
                size_t nz, const volatile float *w, cf_real xq, cf_real yq, cf_real zq);

/* Index i of the interval [x[i], x[i+1]] holding xq (0 <= i <= n-2, clamped),
 * and the fraction f in [0, 1] of xq within it. For n <= 1 or x == NULL:
 * i = 0, f = 0. f may be NULL. */
size_t cf_lut_locate(const volatile float *x, size_t n, cf_real xq, cf_real *f);

#ifdef __cplusplus
}
#endif

#endif /* CF_LUT_H */
