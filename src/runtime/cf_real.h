/* calforge runtime: the one precision of the runtime's arithmetic.
 *
 * cf_real is the type every runtime function computes in and returns: the
 * table lookups (cf_lut, cf_table), the fuzzy energy manager (cf_fuzzy_map,
 * cf_fuzzy_state) and the brake blending (cf_regen_blend).
 *
 *   float  (the default): what an ECU runs. A single-precision FPU (e.g. a
 *          Cortex-M4F) does it in hardware; double would be emulated.
 *   double (compile with -DCF_REAL_DOUBLE): the simulators' build. calforge
 *          and calforge-rt link the runtime built so: the tuner compares runs
 *          whose fuel differs in the 7th digit, and the offline and runtime
 *          simulators must agree to every printed digit.
 *
 * What does NOT follow cf_real: calibration memory. The arrays of a generated
 * header, a _calib.h record and a bound cf_table are float32 in every build,
 * because that is what the A2L describes (FLOAT32_IEEE) and what is flashed;
 * a double build reads those floats and interpolates them in double.
 *
 * Every translation unit that includes a runtime header must see the same
 * CF_REAL_DOUBLE as the runtime it links (the structs' layouts depend on it):
 * the CMake target cf_runtime carries the definition to its users.
 */
#ifndef CF_REAL_H
#define CF_REAL_H

#include <float.h>

#if defined(CF_REAL_DOUBLE)
typedef double cf_real;
/* A floating constant of type cf_real: CF_REAL_C(0.5). A cast, not a token
 * paste (MISRA C:2012 20.10); exact for the constants the runtime uses. */
#define CF_REAL_C(x) ((cf_real)(x))
/* The largest finite cf_real. */
#define CF_REAL_MAX DBL_MAX
#else
typedef float cf_real;
#define CF_REAL_C(x) ((cf_real)(x))
#define CF_REAL_MAX FLT_MAX
#endif

/* The runtime's one linear interpolation between a and b at f in [0, 1]:
 * (1-f)*a + f*b rather than a + f*(b-a), so that f = 0 and f = 1 return the
 * stored end values bit for bit (a query at or beyond an edge returns the
 * edge's value exactly). */
static inline cf_real cf_lerp(cf_real a, cf_real b, cf_real f) { return ((CF_REAL_C(1.0) - f) * a) + (f * b); }

#endif /* CF_REAL_H */
