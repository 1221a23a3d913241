/* libFuzzer harness over the runtime's table binding and lookup (cf_table.h):
 * the input bytes become axis sizes, breakpoints, values and queries (any bit
 * pattern: NaN, inf, denormals, unordered axes, wrong sizes). Binding must
 * either refuse with a known code or succeed; a successful bind's lookups
 * must stay within the range of the stored values (interpolation never leaves
 * it) and agree with the raw cf_lut1/cf_lut2. ASan/UBSan catch any read out
 * of bounds. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cf_lut.h"
#include "cf_table.h"

#define MAXN 64

static size_t take(const uint8_t **p, size_t *n, void *out, size_t k) {
  size_t m = *n < k ? *n : k;
  memset(out, 0, k);
  memcpy(out, *p, m);
  *p += m;
  *n -= m;
  return m;
}

static void check_range(float v, const float *z, size_t n) {
  size_t i;
  float lo = z[0], hi = z[0];
  for (i = 1; i < n; ++i) {
    lo = z[i] < lo ? z[i] : lo;
    hi = z[i] > hi ? z[i] : hi;
  }
  /* float rounding of the two-weight form may leave the hull by an ulp or so */
  {
    const float tol = 1e-5f * ((hi > 0 ? hi : -hi) + (lo > 0 ? lo : -lo)) + 1e-30f;
    if (!(v >= lo - tol && v <= hi + tol)) abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  uint8_t hdr[4];
  size_t nx, ny, nz, i, k;
  float x[MAXN], y[MAXN], z[MAXN * MAXN];
  cf_table2 t2;
  cf_table1 t1;
  cf_table3 t3;
  int rc;
  memset(z, 0, sizeof z); /* the 3-D block may read past the values taken */
  take(&data, &size, hdr, sizeof hdr);
  nx = hdr[0] % (MAXN + 1);
  ny = hdr[1] % (MAXN + 1);
  nz = (hdr[2] & 1) ? nx * ny : (size_t)(hdr[3] % (MAXN * MAXN + 1)); /* sometimes a wrong count */
  take(&data, &size, x, nx * sizeof(float));
  take(&data, &size, y, ny * sizeof(float));
  take(&data, &size, z, (nz < MAXN * MAXN ? nz : MAXN * MAXN) * sizeof(float));
  if (nz > MAXN * MAXN) nz = MAXN * MAXN;
  /* Half the inputs get ordered axes, so that binding often succeeds. */
  if (hdr[2] & 2) {
    for (i = 0; i < nx; ++i) x[i] = (float)i + (float)(hdr[3] % 7) * 0.25f;
    for (i = 0; i < ny; ++i) y[i] = (float)i * 3.0f - 10.0f;
  }
  rc = cf_table2_bind(&t2, x, nx, y, ny, z, nz);
  if (rc != CF_OK && rc != CF_ERR_EMPTY && rc != CF_ERR_SIZE && rc != CF_ERR_AXIS_NONFINITE &&
      rc != CF_ERR_AXIS_ORDER && rc != CF_ERR_VALUE_NONFINITE)
    abort();
  if (cf_strerror(rc) == NULL) abort();
  for (k = 0; k < 8; ++k) {
    float q[2];
    take(&data, &size, q, sizeof q);
    {
      const float v = cf_table2_lookup(&t2, q[0], q[1]);
      if (rc == CF_OK) {
        if (v != cf_lut2(x, nx, y, ny, z, q[0], q[1])) abort();
        check_range(v, z, nz);
      } else if (v != 0.0f) {
        abort();
      }
    }
  }
  /* The 3-D table over (x, x, y): the same arrays, the value block read as
   * nx * nx * ny values when it holds them (or a wrong count). */
  {
    const size_t n3 = (hdr[2] & 8) ? nx * nx * ny : nz;
    rc = cf_table3_bind(&t3, x, nx, x, nx, y, ny, z, n3 <= MAXN * MAXN ? n3 : MAXN * MAXN + 1u);
    if (rc != CF_OK && rc != CF_ERR_EMPTY && rc != CF_ERR_SIZE && rc != CF_ERR_AXIS_NONFINITE &&
        rc != CF_ERR_AXIS_ORDER && rc != CF_ERR_VALUE_NONFINITE)
      abort();
    for (k = 0; k < 4; ++k) {
      float q[3];
      take(&data, &size, q, sizeof q);
      {
        const float v = cf_table3_lookup(&t3, q[0], q[1], q[2]);
        if (rc == CF_OK) {
          if (v != cf_lut3(x, nx, x, nx, y, ny, z, q[0], q[1], q[2])) abort();
          check_range(v, z, n3);
        } else if (v != 0.0f) {
          abort();
        }
      }
    }
  }
  rc = cf_table1_bind(&t1, x, nx, z, (hdr[2] & 4) ? nx : nz);
  for (k = 0; k < 4; ++k) {
    float q;
    take(&data, &size, &q, sizeof q);
    {
      const float v = cf_table1_lookup(&t1, q);
      if (rc == CF_OK) {
        if (v != cf_lut1(x, nx, z, q)) abort();
        check_range(v, z, nx);
      } else if (v != 0.0f) {
        abort();
      }
    }
  }
  return 0;
}
