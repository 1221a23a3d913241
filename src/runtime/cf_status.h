/* calforge runtime: the return codes every runtime function shares, and the
 * message function that names them.
 *
 * Plain C99. 0 is success, every error is negative; the values are stable
 * (an ECU may log them).
 */
#ifndef CF_STATUS_H
#define CF_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

#define CF_OK 0
#define CF_ERR_BADPARAM (-1)       /* a parameter is not finite or out of range */
#define CF_ERR_BADINPUT (-2)       /* an input is not finite or out of range */
#define CF_ERR_NULL (-3)           /* a null pointer */
#define CF_ERR_EMPTY (-4)          /* an axis with no breakpoints */
#define CF_ERR_SIZE (-5)           /* value count is not the product of the axis sizes */
#define CF_ERR_AXIS_NONFINITE (-6) /* an axis breakpoint is NaN or infinite */
#define CF_ERR_AXIS_ORDER (-7)     /* an axis is not strictly increasing */
#define CF_ERR_VALUE_NONFINITE (-8) /* a table value is NaN or infinite */
#define CF_ERR_UNBOUND (-9)        /* a table struct that no successful bind set up */

/* A short English sentence for a code (never NULL; unknown codes get
 * "unknown runtime error code"). */
const char *cf_strerror(int code);

#ifdef __cplusplus
}
#endif

#endif /* CF_STATUS_H */
