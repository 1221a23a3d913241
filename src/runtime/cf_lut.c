#include "cf_lut.h"

size_t cf_lut_locate(const float *x, size_t n, float xq, float *f) {
  size_t lo, hi;
  if (n < 2 || !(xq > x[0])) { /* also catches NaN: clamps to the first point */
    *f = 0.0f;
    return 0;
  }
  if (xq >= x[n - 1]) {
    *f = 1.0f;
    return n - 2;
  }
  /* binary search: x[lo] <= xq < x[hi] */
  lo = 0;
  hi = n - 1;
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (x[mid] <= xq) lo = mid;
    else hi = mid;
  }
  *f = (xq - x[lo]) / (x[lo + 1] - x[lo]);
  return lo;
}

float cf_lut1(const float *x, size_t n, const float *y, float xq) {
  float f;
  size_t i = cf_lut_locate(x, n, xq, &f);
  if (n < 2) return y[0];
  return y[i] + f * (y[i + 1] - y[i]);
}

float cf_lut2(const float *x, size_t nx, const float *y, size_t ny, const float *z, float xq,
              float yq) {
  float fx, fy;
  size_t ix = cf_lut_locate(x, nx, xq, &fx);
  size_t iy = cf_lut_locate(y, ny, yq, &fy);
  size_t ix1 = nx > 1 ? ix + 1 : ix;
  size_t iy1 = ny > 1 ? iy + 1 : iy;
  float z00 = z[ix * ny + iy], z01 = z[ix * ny + iy1];
  float z10 = z[ix1 * ny + iy], z11 = z[ix1 * ny + iy1];
  float a = z00 + fy * (z01 - z00);
  float b = z10 + fy * (z11 - z10);
  return a + fx * (b - a);
}
