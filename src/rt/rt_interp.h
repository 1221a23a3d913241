/* calforge-rt: hinted clamped lookups in the plant's curves and maps (the
 * simulation loops'), thin wrappers over src/plant/plant_interp.h: the values
 * of rt_curve_at / rt_map_at bit for bit, the hint (the interval of a
 * previous query; any value is safe) only changes where the search starts. */
#ifndef RT_INTERP_H
#define RT_INTERP_H

#include "plant_interp.h"
#include "rt_model.h"

static inline double rt_curve_at_hint(const rt_curve *c, double x, size_t *hint) {
  return plant_curve_value(c->v, c->x.n > 1 ? 1 : 0, plant_locate_near(c->x.x, c->x.n, x, hint));
}

static inline double rt_map_at_hint(const rt_map *m, double x, double y, size_t *hx, size_t *hy) {
  const size_t ny = m->y.n;
  return plant_map_value(m->z, ny, m->x.n > 1 ? ny : 0, ny > 1 ? 1 : 0, plant_locate_near(m->x.x, m->x.n, x, hx),
                         plant_locate_near(m->y.x, ny, y, hy));
}

#endif /* RT_INTERP_H */
