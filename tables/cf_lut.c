#include "cf_lut.h"

/* (1-f)*a + f*b rather than a + f*(b-a): exact at f = 0 and f = 1, so a query
 * at or beyond an edge returns the stored edge value bit for bit. */
static float cf_lerp(float a, float b, float f) { return ((1.0f - f) * a) + (f * b); }

size_t cf_lut_locate(const volatile float *x, size_t n, float xq, float *f) {
  size_t lo = 0u;
  float frac = 0.0f;
  if ((x == NULL) || (n < 2u) || !(xq > x[0])) {
    /* below the first point, one point, no axis, or NaN: the first point */
  } else if (xq >= x[n - 1u]) {
    lo = n - 2u;
    frac = 1.0f;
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
      const float x0 = x[lo]; /* one read of each (volatile) breakpoint */
      frac = (xq - x0) / (x[lo + 1u] - x0);
    }
  }
  if (f != NULL) {
    *f = frac;
  }
  return lo;
}

float cf_lut1(const volatile float *x, size_t n, const volatile float *y, float xq) {
  float r = 0.0f; /* nothing to read: 0, never out of bounds */
  if ((x != NULL) && (y != NULL) && (n > 0u)) {
    float f;
    const size_t i = cf_lut_locate(x, n, xq, &f);
    if (n < 2u) {
      r = y[0];
    } else {
      const float y0 = y[i];
      const float y1 = y[i + 1u];
      r = cf_lerp(y0, y1, f);
    }
  }
  return r;
}

/* The bilinear value of the plane z (rows ny values long) in the located
 * cells (ix, ix1, fx) x (iy, iy1, fy): what cf_lut2 and each plane of
 * cf_lut3 compute, written once. */
static float cf_lut_plane(const volatile float *z, size_t ny, size_t ix, size_t ix1, float fx, size_t iy,
                          size_t iy1, float fy) {
  const size_t row0 = ix * ny;
  const size_t row1 = ix1 * ny;
  const float z00 = z[row0 + iy];
  const float z01 = z[row0 + iy1];
  const float z10 = z[row1 + iy];
  const float z11 = z[row1 + iy1];
  return cf_lerp(cf_lerp(z00, z01, fy), cf_lerp(z10, z11, fy), fx);
}

float cf_lut2(const volatile float *x, size_t nx, const volatile float *y, size_t ny,
              const volatile float *z, float xq, float yq) {
  float r = 0.0f;
  if ((x != NULL) && (y != NULL) && (z != NULL) && (nx > 0u) && (ny > 0u)) {
    float fx;
    float fy;
    const size_t ix = cf_lut_locate(x, nx, xq, &fx);
    const size_t iy = cf_lut_locate(y, ny, yq, &fy);
    const size_t ix1 = ((nx > 1u) ? (ix + 1u) : ix);
    const size_t iy1 = ((ny > 1u) ? (iy + 1u) : iy);
    r = cf_lut_plane(z, ny, ix, ix1, fx, iy, iy1, fy);
  }
  return r;
}

/* The two planes x[ix], x[ix1] share the (y, z) cells: located once. */
float cf_lut3(const volatile float *x, size_t nx, const volatile float *y, size_t ny, const volatile float *z,
              size_t nz, const volatile float *w, float xq, float yq, float zq) {
  float r = 0.0f;
  if ((x != NULL) && (y != NULL) && (z != NULL) && (w != NULL) && (nx > 0u) && (ny > 0u) && (nz > 0u)) {
    float fx;
    float fy;
    float fz;
    const size_t ix = cf_lut_locate(x, nx, xq, &fx);
    const size_t iy = cf_lut_locate(y, ny, yq, &fy);
    const size_t iz = cf_lut_locate(z, nz, zq, &fz);
    const size_t ix1 = ((nx > 1u) ? (ix + 1u) : ix);
    const size_t iy1 = ((ny > 1u) ? (iy + 1u) : iy);
    const size_t iz1 = ((nz > 1u) ? (iz + 1u) : iz);
    const float v0 = cf_lut_plane(&w[ix * ny * nz], nz, iy, iy1, fy, iz, iz1, fz);
    const float v1 = cf_lut_plane(&w[ix1 * ny * nz], nz, iy, iy1, fy, iz, iz1, fz);
    r = cf_lerp(v0, v1, fx);
  }
  return r;
}
