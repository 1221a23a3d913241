/* calforge runtime: bound lookup tables.
 *
 * A table is bound once (at start-up, from flash or from a file) and looked up
 * many times (every control step). Binding checks everything a lookup relies
 * on, so a lookup can never read outside the arrays:
 *   - no null pointers, every axis has >= 1 breakpoint,
 *   - the value count equals the product of the axis sizes (no overflow),
 *   - breakpoints finite and strictly increasing, values finite.
 * The structs are caller-owned and hold only pointers and sizes: binding does
 * not copy, the arrays must outlive the table. Nothing here allocates.
 *
 * Lookups interpolate linearly (bilinearly) and CLAMP outside an axis, as
 * cf_lut1/cf_lut2 (cf_lut.h) do, with which they agree bit for bit. A NaN
 * query clamps to the first breakpoint. A lookup on a struct that was never
 * bound successfully returns 0 (and cf_table*_check() says why).
 *
 * 2-D layout: z[ix * ny + iy] is the value at (x[ix], y[iy]) (second axis
 * fastest, as in the generated headers and the HDF5 files).
 * 3-D layout: w[(ix * ny + iy) * nz + iz] is the value at (x[ix], y[iy],
 * z[iz]) (last axis fastest; the regen tables over battery temperature x SOC
 * x speed). The 3-D lookup is trilinear: the bilinear lookups of the two
 * neighbouring x planes, blended in x, so on an x breakpoint it is the 2-D
 * lookup of that plane bit for bit.
 *
 * Precision (cf_real.h): the bound arrays are float32 (calibration memory, as
 * flashed) in every build; queries, interpolation and results are cf_real.
 */
#ifndef CF_TABLE_H
#define CF_TABLE_H

#include <stddef.h>

#include "cf_real.h"
#include "cf_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most breakpoints of one axis and most values of one table: bounds the size
 * arithmetic (no size_t overflow) and rejects absurd inputs. */
#define CF_TABLE_AXIS_MAX 65535u
#define CF_TABLE_VALUES_MAX 16777216u

/* One bound axis. inv_step > 0 on an (almost) uniform axis: the interval is
 * then found by arithmetic and corrected against the stored breakpoints, so
 * the result is exactly the binary search's, only faster. 0: binary search. */
typedef struct {
  const float *x; /* n breakpoints */
  size_t n;
  cf_real inv_step; /* (n - 1) / (x[n-1] - x[0]) on a uniform axis, else 0 */
} cf_table_axis;

typedef struct {
  cf_table_axis x;
  const float *v; /* x.n values */
  unsigned long tag; /* CF_TABLE_TAG_1 once bound */
} cf_table1;

typedef struct {
  cf_table_axis x;
  cf_table_axis y;
  const float *z; /* x.n * y.n values, y fastest */
  unsigned long tag; /* CF_TABLE_TAG_2 once bound */
} cf_table2;

typedef struct {
  cf_table_axis x;
  cf_table_axis y;
  cf_table_axis z;
  const float *w; /* x.n * y.n * z.n values, z fastest */
  unsigned long tag; /* CF_TABLE_TAG_3 once bound */
} cf_table3;

/* Checks the arrays and, on CF_OK, points the table at them. On an error the
 * table is left unbound (every field zeroed); CF_ERR_NULL if t is NULL. */
int cf_table1_bind(cf_table1 *t, const float *x, size_t nx, const float *v, size_t nv);
int cf_table2_bind(cf_table2 *t, const float *x, size_t nx, const float *y, size_t ny,
                   const float *z, size_t nz);
int cf_table3_bind(cf_table3 *t, const float *x, size_t nx, const float *y, size_t ny, const float *z,
                   size_t nz, const float *w, size_t nw);

/* CF_OK if the struct is a bound table, CF_ERR_NULL / CF_ERR_UNBOUND else. */
int cf_table1_check(const cf_table1 *t);
int cf_table2_check(const cf_table2 *t);
int cf_table3_check(const cf_table3 *t);

/* Clamped linear / bilinear / trilinear lookup; 0 on a table that is not
 * bound. */
cf_real cf_table1_lookup(const cf_table1 *t, cf_real xq);
cf_real cf_table2_lookup(const cf_table2 *t, cf_real xq, cf_real yq);
cf_real cf_table3_lookup(const cf_table3 *t, cf_real xq, cf_real yq, cf_real zq);

/* Checks one axis (finite, strictly increasing, 1 .. CF_TABLE_AXIS_MAX
 * points): CF_OK or the code of the first problem; *bad_index (if not NULL)
 * gets the index of the offending breakpoint. */
int cf_axis_check(const float *x, size_t n, size_t *bad_index);

#ifdef __cplusplus
}
#endif

#endif /* CF_TABLE_H */
