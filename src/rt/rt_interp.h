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

/* The same for the EV plant's tables, whose axes have at least 2 points
 * (rt_plant_problem checks it), with hints only these functions set (so
 * always <= n - 2): the next breakpoint is +1 and the hinted interval needs
 * no bounds test. The step's hottest lookups; same values bit for bit. */
static inline plant_cell rt_locate_near2(const rt_axis *a, double x, size_t *hint) {
  const size_t i = *hint;
  plant_cell c;
  if (x >= a->x[i] && x < a->x[i + 1]) {
    c.i = i;
    c.t = plant_fraction(a->x, i, x);
    return c;
  }
  return plant_locate_near(a->x, a->n, x, hint);
}
static inline double rt_curve_at_hint2(const rt_curve *c, double x, size_t *hint) {
  return plant_curve_value(c->v, 1, rt_locate_near2(&c->x, x, hint));
}
static inline double rt_map_at_hint2(const rt_map *m, double x, double y, size_t *hx, size_t *hy) {
  return plant_map_value(m->z, m->y.n, m->y.n, 1, rt_locate_near2(&m->x, x, hx), rt_locate_near2(&m->y, y, hy));
}

#endif /* RT_INTERP_H */
