/* calforge runtime: the fuzzy energy manager in map form; see cf_fuzzy_map.h. */
#include "cf_fuzzy_map.h"

#include <math.h>
#include <stddef.h>

static int all_finite(const double *v, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

static int strictly_increasing(const double *v, size_t n) {
  size_t i;
  for (i = 1; i < n; ++i)
    if (!(v[i] > v[i - 1])) return 0;
  return 1;
}

int cf_fuzzy_map_bind(cf_fuzzy_map *m, const double *soc_peaks_pct, const double *pm_peaks_kW,
                      const double *map_kW) {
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
  for (i = 0; i + 1 < CF_FUZZY_SOC_SETS; ++i) m->soc_inv_width[i] = 1.0 / (soc_peaks_pct[i + 1] - soc_peaks_pct[i]);
  for (i = 0; i + 1 < CF_FUZZY_PM_SETS; ++i) m->pm_inv_width[i] = 1.0 / (pm_peaks_kW[i + 1] - pm_peaks_kW[i]);
  return CF_OK;
}

/* Interval i (0 .. n-2) of x among the n peaks c and the fraction in [0, 1],
 * with x clamped to [c[0], c[n-1]]. A linear scan: n is 6 or 7, and it beats a
 * bisection there. */
static size_t locate(const double *c, const double *inv_w, size_t n, double x, double *f) {
  size_t i = 0;
  if (!(x > c[0])) {
    *f = 0.0;
    return 0;
  }
  if (!(x < c[n - 1])) {
    *f = 1.0;
    return n - 2;
  }
  while (i + 2 < n && x >= c[i + 1]) ++i;
  *f = (x - c[i]) * inv_w[i];
  return i;
}

double cf_fuzzy_map_eval(const cf_fuzzy_map *m, double soc_pct, double pm_kW) {
  double fs, fp;
  size_t is, ip;
  const double *z0, *z1;
  if (soc_pct != soc_pct || pm_kW != pm_kW) return soc_pct + pm_kW; /* NaN in, NaN out */
  is = locate(m->soc_peaks_pct, m->soc_inv_width, CF_FUZZY_SOC_SETS, soc_pct, &fs);
  ip = locate(m->pm_peaks_kW, m->pm_inv_width, CF_FUZZY_PM_SETS, pm_kW, &fp);
  z0 = m->map_kW + is * CF_FUZZY_PM_SETS + ip;
  z1 = z0 + CF_FUZZY_PM_SETS;
  /* Bilinear: first along P_m on both SOC rows, then along SOC. */
  {
    const double a = z0[0] + fp * (z0[1] - z0[0]);
    const double b = z1[0] + fp * (z1[1] - z1[0]);
    return a + fs * (b - a);
  }
}
