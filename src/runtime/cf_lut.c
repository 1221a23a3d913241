#include "cf_lut.h"

/* (1-f)*a + f*b rather than a + f*(b-a): exact at f = 0 and f = 1, so a query
 * at or beyond an edge returns the stored edge value bit for bit. */
static float cf_lerp(float a, float b, float f) { return (1.0f - f) * a + f * b; }

size_t cf_lut_locate(const float *x, size_t n, float xq, float *f) {
  size_t lo, len;
  float dummy = 0.0f;
  float *fo = (f != NULL) ? f : &dummy;
  if (x == NULL || n < 2 || !(xq > x[0])) { /* also catches NaN: clamps to the first point */
    *fo = 0.0f;
    return 0;
  }
  if (xq >= x[n - 1]) {
    *fo = 1.0f;
    return n - 2;
  }
  /* Binary search for the largest lo in [0, n-2] with x[lo] <= xq, keeping
   * x[lo] <= xq and the answer in [lo, lo + len). The select has no
   * data-dependent branch (random queries would mispredict one). */
  lo = 0;
  len = n - 1;
  while (len > 1) {
    size_t half = len / 2;
    lo = (x[lo + half] <= xq) ? lo + half : lo;
    len -= half;
  }
  *fo = (xq - x[lo]) / (x[lo + 1] - x[lo]);
  return lo;
}

float cf_lut1(const float *x, size_t n, const float *y, float xq) {
  float f;
  size_t i;
  if (x == NULL || y == NULL || n == 0) return 0.0f; /* nothing to read: never out of bounds */
  i = cf_lut_locate(x, n, xq, &f);
  if (n < 2) return y[0];
  return cf_lerp(y[i], y[i + 1], f);
}

float cf_lut2(const float *x, size_t nx, const float *y, size_t ny, const float *z, float xq,
              float yq) {
  float fx, fy;
  size_t ix, iy, ix1, iy1;
  if (x == NULL || y == NULL || z == NULL || nx == 0 || ny == 0) return 0.0f;
  ix = cf_lut_locate(x, nx, xq, &fx);
  iy = cf_lut_locate(y, ny, yq, &fy);
  ix1 = nx > 1 ? ix + 1 : ix;
  iy1 = ny > 1 ? iy + 1 : iy;
  {
  float z00 = z[ix * ny + iy], z01 = z[ix * ny + iy1];
  float z10 = z[ix1 * ny + iy], z11 = z[ix1 * ny + iy1];
  return cf_lerp(cf_lerp(z00, z01, fy), cf_lerp(z10, z11, fy), fx);
  }
}
