/* calforge runtime: the return codes every runtime function shares, and the
 * message function that names them (cf_status.c): cf_table, cf_regen_blend
 * and cf_fuzzy_map all return these codes, and cf_strerror is the only
 * message function.
 *
 * Plain C99. 0 is success, every error is negative; the values are stable
 * (an ECU may log them).
 */
#ifndef CF_STATUS_H
#define CF_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* The one status type of the runtime: every function that can fail returns
 * one of these (as int, so that callers may store it plainly). */
typedef enum {
  CF_OK = 0,
  CF_ERR_BADPARAM = -1,        /* a parameter is not finite or out of range */
  CF_ERR_BADINPUT = -2,        /* an input is not finite or out of range */
  CF_ERR_NULL = -3,            /* a null pointer */
  CF_ERR_EMPTY = -4,           /* an axis with no breakpoints */
  CF_ERR_SIZE = -5,            /* value count is not the product of the axis sizes */
  CF_ERR_AXIS_NONFINITE = -6,  /* an axis breakpoint (or fuzzy set peak) is NaN or infinite */
  CF_ERR_AXIS_ORDER = -7,      /* an axis (or the fuzzy set peaks) not strictly increasing */
  CF_ERR_VALUE_NONFINITE = -8, /* a table (or fuzzy map) value is NaN or infinite */
  CF_ERR_UNBOUND = -9          /* a table struct that no successful bind set up */
} cf_status;

/* A short English sentence for a code (never NULL; unknown codes get
 * "unknown runtime error code"). */
const char *cf_strerror(int code);

#ifdef __cplusplus
}
#endif

#endif /* CF_STATUS_H */
