#include "cf_table.h"

#include <math.h>

#include "cf_lut.h"

/* Marks a bound struct. An unbound (e.g. uninitialised) struct is very
 * unlikely to hold the tag by chance; bind failures zero it. */
#define CF_TABLE_TAG_1 0x43465431UL /* "CFT1" */
#define CF_TABLE_TAG_2 0x43465432UL /* "CFT2" */

/* C99's isfinite: a classification macro (no libm call). */
static int cf_finite_f(float x) { return isfinite(x) ? 1 : 0; }

const char *cf_strerror(int code) {
  const char *m;
  switch (code) {
    case CF_OK: m = "no error"; break;
    case CF_ERR_BADPARAM: m = "a parameter is not finite or out of range"; break;
    case CF_ERR_BADINPUT: m = "an input is not finite or out of range"; break;
    case CF_ERR_NULL: m = "a null pointer was passed"; break;
    case CF_ERR_EMPTY: m = "an axis has no breakpoints"; break;
    case CF_ERR_SIZE: m = "the number of values is not the product of the axis sizes (or too large)"; break;
    case CF_ERR_AXIS_NONFINITE: m = "an axis breakpoint is NaN or infinite"; break;
    case CF_ERR_AXIS_ORDER: m = "an axis is not strictly increasing"; break;
    case CF_ERR_VALUE_NONFINITE: m = "a table value is NaN or infinite"; break;
    case CF_ERR_UNBOUND: m = "the table was not bound successfully"; break;
    default: m = "unknown runtime error code"; break;
  }
  return m;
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
  t->x = NULL;
  t->v = NULL;
  t->nx = 0u;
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
    t->x = x;
    t->v = v;
    t->nx = nx;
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
  t->x = NULL;
  t->y = NULL;
  t->z = NULL;
  t->nx = 0u;
  t->ny = 0u;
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
    t->x = x;
    t->y = y;
    t->z = z;
    t->nx = nx;
    t->ny = ny;
    t->tag = CF_TABLE_TAG_2;
  }
  return rc;
}

int cf_table1_check(const cf_table1 *t) {
  int rc = CF_OK;
  if (t == NULL) {
    rc = CF_ERR_NULL;
  } else if ((t->tag != CF_TABLE_TAG_1) || (t->x == NULL) || (t->v == NULL) || (t->nx == 0u)) {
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
  } else if ((t->tag != CF_TABLE_TAG_2) || (t->x == NULL) || (t->y == NULL) || (t->z == NULL) ||
             (t->nx == 0u) || (t->ny == 0u)) {
    rc = CF_ERR_UNBOUND;
  } else {
    /* bound */
  }
  return rc;
}

float cf_table1_lookup(const cf_table1 *t, float xq) {
  float r = 0.0f;
  if (cf_table1_check(t) == CF_OK) {
    r = cf_lut1(t->x, t->nx, t->v, xq);
  }
  return r;
}

float cf_table2_lookup(const cf_table2 *t, float xq, float yq) {
  float r = 0.0f;
  if (cf_table2_check(t) == CF_OK) {
    r = cf_lut2(t->x, t->nx, t->y, t->ny, t->z, xq, yq);
  }
  return r;
}
