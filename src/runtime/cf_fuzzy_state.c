/* calforge runtime: the stateful fuzzy energy manager; see cf_fuzzy_state.h. */
#include "cf_fuzzy_state.h"

#include <math.h>
#include <stddef.h>

int cf_fuzzy_state_bind(cf_fuzzy_state *s, const cf_real *soc_peaks_pct, const cf_real *pm_peaks_kW,
                        const cf_real *off_map_kW, const cf_real *on_map_kW, cf_real p_start_kW, cf_real p_stop_kW,
                        cf_real min_on_time_s) {
  cf_fuzzy_state t;
  int rc;
  if ((s == NULL) || (on_map_kW == NULL)) return CF_ERR_NULL;
  rc = cf_fuzzy_map_bind(&t.off, soc_peaks_pct, pm_peaks_kW, off_map_kW);
  if (rc != CF_OK) return rc;
  rc = cf_fuzzy_map_bind(&t.on, soc_peaks_pct, pm_peaks_kW, on_map_kW);
  if (rc != CF_OK) return rc;
  if (!isfinite(p_start_kW) || !isfinite(p_stop_kW) || !isfinite(min_on_time_s) || (min_on_time_s < CF_REAL_C(0.0))) {
    return CF_ERR_BADPARAM;
  }
  t.p_start_kW = p_start_kW;
  t.p_stop_kW = p_stop_kW;
  t.min_on_time_s = min_on_time_s;
  *s = t;
  return CF_OK;
}

void cf_fuzzy_state_reset(cf_fuzzy_state_mem *g, int on) {
  if (g == NULL) return;
  g->on = on != 0 ? 1 : 0;
  g->on_time_s = CF_REAL_C(0.0);
}

cf_real cf_fuzzy_state_advance(cf_real p_start_kW, cf_real p_stop_kW, cf_real min_on_time_s, cf_fuzzy_state_mem *g,
                              cf_real p_re_kW, cf_real dt_s) {
  cf_real out = p_re_kW;
  if (g->on == 0) {
    if (p_re_kW >= p_start_kW) { /* starts */
      g->on = 1;
      g->on_time_s = dt_s;
    } else { /* stays off */
      out = CF_REAL_C(0.0);
    }
  } else if ((p_re_kW < p_stop_kW) && (g->on_time_s >= min_on_time_s)) { /* stops */
    g->on = 0;
    g->on_time_s = CF_REAL_C(0.0);
    out = CF_REAL_C(0.0);
  } else { /* runs */
    g->on_time_s += dt_s;
  }
  return out;
}

int cf_fuzzy_state_step(const cf_fuzzy_state *s, cf_fuzzy_state_mem *g, cf_real soc_pct, cf_real pm_kW, cf_real dt_s,
                        cf_real *p_re_kW) {
  const cf_fuzzy_map *map;
  if ((s == NULL) || (g == NULL) || (p_re_kW == NULL)) return CF_ERR_NULL;
  *p_re_kW = CF_REAL_C(0.0);
  if (!isfinite(soc_pct) || !isfinite(pm_kW) || !isfinite(dt_s) || !(dt_s > CF_REAL_C(0.0))) return CF_ERR_BADINPUT;
  map = (g->on == 0) ? &s->off : &s->on;
  *p_re_kW = cf_fuzzy_state_advance(s->p_start_kW, s->p_stop_kW, s->min_on_time_s, g,
                                    pm_kW - cf_fuzzy_map_eval(map, soc_pct, pm_kW), dt_s);
  return CF_OK;
}
