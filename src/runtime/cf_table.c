#include "cf_table.h"

#include <math.h>

#include "cf_lut.h"

/* Marks a bound struct. An unbound (e.g. uninitialised) struct is very
 * unlikely to hold the tag by chance; bind failures zero it. */
#define CF_TABLE_TAG_1 0x43465431UL /* "CFT1" */
#define CF_TABLE_TAG_2 0x43465432UL /* "CFT2" */
#define CF_TABLE_TAG_3 0x43465433UL /* "CFT3" */

/* C99's isfinite: a classification macro (no libm call). */
static int cf_finite_f(float x) { return isfinite(x) ? 1 : 0; }

static void cf_axis_clear(cf_table_axis *a) {
  a->x = NULL;
  a->n = 0u;
  a->inv_step = CF_REAL_C(0.0);
}

/* A checked axis: notes whether its steps are equal to within 1e-4 of a step
 * (then arithmetic finds the interval to within one, see cf_axis_locate). */
static void cf_axis_set(cf_table_axis *a, const float *x, size_t n) {
  int uniform = (n >= 2u) ? 1 : 0;
  a->x = x;
  a->n = n;
  a->inv_step = CF_REAL_C(0.0);
  if (uniform != 0) {
    const cf_real step = ((cf_real)x[n - 1u] - (cf_real)x[0]) / (cf_real)(n - 1u);
    size_t i;
    for (i = 1u; (i < n) && (uniform != 0); ++i) {
      const cf_real d = ((cf_real)x[i] - (cf_real)x[i - 1u]) - step;
      if (((d > CF_REAL_C(0.0)) ? d : -d) > (CF_REAL_C(1e-4) * step)) {
        uniform = 0;
      }
    }
    if ((uniform != 0) && (step > CF_REAL_C(0.0)) && ((CF_REAL_C(1.0) / step) > CF_REAL_C(0.0)) &&
        isfinite(CF_REAL_C(1.0) / step)) {
      a->inv_step = CF_REAL_C(1.0) / step;
    }
  }
}

/* cf_lut_locate's interval and fraction, bit for bit. On a uniform axis the
 * guess (xq - x0) * inv_step is within one interval of the answer; the two
 * loops move it onto the interval with x[i] <= xq < x[i+1] against the stored
 * breakpoints, which is exactly what the binary search finds. */
static inline size_t cf_axis_locate(const cf_table_axis *a, cf_real xq, cf_real *f) {
  const float *x = a->x;
  const size_t n = a->n;
  size_t i = 0u;
  cf_real frac = CF_REAL_C(0.0);
  if ((n < 2u) || !(xq > x[0])) {
    /* first point (also NaN) */
  } else if (xq >= x[n - 1u]) {
    i = n - 2u;
    frac = CF_REAL_C(1.0);
  } else if (a->inv_step > CF_REAL_C(0.0)) {
    /* g is in [0, n-1] up to rounding; n <= CF_TABLE_AXIS_MAX fits a long,
     * and the conversions go through the signed type because unsigned
     * <-> float conversions cost a dozen instructions on x86-64. */
    const cf_real g = (xq - (cf_real)x[0]) * a->inv_step;
    const cf_real last = (cf_real)(long)(n - 2u);
    i = (g < last) ? (size_t)(long)g : (n - 2u);
    while ((i > 0u) && (xq < x[i])) {
      --i;
    }
    while ((i < (n - 2u)) && (xq >= x[i + 1u])) {
      ++i;
    }
    {
      const cf_real x0 = x[i]; /* as cf_lut_locate forms it */
      frac = (xq - x0) / ((cf_real)x[i + 1u] - x0);
    }
  } else {
    i = cf_lut_locate(x, n, xq, &frac);
  }
  *f = frac;
  return i;
}

int cf_axis_check(const float *x, size_t n, size_t *bad_index) {
  size_t i;
  int rc = CF_OK;
  size_t bad = 0u;
  if (x == NULL) {
    rc = CF_ERR_NULL;
  } else if (n == 0u) {
    rc = CF_ERR_EMPTY;
  } else if (n > CF_TABLE_AXIS_MAX) {
    rc = CF_ERR_SIZE;
  } else {
    for (i = 0u; (i < n) && (rc == CF_OK); ++i) {
      if (cf_finite_f(x[i]) == 0) {
        rc = CF_ERR_AXIS_NONFINITE;
        bad = i;
      } else if ((i > 0u) && !(x[i] > x[i - 1u])) {
        rc = CF_ERR_AXIS_ORDER;
        bad = i;
      } else {
        /* this breakpoint is fine */
      }
    }
  }
  if (bad_index != NULL) {
    *bad_index = bad;
  }
  return rc;
}

static int cf_values_check(const float *v, size_t n) {
  size_t i;
  int rc = CF_OK;
  for (i = 0u; (i < n) && (rc == CF_OK); ++i) {
    if (cf_finite_f(v[i]) == 0) {
      rc = CF_ERR_VALUE_NONFINITE;
    }
  }
  return rc;
}

int cf_table1_bind(cf_table1 *t, const float *x, size_t nx, const float *v, size_t nv) {
  int rc;
  if (t == NULL) {
    return CF_ERR_NULL;
  }
  cf_axis_clear(&t->x);
  t->v = NULL;
  t->tag = 0UL;
  rc = cf_axis_check(x, nx, NULL);
  if ((rc == CF_OK) && (v == NULL)) {
    rc = CF_ERR_NULL;
  }
  if ((rc == CF_OK) && (nv != nx)) {
    rc = CF_ERR_SIZE;
  }
  if (rc == CF_OK) {
    rc = cf_values_check(v, nv);
  }
  if (rc == CF_OK) {
    cf_axis_set(&t->x, x, nx);
    t->v = v;
    t->tag = CF_TABLE_TAG_1;
  }
  return rc;
}

int cf_table2_bind(cf_table2 *t, const float *x, size_t nx, const float *y, size_t ny,
                   const float *z, size_t nz) {
  int rc;
  if (t == NULL) {
    return CF_ERR_NULL;
  }
  cf_axis_clear(&t->x);
  cf_axis_clear(&t->y);
  t->z = NULL;
  t->tag = 0UL;
  rc = cf_axis_check(x, nx, NULL);
  if (rc == CF_OK) {
    rc = cf_axis_check(y, ny, NULL);
  }
  if ((rc == CF_OK) && (z == NULL)) {
    rc = CF_ERR_NULL;
  }
  /* nx, ny <= CF_TABLE_AXIS_MAX, so nx * ny fits in 32 bits: no overflow. */
  if ((rc == CF_OK) && (((nx * ny) != nz) || (nz > CF_TABLE_VALUES_MAX))) {
    rc = CF_ERR_SIZE;
  }
  if (rc == CF_OK) {
    rc = cf_values_check(z, nz);
  }
  if (rc == CF_OK) {
    cf_axis_set(&t->x, x, nx);
    cf_axis_set(&t->y, y, ny);
    t->z = z;
    t->tag = CF_TABLE_TAG_2;
  }
  return rc;
}

int cf_table1_check(const cf_table1 *t) {
  int rc = CF_OK;
  if (t == NULL) {
    rc = CF_ERR_NULL;
  } else if ((t->tag != CF_TABLE_TAG_1) || (t->x.x == NULL) || (t->v == NULL) || (t->x.n == 0u)) {
    rc = CF_ERR_UNBOUND;
  } else {
    /* bound */
  }
  return rc;
}

int cf_table2_check(const cf_table2 *t) {
  int rc = CF_OK;
  if (t == NULL) {
    rc = CF_ERR_NULL;
  } else if ((t->tag != CF_TABLE_TAG_2) || (t->x.x == NULL) || (t->y.x == NULL) || (t->z == NULL) ||
             (t->x.n == 0u) || (t->y.n == 0u)) {
    rc = CF_ERR_UNBOUND;
  } else {
    /* bound */
  }
  return rc;
}

cf_real cf_table1_lookup(const cf_table1 *t, cf_real xq) {
  cf_real r = CF_REAL_C(0.0);
  if (cf_table1_check(t) == CF_OK) {
    cf_real f;
    const size_t i = cf_axis_locate(&t->x, xq, &f);
    r = (t->x.n < 2u) ? t->v[0] : cf_lerp(t->v[i], t->v[i + 1u], f);
  }
  return r;
}

/* The bilinear lookup of the plane starting at z (ny * nz values, z
 * fastest) at the located (iy, fy), (iz, fz). */
static cf_real cf_plane_lookup(const float *p, size_t ny, size_t nz, size_t iy, cf_real fy, size_t iz, cf_real fz) {
  const size_t iy1 = ((ny > 1u) ? (iy + 1u) : iy);
  const size_t iz1 = ((nz > 1u) ? (iz + 1u) : iz);
  const size_t row0 = iy * nz;
  const size_t row1 = iy1 * nz;
  return cf_lerp(cf_lerp(p[row0 + iz], p[row0 + iz1], fz), cf_lerp(p[row1 + iz], p[row1 + iz1], fz), fy);
}

cf_real cf_table2_lookup(const cf_table2 *t, cf_real xq, cf_real yq) {
  cf_real r = CF_REAL_C(0.0);
  if (cf_table2_check(t) == CF_OK) {
    cf_real fx;
    cf_real fy;
    const size_t ix = cf_axis_locate(&t->x, xq, &fx);
    const size_t iy = cf_axis_locate(&t->y, yq, &fy);
    r = cf_plane_lookup(t->z, t->x.n, t->y.n, ix, fx, iy, fy);
  }
  return r;
}

int cf_table3_bind(cf_table3 *t, const float *x, size_t nx, const float *y, size_t ny, const float *z,
                   size_t nz, const float *w, size_t nw) {
  int rc;
  if (t == NULL) {
    return CF_ERR_NULL;
  }
  cf_axis_clear(&t->x);
  cf_axis_clear(&t->y);
  cf_axis_clear(&t->z);
  t->w = NULL;
  t->tag = 0UL;
  rc = cf_axis_check(x, nx, NULL);
  if (rc == CF_OK) {
    rc = cf_axis_check(y, ny, NULL);
  }
  if (rc == CF_OK) {
    rc = cf_axis_check(z, nz, NULL);
  }
  if ((rc == CF_OK) && (w == NULL)) {
    rc = CF_ERR_NULL;
  }
  /* nx, ny, nz <= CF_TABLE_AXIS_MAX: nx * ny fits in 32 bits; the product
   * with nz is formed only when nx * ny is at most CF_TABLE_VALUES_MAX, so it
   * stays below 2^40 and is computed in 64 bits (no overflow either way). */
  if (rc == CF_OK) {
    const unsigned long long nxy = (unsigned long long)nx * (unsigned long long)ny;
    if ((nxy > CF_TABLE_VALUES_MAX) || ((nxy * (unsigned long long)nz) != (unsigned long long)nw) ||
        (nw > CF_TABLE_VALUES_MAX)) {
      rc = CF_ERR_SIZE;
    }
  }
  if (rc == CF_OK) {
    rc = cf_values_check(w, nw);
  }
  if (rc == CF_OK) {
    cf_axis_set(&t->x, x, nx);
    cf_axis_set(&t->y, y, ny);
    cf_axis_set(&t->z, z, nz);
    t->w = w;
    t->tag = CF_TABLE_TAG_3;
  }
  return rc;
}

int cf_table3_check(const cf_table3 *t) {
  int rc = CF_OK;
  if (t == NULL) {
    rc = CF_ERR_NULL;
  } else if ((t->tag != CF_TABLE_TAG_3) || (t->x.x == NULL) || (t->y.x == NULL) || (t->z.x == NULL) ||
             (t->w == NULL) || (t->x.n == 0u) || (t->y.n == 0u) || (t->z.n == 0u)) {
    rc = CF_ERR_UNBOUND;
  } else {
    /* bound */
  }
  return rc;
}

/* Trilinear: the bilinear lookups of the planes x[ix] and x[ix+1], blended
 * with the two-weight lerp; at fx = 0 the blend returns the first plane's
 * value exactly, so on an x breakpoint this is cf_table2_lookup of that
 * plane bit for bit. */
cf_real cf_table3_lookup(const cf_table3 *t, cf_real xq, cf_real yq, cf_real zq) {
  cf_real r = CF_REAL_C(0.0);
  if (cf_table3_check(t) == CF_OK) {
    cf_real fx;
    cf_real fy;
    cf_real fz;
    const size_t ny = t->y.n;
    const size_t nz = t->z.n;
    const size_t ix = cf_axis_locate(&t->x, xq, &fx);
    const size_t iy = cf_axis_locate(&t->y, yq, &fy);
    const size_t iz = cf_axis_locate(&t->z, zq, &fz);
    const size_t ix1 = ((t->x.n > 1u) ? (ix + 1u) : ix);
    const float *p0 = &t->w[ix * ny * nz];
    const float *p1 = &t->w[ix1 * ny * nz];
    r = cf_lerp(cf_plane_lookup(p0, ny, nz, iy, fy, iz, fz), cf_plane_lookup(p1, ny, nz, iy, fy, iz, fz), fx);
  }
  return r;
}
