/* calforge runtime: the scooter's fuzzy energy manager in map form (SPEC B.3,
 * B.5), as an ECU runs it.
 *
 * The 42-rule zero-order Sugeno system of calforge (7 SOC sets x 6 motor-power
 * sets in strong triangular partitions, product inference, centre-average
 * defuzzification) is EXACTLY the bilinear interpolation of its 7 x 6 grid of
 * rule consequents on the set peaks, clamped at the end peaks. This file holds
 * that map and its evaluation; calforge's offline simulator calls this same
 * code, so an offline result is a runtime result.
 *
 * Plain C99, no heap, no globals: the caller owns the cf_fuzzy_map struct;
 * cf_fuzzy_map_bind() copies the peaks and the map into it after checking
 * them, and precomputes the reciprocal interval widths so that an evaluation
 * does no division.
 *
 * Units: SOC in % (the peaks' unit), motor electrical power P_m in kW, output
 * the battery power P_ba in kW (> 0: the battery discharges). The generator
 * is then commanded P_re = P_m - P_ba (see calforge's docs/physics.md).
 *
 * Precision: cf_real throughout (cf_real.h), the peaks and the map included:
 * float on an ECU (~1e-7 relative against double), double in calforge's
 * simulators, whose rule/map equivalence test asks 1e-12 and whose tuner
 * compares runs that differ in the 7th digit.
 *
 * Layout: map_kW[s * CF_FUZZY_PM_SETS + p] is the consequent at
 * (soc_peaks_pct[s], pm_peaks_kW[p]): the SECOND axis varies fastest, as in
 * cf_lut.h.
 */
#ifndef CF_FUZZY_MAP_H
#define CF_FUZZY_MAP_H

#include "cf_real.h"
#include "cf_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CF_FUZZY_SOC_SETS 7
#define CF_FUZZY_PM_SETS 6
#define CF_FUZZY_MAP_SIZE (CF_FUZZY_SOC_SETS * CF_FUZZY_PM_SETS)

typedef struct {
  cf_real soc_peaks_pct[CF_FUZZY_SOC_SETS];
  cf_real pm_peaks_kW[CF_FUZZY_PM_SETS];
  cf_real map_kW[CF_FUZZY_MAP_SIZE];
  /* 1 / (peak[i+1] - peak[i]), filled by bind. */
  cf_real soc_inv_width[CF_FUZZY_SOC_SETS - 1];
  cf_real pm_inv_width[CF_FUZZY_PM_SETS - 1];
} cf_fuzzy_map;

/* Checks and copies the 7 SOC peaks (%), the 6 P_m peaks (kW) and the 42 map
 * values (kW) into *m. Returns CF_OK or the runtime's shared code of the first
 * problem (cf_status.h, named by cf_strerror): CF_ERR_NULL, CF_ERR_AXIS_NONFINITE
 * or CF_ERR_AXIS_ORDER (SOC peaks checked before P_m peaks),
 * CF_ERR_VALUE_NONFINITE (a map value); on error *m is left unchanged. */
int cf_fuzzy_map_bind(cf_fuzzy_map *m, const cf_real *soc_peaks_pct, const cf_real *pm_peaks_kW,
                      const cf_real *map_kW);

/* P_ba (kW) at (soc_pct, pm_kW); both inputs clamped to the end peaks first
 * (the end sets are shoulders). A NaN input returns NaN. m must be bound. */
cf_real cf_fuzzy_map_eval(const cf_fuzzy_map *m, cf_real soc_pct, cf_real pm_kW);

#ifdef __cplusplus
}
#endif

#endif /* CF_FUZZY_MAP_H */
