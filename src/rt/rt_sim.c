#include "rt_sim.h"

#include <math.h>
#include <string.h>

#include "cf_regen_blend_step.h"
#include "plant_battery_thermal.h"
#include "plant_driver.h"
#include "plant_ev_ledger.h"
#include "plant_interp.h"
#include "plant_motor.h"
#include "plant_road.h"
#include "rt_interp.h"

/* The plant's equations are the kernels of src/plant/ (plant_road.h,
 * plant_driver.h, plant_motor.h, plant_battery.h, plant_ev_ledger.h), the
 * very functions the C++ simulator (src/ev/ev_sim.cpp) calls: this file holds
 * only the run's loop, its lookups and the cycle's bookkeeping. */

static double rt_max(double a, double b) { return a > b ? a : b; }
static double rt_min(double a, double b) { return a < b ? a : b; }

/* The blending step's input: brake pedal [0, 1], force demand (N), table
 * limit (N*m), step (s). */
static cf_blend_input rt_blend_in(double pedal, double cmd_N, double regen_max_Nm, double dt) {
  cf_blend_input in;
  in.pedal = pedal;
  in.brake_force_cmd_N = cmd_N;
  in.regen_torque_max_Nm = regen_max_Nm;
  in.dt_s = dt;
  return in;
}

/* Interval hints of the plant's lookups (values as without them). */
typedef struct {
  size_t tmax_w, drive_w, drive_t, gen_w, gen_t, soc_voc, soc_lim;
} rt_hints;

/* models/powertrain.hpp's motor powers: no lookup when not driving. */
static double rt_drive_power(const rt_plant *p, double tau, double w, rt_hints *h) {
  if (!plant_motor_drives(tau, w)) return 0.0;
  return plant_motor_drive_power(tau, w, rt_map_at_hint2(&p->motor_drive_loss_W, w, tau, &h->drive_w, &h->drive_t));
}
static double rt_gen_power(const rt_plant *p, double tau, double w, rt_hints *h) {
  return plant_motor_gen_power(tau, w, rt_map_at_hint2(&p->motor_gen_loss_W, w, tau, &h->gen_w, &h->gen_t));
}
static double rt_power_limit(const rt_plant *p, double voc, double r) {
  return plant_rint_discharge_power_limit(voc, r, p->battery_connection_resistance_ohm, p->battery_voltage_min_V,
                                          p->battery_discharge_current_max_A);
}
/* The battery curves share one SOC axis (rt_plant_problem checks it). */
static double rt_discharge_power_limit(const rt_plant *p, double soc, rt_hints *h) {
  const plant_cell c = rt_locate_near2(&p->battery_voc_V.x, soc, &h->soc_lim);
  return rt_power_limit(p, plant_curve_value(p->battery_voc_V.v, 1, c), plant_curve_value(p->battery_r_dis_ohm.v, 1, c));
}
static double rt_discharge_power_floor(const rt_plant *p) {
  size_t i;
  double voc_min = p->battery_voc_V.v[0], r_max = p->battery_r_dis_ohm.v[0];
  for (i = 1; i < p->battery_voc_V.x.n; ++i) voc_min = rt_min(voc_min, p->battery_voc_V.v[i]);
  for (i = 1; i < p->battery_r_dis_ohm.x.n; ++i) r_max = rt_max(r_max, p->battery_r_dis_ohm.v[i]);
  return rt_power_limit(p, voc_min, r_max);
}

/* models/powertrain.hpp battery_step: one SOC locate for V_oc and R_b. */
static plant_battery_step rt_battery(const rt_plant *p, double soc, double p_bus, double dt, rt_hints *h) {
  const rt_curve *r = p_bus < 0.0 ? &p->battery_r_chg_ohm : &p->battery_r_dis_ohm;
  const plant_cell c = rt_locate_near2(&p->battery_voc_V.x, soc, &h->soc_voc);
  return plant_battery_step_at(plant_curve_value(p->battery_voc_V.v, 1, c), plant_curve_value(r->v, 1, c),
                               p->battery_connection_resistance_ohm, p->battery_coulombic_eff, p->battery_capacity_Ah,
                               soc, p_bus, dt);
}

/* ---- cycle ---- */

size_t rt_find_stops(const rt_cycle *c, rt_stop *buf, size_t cap) {
  size_t i, count = 0;
  for (i = 1; i < c->n; ++i) {
    size_t j;
    if (!(c->speed_mps[i] == 0.0 && c->speed_mps[i - 1] > 0.0)) continue;
    j = i - 1;
    while (j > 0 && c->speed_mps[j - 1] > c->speed_mps[j]) --j;
    if (buf != NULL && count < cap) {
      buf[count].t_start_s = c->time_s[j];
      buf[count].t_end_s = c->time_s[i];
      buf[count].e_kin_start_J = 0.0;
    }
    ++count;
  }
  return count;
}

/* Linear interpolation in the cycle's samples at non-decreasing times
 * (ev_sim.cpp's CycleCursor, the same doubles). The current segment's ends
 * are kept, so a step inside it costs one comparison: for t in [t_j, t_j+1)
 * the fraction (t - t_j) / (t_j+1 - t_j) is exactly what the full form
 * (0 at t <= t_j, 1 at t >= t_j+1) gives, as t = t_j makes it +0. A cycle
 * without grade (every sample 0) skips the grade's interpolation: it is 0. */
typedef struct {
  const rt_cycle *c;
  size_t j;
  double f, inv, tj, tn, vj, vn, gj, gn;
  int flat;
} rt_cursor;

static void rt_cursor_init(rt_cursor *k, const rt_cycle *c) {
  size_t i;
  memset(k, 0, sizeof *k);
  k->c = c;
  k->flat = 1;
  for (i = 0; i < c->n; ++i)
    if (c->grade_rad[i] != 0.0) k->flat = 0;
  k->tn = -HUGE_VAL; /* the first seek loads segment 0 */
}

/* The step's small helpers and the run are inlined into each of the run's
 * two instantiations (rt_run): GCC's own heuristics stop inlining them once
 * the run is inlined twice. */
#if defined(__GNUC__)
#define RT_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define RT_ALWAYS_INLINE inline
#endif

static void rt_seek_segment(rt_cursor *k, double t) {
  const rt_cycle *c = k->c;
  const int first = k->tn == -HUGE_VAL;
  const size_t j0 = k->j;
  while (k->j + 2 < c->n && c->time_s[k->j + 1] <= t) ++k->j;
  if (first || k->j != j0) {
    k->tj = c->time_s[k->j];
    k->tn = c->time_s[k->j + 1];
    k->inv = 1.0 / (k->tn - k->tj);
    k->vj = c->speed_mps[k->j];
    k->vn = c->speed_mps[k->j + 1];
    k->gj = c->grade_rad[k->j];
    k->gn = c->grade_rad[k->j + 1];
  }
  k->f = t <= k->tj ? 0.0 : (t >= k->tn ? 1.0 : (t - k->tj) * k->inv);
}

/* Inline: the common case (t inside the current segment) is one comparison. */
static RT_ALWAYS_INLINE void rt_seek(rt_cursor *k, double t) {
  if (t < k->tn) k->f = (t - k->tj) * k->inv;
  else rt_seek_segment(k, t);
}
static double rt_cur_speed(const rt_cursor *k) { return (1.0 - k->f) * k->vj + k->f * k->vn; }
static double rt_cur_grade(const rt_cursor *k) { return k->flat ? 0.0 : (1.0 - k->f) * k->gj + k->f * k->gn; }

double rt_top_speed_mps(const rt_plant *p) {
  const rt_axis *w = &p->motor_drive_torque_max_Nm.x;
  return plant_vehicle_speed_mps(w->x[w->n - 1], p->gear_ratio, p->wheel_radius_m);
}

/* The first step k (of n) whose start t0 + k dt is at or after t - snap:
 * where a stop boundary at t takes effect (ev_sim.cpp's first_step_from). */
static size_t rt_first_step_from(double t, double t0, double dt, double snap, size_t n) {
  const double guess = ceil((t - snap - t0) / dt);
  size_t k = guess <= 0.0 ? 0 : (guess >= (double)n ? n : (size_t)guess);
  while (k > 0 && t0 + (double)(k - 1) * dt >= t - snap) --k; /* settle on the exact predicate */
  while (k < n && !(t0 + (double)k * dt >= t - snap)) ++k;
  return k;
}

/* From stop i on, the first stop that some step falls in (its begin step
 * before its end step); *k_begin its begin step, or n if there is none. */
static size_t rt_next_stop(const rt_stop *stops, size_t n_stops, size_t i, double t0, double dt, size_t n,
                           size_t *k_begin) {
  const double snap = 1e-9 * dt;
  for (; i < n_stops; ++i) {
    const size_t k0 = rt_first_step_from(stops[i].t_start_s, t0, dt, snap, n);
    if (k0 < rt_first_step_from(stops[i].t_end_s, t0, dt, snap, n)) {
      *k_begin = k0;
      return i;
    }
  }
  *k_begin = n;
  return n_stops;
}

/* ---- a pack that warms: the columns of the plant tables (plant_battery.h) ---- */

static plant_pack_columns rt_pack_columns(const rt_plant *p) {
  plant_pack_columns c;
  c.t_C = p->battery_voc_by_temperature_V.x.x;
  c.nt = p->battery_voc_by_temperature_V.x.n;
  c.soc = p->battery_voc_by_temperature_V.y.x;
  c.ns = p->battery_voc_by_temperature_V.y.n;
  c.voc_V = p->battery_voc_by_temperature_V.z;
  c.r_dis_ohm = p->battery_r_dis_by_temperature_ohm.z;
  c.r_chg_ohm = p->battery_r_chg_by_temperature_ohm.z;
  c.capacity_Ah = p->battery_capacity_by_temperature_Ah.v;
  c.coulombic_eff = p->battery_coulombic_eff_by_temperature.v;
  return c;
}

/* ---- the run ---- */

/* The run, inlined twice with `thermal` a constant (0: the fixed pack, with
 * nothing of the warming path left in its loop; 1: the pack warms), as the
 * C++ simulator compiles its loop twice (ev/ev_sim_loop.hpp). */
static RT_ALWAYS_INLINE int rt_run(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt, double soc0,
                                   const int thermal, const rt_thermal_run *th, rt_stop *stops, size_t stops_cap,
                                   rt_result *r) {
  /* The step reads the plant and the blending's parameters and state from
   * locals whose address no outside function sees: the compiler can keep
   * them in registers across the stores to stops[] and the table lookup. */
  const rt_plant plant = m->plant;
  const rt_plant *p = &plant;
  plant_driver_params driver;
  cf_blend_params bp, bp_checked;
  cf_blend_state bs, bs_reset;
  rt_cursor cur;
  rt_hints hints;
  plant_road_coeffs road_k;
  plant_ev_sums sums; /* accumulated here (no aliasing with *m), the ledger formed at the end */
  double t0, span, m_eq, inv_m_eq, m_eq_over_dt, fpt_drive, g_mtr, drive_full_N, g_brk, drive_loss_max,
      p_limit_floor, v, v_ref, soc, integral = 0.0, err_sq = 0.0, err_max = 0.0, kw_to_rpm, e_kin_start;
  size_t n, k, i, n_stops, stop_i, stop_k;
  /* the pack's temperature (thermal: it warms, from th) */
  plant_pack_thermal kernel;
  plant_pack_columns columns;
  double temp = 0.0, temp_max = 0.0, chem_in_eta = 0.0;

  memset(r, 0, sizeof *r);
  memset(&hints, 0, sizeof hints);
  {
    char why[256];
    if (rt_plant_problem(&m->plant, why, sizeof why) != NULL) return CF_ERR_BADPARAM;
  }
  if ((m->regen_3d ? cf_table3_check(&m->regen3) : cf_table2_check(&m->regen)) != CF_OK) return CF_ERR_UNBOUND;
  if (c == NULL || c->n < 2) return CF_ERR_BADPARAM;
  if (!(dt > 0.0) || !(dt <= 1e300) || !(soc0 >= 0.0 && soc0 <= 1.0)) return CF_ERR_BADPARAM;
  t0 = c->time_s[0];
  span = c->time_s[c->n - 1] - t0;
  if (!(dt <= span)) return CF_ERR_BADPARAM;
  if (span / dt > 1e8) return CF_ERR_BADPARAM;
  n = (size_t)floor(span / dt + 1e-9);
  n_stops = rt_find_stops(c, stops, stops_cap);
  if (n_stops > stops_cap) return CF_ERR_BADPARAM;

  m_eq = plant_equivalent_mass_kg(p->mass_kg, p->rotating_mass_kg);
  inv_m_eq = 1.0 / m_eq;
  m_eq_over_dt = m_eq / dt;
  fpt_drive = plant_drive_force_per_torque(p->gear_ratio, p->drivetrain_efficiency, p->wheel_radius_m);
  g_mtr = p->motor_drive_torque_max_Nm.v[0];
  for (i = 1; i < p->motor_drive_torque_max_Nm.x.n; ++i) g_mtr = rt_max(g_mtr, p->motor_drive_torque_max_Nm.v[i]);
  drive_full_N = g_mtr * fpt_drive;
  g_brk = p->brake_pedal_gain_N;
  {
    const rt_map *e = &p->motor_drive_loss_W; /* its largest node: P_dis <= tau w + this */
    drive_loss_max = e->z[0];
    for (i = 1; i < e->x.n * e->y.n; ++i) drive_loss_max = rt_max(drive_loss_max, e->z[i]);
  }
  p_limit_floor = rt_discharge_power_floor(p);
  memset(&kernel, 0, sizeof kernel);
  memset(&columns, 0, sizeof columns);
  if (thermal) {
    const rt_axis *tc = &p->battery_voc_by_temperature_V.x;
    if (tc->n == 0 || !(p->thermal_heat_capacity_J_per_K > 0.0)) return CF_ERR_BADPARAM;
    if (!(th->temperature_start_C >= tc->x[0] && th->temperature_start_C <= tc->x[tc->n - 1])) return CF_ERR_BADPARAM;
    if (!(th->ambient_C >= -40.0 && th->ambient_C <= 60.0)) return CF_ERR_BADPARAM;
    kernel.heat_capacity_J_per_K = p->thermal_heat_capacity_J_per_K;
    kernel.conductance_fan_off_W_per_K = p->thermal_conductance_fan_off_W_per_K;
    kernel.conductance_fan_on_W_per_K = p->thermal_conductance_fan_on_W_per_K;
    kernel.fan_on_C = p->thermal_fan_on_C;
    kernel.ambient_C = th->ambient_C;
    temp = temp_max = th->temperature_start_C;
    columns = rt_pack_columns(p);
    p_limit_floor = plant_pack_discharge_power_floor_W(&columns, p->battery_connection_resistance_ohm,
                                                       p->battery_voltage_min_V, p->battery_discharge_current_max_A);
    r->thermal.enabled = 1;
    r->thermal.ambient_C = th->ambient_C;
    r->thermal.temperature_start_C = temp;
    r->thermal.heat_capacity_J_per_K = kernel.heat_capacity_J_per_K;
  } else {
    temp = p->battery_temperature_C;
  }
  kw_to_rpm = 1.0 / RT_RPM_TO_RAD_PER_S;
  driver.kp_per_mps = p->kp_per_mps;
  driver.ki_per_m = p->ki_per_m;
  driver.feed_forward = p->feed_forward == 1.0;

  rt_blend_params_of(p, braking, &bp);
  bp_checked = bp;
  if (cf_blend_check_params(&bp_checked) != CF_OK) return CF_ERR_BADPARAM;
  cf_blend_reset(&bs_reset);
  bs = bs_reset;

  r->braking = braking;
  r->dt_s = dt;
  r->steps = n;
  r->duration_s = (double)n * dt;
  r->soc_start = soc0;
  r->stops = n_stops;
  memset(&sums, 0, sizeof sums);
  road_k = plant_road_coeffs_of(p->mass_kg, p->gravity_mps2, p->rolling_resistance, p->air_density_kg_m3,
                                p->drag_coefficient, p->frontal_area_m2);

  rt_cursor_init(&cur, c);
  rt_seek(&cur, t0);
  v = rt_cur_speed(&cur);
  v_ref = v;
  soc = soc0;
  e_kin_start = 0.5 * m_eq * v * v;
  stop_i = rt_next_stop(stops, n_stops, 0, t0, dt, n, &stop_k);

  for (k = 0; k < n; ++k) {
    const double grade = rt_cur_grade(&cur);
    double v_ref_next, err, w, tau_drive = 0.0, regen_max_Nm = 0.0;
    plant_slope slope;
    plant_driver_out drv;
    cf_blend_input bin;
    cf_blend_output bout;
    plant_longitudinal ls;
    plant_battery_step bat;
    plant_ev_step q;
    plant_pack_state ps = {0.0, 0.0, 0.0, 0.0, 1.0, 0}; /* read only when thermal */
    double temp_next = temp;
    double w_mean, drive_tau, regen_tau, p_dis, p_reg;

    rt_seek(&cur, t0 + (double)(k + 1) * dt);
    v_ref_next = rt_cur_speed(&cur);

    /* Standing on the flat with the reference standing: the full step gives
     * no error, no pedal, no force, no power and I = 0, so every sum, V and
     * SOC stay as they are; only the driver's reset and the blending's clock
     * change (ev_sim.cpp takes the same short path). No stop begins here:
     * the reference moves at a stop's first step. */
    if (v == 0.0 && v_ref == 0.0 && v_ref_next == 0.0 && grade == 0.0 && k != stop_k && !thermal) {
      integral = 0.0;
      bin = rt_blend_in(0.0, 0.0, 0.0, dt);
      if (cf_blend_step_inline(&bp, &bs, &bin, &bout) != CF_OK) return CF_ERR_BADINPUT;
      continue;
    }
    slope = plant_slope_of(grade);
    err = v_ref - v;
    err_sq += err * err;
    err_max = rt_max(err_max, fabs(err));

    /* 1-2. feed-forward of the reference, driver */
    drv = plant_driver_step(&driver, integral, v_ref, v_ref_next, v,
                            plant_feed_forward_N(m_eq_over_dt, v_ref, v_ref_next, plant_road_load_at(&road_k, v_ref, slope)),
                            drive_full_N, g_brk, dt);
    integral = drv.integral_m;

    /* 3. motor torque, or the brakes through the ECU's blending */
    w = plant_motor_speed_rad_s(v, p->gear_ratio, p->wheel_radius_m);
    if (thermal) ps = plant_pack_state_at(&columns, temp, soc);
    if (drv.accelerator > 0.0) {
      tau_drive = rt_min(g_mtr * drv.accelerator, rt_curve_at_hint2(&p->motor_drive_torque_max_Nm, w, &hints.tmax_w));
      if (tau_drive * w + drive_loss_max > p_limit_floor) {
        const double p_lim = thermal ? rt_power_limit(p, ps.voc_V, ps.r_dis_ohm) : rt_discharge_power_limit(p, soc, &hints);
        const double pw = rt_drive_power(p, tau_drive, w, &hints);
        if (pw > p_lim) tau_drive *= p_lim / pw;
      }
    }
    if (drv.brake_pedal > 0.0) {
      /* The ECU's lookup: float table, float query, as flashed. */
      const float lim = m->regen_3d ? cf_table3_lookup(&m->regen3, (float)temp, (float)(soc * 100.0),
                                                       (float)(w * kw_to_rpm))
                                    : cf_table2_lookup(&m->regen, (float)(soc * 100.0), (float)(w * kw_to_rpm));
      regen_max_Nm = lim > 0.0f ? (double)lim : 0.0;
      bin = rt_blend_in(drv.brake_pedal, g_brk * drv.brake_pedal, regen_max_Nm, dt);
      if (cf_blend_step_inline(&bp, &bs, &bin, &bout) != CF_OK) return CF_ERR_BADINPUT;
    } else {
      /* The same input as above with pedal 0 (G_brk x 0 = 0, no lookup), as
       * constants: this inlined copy of the step folds its range checks away. */
      bin = rt_blend_in(0.0, 0.0, 0.0, dt);
      if (cf_blend_step_inline(&bp, &bs, &bin, &bout) != CF_OK) return CF_ERR_BADINPUT;
    }

    /* 4. dynamics */
    ls = plant_longitudinal_step(m_eq, inv_m_eq, v, plant_road_load_at(&road_k, v, slope), tau_drive * fpt_drive,
                                 bout.friction_force_N, bout.regen_force_N, dt);

    /* 5. motor power at the mean speed, battery, the ledger's sums */
    w_mean = plant_motor_speed_rad_s(ls.speed_mean_mps, p->gear_ratio, p->wheel_radius_m);
    drive_tau = tau_drive * ls.moving_fraction;
    regen_tau = bout.regen_torque_Nm * ls.moving_fraction;
    p_dis = rt_drive_power(p, drive_tau, w_mean, &hints);
    p_reg = regen_tau > 0.0 ? rt_gen_power(p, regen_tau, w_mean, &hints) : 0.0;
    if (thermal) {
      const double p_bus = p_dis - p_reg;
      plant_pack_thermal_step ts;
      bat = plant_battery_step_at(ps.voc_V, p_bus < 0.0 ? ps.r_chg_ohm : ps.r_dis_ohm, p->battery_connection_resistance_ohm,
                                  ps.coulombic_eff, ps.capacity_Ah, soc, p_bus, dt);
      if (bat.current_A < 0.0) chem_in_eta += ps.coulombic_eff * bat.p_chemical_W;
      ts = plant_pack_thermal_step_at(&kernel, temp, bat.loss_internal_W, dt);
      temp_next = ts.temperature_end_C;
      r->thermal.heat_out_J += ts.heat_out_J;
      if (ts.fan_on) r->thermal.fan_on_s += dt;
      if (ps.outside_data) r->thermal.outside_data_s += dt;
    } else {
      bat = rt_battery(p, soc, p_dis - p_reg, dt, &hints);
    }
    q = plant_ev_step_of(&ls, w_mean, drive_tau, regen_tau, p_dis, p_reg, &bat);
    plant_ev_sums_add(&sums, &q);

    /* a stop of the reference begins: its kinetic energy */
    if (k == stop_k) {
      stops[stop_i].e_kin_start_J = 0.5 * m_eq * v * v;
      stop_i = rt_next_stop(stops, n_stops, stop_i + 1, t0, dt, n, &stop_k);
    }

    v = ls.speed_end_mps;
    v_ref = v_ref_next;
    soc = bat.soc_end;
    if (thermal) {
      temp = temp_next;
      temp_max = rt_max(temp_max, temp);
    }
  }
  /* With the temperature moving, eta_c moved too: the charge-weighted mean. */
  r->ledger = plant_ev_ledger_of(&sums, dt, p->battery_connection_resistance_ohm,
                                 thermal && sums.chem_in_W != 0.0 ? chem_in_eta / sums.chem_in_W
                                                                  : p->battery_coulombic_eff);
  if (thermal) {
    r->thermal.temperature_end_C = temp;
    r->thermal.temperature_max_C = temp_max;
    r->thermal.heat_joule_J = sums.i2r_W * dt;
    r->thermal.heat_stored_J = kernel.heat_capacity_J_per_K * (temp - th->temperature_start_C);
  }
  r->ledger.e_kin_start_J = e_kin_start;
  r->ledger.e_kin_end_J = 0.5 * m_eq * v * v;
  r->distance_m = sums.distance_mps * dt;
  r->soc_end = soc;
  r->speed_error_rms_mps = sqrt(err_sq / (double)n);
  r->speed_error_max_mps = err_max;
  for (i = 0; i < n_stops; ++i) r->e_kin_stops_J += stops[i].e_kin_start_J;
  return CF_OK;
}

int rt_simulate(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt, double soc0, rt_stop *stops,
                size_t stops_cap, rt_result *r) {
  return rt_run(m, c, braking, dt, soc0, 0, NULL, stops, stops_cap, r);
}

int rt_simulate_thermal(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt, double soc0,
                        const rt_thermal_run *th, rt_stop *stops, size_t stops_cap, rt_result *r) {
  if (th == NULL) return rt_simulate(m, c, braking, dt, soc0, stops, stops_cap, r);
  return rt_run(m, c, braking, dt, soc0, 1, th, stops, stops_cap, r);
}
