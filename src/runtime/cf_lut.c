#include "cf_lut.h"

size_t cf_lut_locate(const volatile float *x, size_t n, cf_real xq, cf_real *f) {
  size_t lo = 0u;
  cf_real frac = CF_REAL_C(0.0);
  if ((x == NULL) || (n < 2u) || !(xq > x[0])) {
    /* below the first point, one point, no axis, or NaN: the first point */
  } else if (xq >= x[n - 1u]) {
    lo = n - 2u;
    frac = CF_REAL_C(1.0);
  } else {
    /* Binary search for the largest lo in [0, n-2] with x[lo] <= xq, keeping
     * x[lo] <= xq and the answer in [lo, lo + len). The select has no
     * data-dependent branch (random queries would mispredict one). */
    size_t len = n - 1u;
    while (len > 1u) {
      const size_t half = len / 2u;
      lo = ((x[lo + half] <= xq) ? (lo + half) : lo);
      len -= half;
    }
    {
      const cf_real x0 = x[lo]; /* one read of each (volatile) breakpoint */
      frac = (xq - x0) / ((cf_real)x[lo + 1u] - x0);
    }
  }
  if (f != NULL) {
    *f = frac;
  }
  return lo;
}

cf_real cf_lut1(const volatile float *x, size_t n, const volatile float *y, cf_real xq) {
  cf_real r = CF_REAL_C(0.0); /* nothing to read: 0, never out of bounds */
  if ((x != NULL) && (y != NULL) && (n > 0u)) {
    cf_real f;
    const size_t i = cf_lut_locate(x, n, xq, &f);
    if (n < 2u) {
      r = y[0];
    } else {
      const cf_real y0 = y[i];
      const cf_real y1 = y[i + 1u];
      r = cf_lerp(y0, y1, f);
    }
  }
  return r;
}

/* The bilinear value of the plane z (rows ny values long) in the located
 * cells (ix, ix1, fx) x (iy, iy1, fy): what cf_lut2 and each plane of
 * cf_lut3 compute, written once. */
static cf_real cf_lut_plane(const volatile float *z, size_t ny, size_t ix, size_t ix1, cf_real fx, size_t iy,
                            size_t iy1, cf_real fy) {
  const size_t row0 = ix * ny;
  const size_t row1 = ix1 * ny;
  const cf_real z00 = z[row0 + iy];
  const cf_real z01 = z[row0 + iy1];
  const cf_real z10 = z[row1 + iy];
  const cf_real z11 = z[row1 + iy1];
  return cf_lerp(cf_lerp(z00, z01, fy), cf_lerp(z10, z11, fy), fx);
}

cf_real cf_lut2(const volatile float *x, size_t nx, const volatile float *y, size_t ny,
                const volatile float *z, cf_real xq, cf_real yq) {
  cf_real r = CF_REAL_C(0.0);
  if ((x != NULL) && (y != NULL) && (z != NULL) && (nx > 0u) && (ny > 0u)) {
    cf_real fx;
    cf_real fy;
    const size_t ix = cf_lut_locate(x, nx, xq, &fx);
    const size_t iy = cf_lut_locate(y, ny, yq, &fy);
    const size_t ix1 = ((nx > 1u) ? (ix + 1u) : ix);
    const size_t iy1 = ((ny > 1u) ? (iy + 1u) : iy);
    r = cf_lut_plane(z, ny, ix, ix1, fx, iy, iy1, fy);
  }
  return r;
}

/* The two planes x[ix], x[ix1] share the (y, z) cells: located once. */
cf_real cf_lut3(const volatile float *x, size_t nx, const volatile float *y, size_t ny, const volatile float *z,
                size_t nz, const volatile float *w, cf_real xq, cf_real yq, cf_real zq) {
  cf_real r = CF_REAL_C(0.0);
  if ((x != NULL) && (y != NULL) && (z != NULL) && (w != NULL) && (nx > 0u) && (ny > 0u) && (nz > 0u)) {
    cf_real fx;
    cf_real fy;
    cf_real fz;
    const size_t ix = cf_lut_locate(x, nx, xq, &fx);
    const size_t iy = cf_lut_locate(y, ny, yq, &fy);
    const size_t iz = cf_lut_locate(z, nz, zq, &fz);
    const size_t ix1 = ((nx > 1u) ? (ix + 1u) : ix);
    const size_t iy1 = ((ny > 1u) ? (iy + 1u) : iy);
    const size_t iz1 = ((nz > 1u) ? (iz + 1u) : iz);
    const cf_real v0 = cf_lut_plane(&w[ix * ny * nz], nz, iy, iy1, fy, iz, iz1, fz);
    const cf_real v1 = cf_lut_plane(&w[ix1 * ny * nz], nz, iy, iy1, fy, iz, iz1, fz);
    r = cf_lerp(v0, v1, fx);
  }
  return r;
}
