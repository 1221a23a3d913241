#include "rt_model.h"
#include "plant_interp.h"
#include "rt_scooter_model.h"
#include "plant_ev_sim.h"
#include "plant_ev_tables.h"
#include "plant_scooter_tables.h"

#include <math.h>
#include <string.h>

static int rt_finite(double x) { return isfinite(x) ? 1 : 0; }

static int rt_axis_ok(const plant_axis *a) {
  size_t i;
  if (a->x == NULL || a->n == 0) return 0;
  for (i = 0; i < a->n; ++i) {
    if (!rt_finite(a->x[i])) return 0;
    if (i > 0 && !(a->x[i] > a->x[i - 1])) return 0;
  }
  return 1;
}
static int rt_values_ok(const double *v, size_t n) {
  size_t i;
  if (v == NULL) return 0;
  for (i = 0; i < n; ++i)
    if (!rt_finite(v[i])) return 0;
  return 1;
}
/* Same breakpoints, value for value. */
static int rt_same_axis(const plant_axis *a, const plant_axis *b) {
  size_t i;
  if (a->n != b->n) return 0;
  for (i = 0; i < a->n; ++i)
    if (a->x[i] != b->x[i]) return 0;
  return 1;
}

static int rt_curve_ok(const plant_curve *c) { return rt_axis_ok(&c->x) && rt_values_ok(c->v, c->x.n); }
static int rt_map_ok(const plant_map *m) {
  return rt_axis_ok(&m->x) && rt_axis_ok(&m->y) && rt_values_ok(m->z, m->x.n * m->y.n);
}
static int rt_positive_values(const double *v, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (!(v[i] > 0.0)) return 0;
  return 1;
}
/* Both motor loss maps hold losses >= 0 (models/motor.hpp builds them so). */
static int rt_motor_losses_ok(const plant_map *drive, const plant_map *gen) {
  size_t i;
  for (i = 0; i < drive->x.n * drive->y.n; ++i)
    if (!(drive->z[i] >= 0.0)) return 0;
  for (i = 0; i < gen->x.n * gen->y.n; ++i)
    if (!(gen->z[i] >= 0.0)) return 0;
  return 1;
}

/* Every scalar of the list against its bounds: the first problem into buf. */
#define RT_EV_BOUND(kind, field, id, unit, lo, lo_open, hi, desc) \
  if (plant_table_bound_problem(plant_ev_table(PLANT_EV_##id), p->field, buf, len) != NULL) return buf;
#define RT_SCOOTER_BOUND(kind, field, id, unit, lo, lo_open, hi, desc) \
  if (plant_table_bound_problem(plant_scooter_table(PLANT_SCOOTER_##id), p->field, buf, len) != NULL) return buf;

const char *rt_plant_problem(const plant_ev *p, char *buf, size_t len) {
  PLANT_EV_SCALARS(RT_EV_BOUND)
  if (!rt_curve_ok(&p->motor_drive_torque_max_Nm) || !rt_map_ok(&p->motor_drive_loss_W) ||
      !rt_map_ok(&p->motor_gen_loss_W))
    return "motor tables must have increasing finite axes and finite values";
  if (!rt_motor_losses_ok(&p->motor_drive_loss_W, &p->motor_gen_loss_W)) return "motor losses must be >= 0";
  if (!rt_curve_ok(&p->battery_voc_V) || !rt_curve_ok(&p->battery_r_dis_ohm) || !rt_curve_ok(&p->battery_r_chg_ohm))
    return "battery tables must have increasing finite axes and finite values";
  if (!rt_positive_values(p->battery_voc_V.v, p->battery_voc_V.x.n) ||
      !rt_positive_values(p->battery_r_dis_ohm.v, p->battery_r_dis_ohm.x.n) ||
      !rt_positive_values(p->battery_r_chg_ohm.v, p->battery_r_chg_ohm.x.n))
    return "battery voltage and resistances must be > 0";
  { /* what the shared loop indexes without bounds tests (2 points an axis, one SOC axis) */
    const char *why = plant_ev_sim_problem(p);
    if (why != NULL) return why;
  }
  if (p->battery_voc_by_temperature_V.x.n > 0) { /* a pack that warms (absent in the embedded build) */
    const plant_map *m[3] = {&p->battery_voc_by_temperature_V, &p->battery_r_dis_by_temperature_ohm,
                          &p->battery_r_chg_by_temperature_ohm};
    const plant_curve *cap = &p->battery_capacity_by_temperature_Ah, *eta = &p->battery_coulombic_eff_by_temperature;
    size_t i;
    for (i = 0; i < 3; ++i) {
      if (!rt_map_ok(m[i]) || !rt_positive_values(m[i]->z, m[i]->x.n * m[i]->y.n))
        return "battery tables over temperature must have increasing finite axes and values > 0";
      if (!rt_same_axis(&m[i]->y, &p->battery_voc_V.x) || !rt_same_axis(&m[i]->x, &cap->x))
        return "battery tables over temperature must share the data's temperature axis and the SOC axis";
    }
    if (!rt_curve_ok(cap) || !rt_positive_values(cap->v, cap->x.n) || !rt_curve_ok(eta) ||
        !rt_same_axis(&eta->x, &cap->x))
      return "battery capacity and coulombic efficiency over temperature must be curves of values > 0";
    for (i = 0; i < eta->x.n; ++i)
      if (!(eta->v[i] > 0.0 && eta->v[i] <= 1.0)) return "coulombic efficiency over temperature must be in (0, 1]";
  }
  if (p->thermal_enabled != 0.0 && !(p->thermal_heat_capacity_J_per_K > 0.0))
    return "the thermal model is enabled but the pack has no heat capacity (cell data without [thermal])";
  return NULL;
}

const char *rt_scooter_plant_problem(const rt_scooter_plant *p, char *buf, size_t len) {
  PLANT_SCOOTER_SCALARS(RT_SCOOTER_BOUND)
  if (!rt_map_ok(&p->motor_drive_loss_W) || !rt_map_ok(&p->motor_gen_loss_W))
    return "motor maps must have increasing finite axes and finite values";
  if (!rt_motor_losses_ok(&p->motor_drive_loss_W, &p->motor_gen_loss_W)) return "motor losses must be >= 0";
  if (!rt_curve_ok(&p->battery_voc_V) || !rt_positive_values(p->battery_voc_V.v, p->battery_voc_V.x.n))
    return "battery open-circuit voltage must be a curve of finite values > 0 on an increasing axis";
  if (!(p->battery_soc_min < p->battery_soc_max)) return "battery SOC range must satisfy 0 <= min < max <= 1";
  if (!(p->genset_power_max_W > p->genset_power_min_W)) return "genset power range must satisfy 0 < min < max";
  if (!rt_curve_ok(&p->genset_fuel_rate_g_per_s)) return "genset fuel curve must have an increasing finite axis and finite values";
  if (!(p->ems_soc_low < p->ems_soc_high)) return "energy-manager SOC window must satisfy 0 <= low < high <= 1";
  if (!(p->initial_soc >= p->battery_soc_min && p->initial_soc <= p->battery_soc_max))
    return "initial SOC must lie in the battery's SOC range";
  return NULL;
}

void rt_blend_params_of(const plant_ev *p, cf_braking_t braking, cf_blend_params *bp) {
  size_t i;
  memset(bp, 0, sizeof *bp);
  bp->strategy = braking;
  bp->passive_model = p->blend_passive_curve == 1.0 ? CF_PASSIVE_CURVE : CF_PASSIVE_SHARE;
  bp->passive_regen_share = p->blend_passive_regen_share;
  bp->curve_n = p->brake_n;
  for (i = 0; i < p->brake_n && i < CF_BLEND_CURVE_MAX; ++i) {
    bp->curve_pedal[i] = p->brake_pedal[i];
    bp->curve_force_N[i] = p->brake_force_N[i];
  }
  bp->friction_capacity_N = p->brake_capacity_N;
  bp->sample_time_s = p->blend_sample_time_s;
  bp->torque_rate_limit_Nm = p->blend_torque_rate_limit_Nm;
  bp->force_per_torque = cf_regen_force_per_torque(p->gear_ratio, p->wheel_radius_m, p->drivetrain_efficiency);
}
