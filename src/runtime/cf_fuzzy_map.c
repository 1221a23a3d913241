/* calforge runtime: the fuzzy energy manager in map form; see cf_fuzzy_map.h. */
#include "cf_fuzzy_map.h"

#include "cf_locate.h"

#include <math.h>
#include <stddef.h>

static int all_finite(const cf_real *v, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

static int strictly_increasing(const cf_real *v, size_t n) {
  size_t i;
  for (i = 1; i < n; ++i)
    if (!(v[i] > v[i - 1])) return 0;
  return 1;
}

int cf_fuzzy_map_bind(cf_fuzzy_map *m, const cf_real *soc_peaks_pct, const cf_real *pm_peaks_kW,
                      const cf_real *map_kW) {
  size_t i;
  if (m == NULL || soc_peaks_pct == NULL || pm_peaks_kW == NULL || map_kW == NULL) return CF_ERR_NULL;
  if (!all_finite(soc_peaks_pct, CF_FUZZY_SOC_SETS)) return CF_ERR_AXIS_NONFINITE;
  if (!strictly_increasing(soc_peaks_pct, CF_FUZZY_SOC_SETS)) return CF_ERR_AXIS_ORDER;
  if (!all_finite(pm_peaks_kW, CF_FUZZY_PM_SETS)) return CF_ERR_AXIS_NONFINITE;
  if (!strictly_increasing(pm_peaks_kW, CF_FUZZY_PM_SETS)) return CF_ERR_AXIS_ORDER;
  if (!all_finite(map_kW, CF_FUZZY_MAP_SIZE)) return CF_ERR_VALUE_NONFINITE;
  for (i = 0; i < CF_FUZZY_SOC_SETS; ++i) m->soc_peaks_pct[i] = soc_peaks_pct[i];
  for (i = 0; i < CF_FUZZY_PM_SETS; ++i) m->pm_peaks_kW[i] = pm_peaks_kW[i];
  for (i = 0; i < CF_FUZZY_MAP_SIZE; ++i) m->map_kW[i] = map_kW[i];
  for (i = 0; i + 1 < CF_FUZZY_SOC_SETS; ++i) m->soc_inv_width[i] = CF_REAL_C(1.0) / (soc_peaks_pct[i + 1] - soc_peaks_pct[i]);
  for (i = 0; i + 1 < CF_FUZZY_PM_SETS; ++i) m->pm_inv_width[i] = CF_REAL_C(1.0) / (pm_peaks_kW[i + 1] - pm_peaks_kW[i]);
  return CF_OK;
}

cf_real cf_fuzzy_map_eval(const cf_fuzzy_map *m, cf_real soc_pct, cf_real pm_kW) {
  cf_real fs, fp;
  size_t is, ip;
  const cf_real *z0, *z1;
  if (soc_pct != soc_pct || pm_kW != pm_kW) return soc_pct + pm_kW; /* NaN in, NaN out */
  is = cf_locate_scan(m->soc_peaks_pct, m->soc_inv_width, CF_FUZZY_SOC_SETS, soc_pct, &fs);
  ip = cf_locate_scan(m->pm_peaks_kW, m->pm_inv_width, CF_FUZZY_PM_SETS, pm_kW, &fp);
  z0 = m->map_kW + is * CF_FUZZY_PM_SETS + ip;
  z1 = z0 + CF_FUZZY_PM_SETS;
  /* Bilinear: first along P_m on both SOC rows, then along SOC. */
  {
    const cf_real a = z0[0] + fp * (z0[1] - z0[0]);
    const cf_real b = z1[0] + fp * (z1[1] - z1[0]);
    return a + fs * (b - a);
  }
}
