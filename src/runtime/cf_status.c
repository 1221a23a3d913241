/* calforge runtime: the one message function for the shared return codes
 * (cf_status.h). */
#include "cf_status.h"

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
