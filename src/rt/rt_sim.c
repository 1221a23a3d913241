#include "rt_sim.h"

#include <math.h>
#include <string.h>

#include "rt_interp.h"

/* ---- plant models (the C++ models' formulas, see the named headers) ---- */

static double rt_min(double a, double b) { return a < b ? a : b; }
static double rt_max(double a, double b) { return a > b ? a : b; }

/* Run constants, derived once from the plant with the C++ models' operation
 * order (so the products are the same doubles the models form per step). */
typedef struct {
  double roll_N;      /* (C_rr m) g: rolling force on the flat */
  double aero_per_v2; /* ((1/2 rho) C_d) A: aero force / V^2 */
  double weight_N;    /* m g */
} rt_road_coeffs;

static rt_road_coeffs rt_road_coeffs_of(const rt_plant *p) {
  rt_road_coeffs k;
  k.roll_N = p->rolling_resistance * p->mass_kg * p->gravity_mps2;
  k.aero_per_v2 = 0.5 * p->air_density_kg_m3 * p->drag_coefficient * p->frontal_area_m2;
  k.weight_N = p->mass_kg * p->gravity_mps2;
  return k;
}

/* models/longitudinal.hpp; cos_g, sin_g of the step's grade angle (1, 0 on
 * the flat without calling libm). */
typedef struct {
  double roll_N, aero_N, grade_N;
} rt_road;

static rt_road rt_road_load(const rt_road_coeffs *k, double v, double cos_g, double sin_g) {
  rt_road r;
  r.roll_N = v > 0.0 ? k->roll_N * cos_g : 0.0;
  r.aero_N = k->aero_per_v2 * v * v;
  r.grade_N = k->weight_N * sin_g;
  return r;
}

typedef struct {
  double speed_end_mps, speed_mean_mps, distance_m, moving_fraction;
  double drive_N, friction_N, regen_N;
  rt_road road;
} rt_long_step;

static rt_long_step rt_longitudinal_step(double m_eq, double inv_m_eq, double v, double drive_N, double friction_N,
                                         double regen_N, rt_road road, double dt) {
  rt_long_step st;
  double net, v_end;
  st.road = road;
  st.drive_N = drive_N;
  st.friction_N = friction_N;
  st.regen_N = regen_N;
  st.moving_fraction = 1.0;
  net = drive_N - friction_N - regen_N - st.road.roll_N - st.road.aero_N - st.road.grade_N;
  v_end = v + dt * net * inv_m_eq;
  if (v_end < 0.0) { /* the car stops inside the step, at fraction s of it */
    const double prop = drive_N + (st.road.grade_N < 0.0 ? -st.road.grade_N : 0.0);
    const double res =
        friction_N + regen_N + st.road.roll_N + st.road.aero_N + (st.road.grade_N > 0.0 ? st.road.grade_N : 0.0);
    const double s = m_eq * v / (dt * (res - prop));
    st.moving_fraction = s;
    st.drive_N *= s;
    st.friction_N *= s;
    st.regen_N *= s;
    st.road.roll_N *= s;
    st.road.aero_N *= s;
    st.road.grade_N *= s;
    v_end = 0.0;
  }
  st.speed_end_mps = v_end;
  st.speed_mean_mps = 0.5 * (v + v_end);
  st.distance_m = st.speed_mean_mps * dt;
  return st;
}

/* models/driver.hpp: PI + feed-forward with conditional-integration anti-windup. */
typedef struct {
  double accelerator, brake_pedal, integral_m;
} rt_driver_out;

static rt_driver_out rt_driver_step(const rt_plant *p, double integral_m, double v_ref, double v_ref_next, double v,
                                    double ff_N, double drive_full_N, double brake_full_N, double dt) {
  rt_driver_out o;
  const double err = v_ref - v;
  double ff = 0.0, integral, u;
  int standing;
  if (p->feed_forward) ff = ff_N >= 0.0 ? ff_N * (1.0 / drive_full_N) : ff_N * (1.0 / brake_full_N);
  standing = v_ref == 0.0 && v_ref_next == 0.0;
  integral = standing ? 0.0 : integral_m + err * dt;
  u = p->kp_per_mps * err + p->ki_per_m * integral + ff;
  if ((u > 1.0 && err > 0.0) || (u < -1.0 && err < 0.0)) {
    integral = standing ? 0.0 : integral_m;
    u = p->kp_per_mps * err + p->ki_per_m * integral + ff;
  }
  if (standing && u > 0.0) u = 0.0;
  u = u > 1.0 ? 1.0 : (u < -1.0 ? -1.0 : u);
  o.accelerator = u > 0.0 ? u : 0.0;
  o.brake_pedal = u < 0.0 ? -u : 0.0;
  o.integral_m = integral;
  return o;
}

/* Interval hints of the plant's lookups (values as without them). */
typedef struct {
  size_t tmax_w, drive_w, drive_t, gen_w, gen_t, soc_voc, soc_r, soc_lim_voc, soc_lim_r;
} rt_hints;

/* models/powertrain.hpp */
static double rt_drive_power(const rt_plant *p, double tau, double w, rt_hints *h) {
  if (tau <= 0.0 || w <= 0.0) return 0.0;
  return tau * w / rt_map_at_hint(&p->motor_drive_efficiency, w, tau, &h->drive_w, &h->drive_t);
}
static double rt_gen_power(const rt_plant *p, double tau, double w, rt_hints *h) {
  return tau * w * rt_map_at_hint(&p->motor_gen_efficiency, w, tau, &h->gen_w, &h->gen_t);
}
static double rt_power_limit(const rt_plant *p, double voc, double r) {
  const double i_v = r > 0.0 ? (voc - p->battery_voltage_min_V) / r : p->battery_discharge_current_max_A;
  const double i = rt_max(0.0, rt_min(p->battery_discharge_current_max_A, i_v));
  const double r_tot = r + p->battery_connection_resistance_ohm;
  const double ii = r_tot > 0.0 ? rt_min(i, voc / (2.0 * r_tot)) : i;
  return voc * ii - ii * ii * r_tot;
}
static double rt_discharge_power_limit(const rt_plant *p, double soc, rt_hints *h) {
  return rt_power_limit(p, rt_curve_at_hint(&p->battery_voc_V, soc, &h->soc_lim_voc),
                        rt_curve_at_hint(&p->battery_r_dis_ohm, soc, &h->soc_lim_r));
}
static double rt_discharge_power_floor(const rt_plant *p) {
  size_t i;
  double voc_min = p->battery_voc_V.v[0], r_max = p->battery_r_dis_ohm.v[0];
  for (i = 1; i < p->battery_voc_V.x.n; ++i) voc_min = rt_min(voc_min, p->battery_voc_V.v[i]);
  for (i = 1; i < p->battery_r_dis_ohm.x.n; ++i) r_max = rt_max(r_max, p->battery_r_dis_ohm.v[i]);
  return rt_power_limit(p, voc_min, r_max);
}

typedef struct {
  double current_A, voc_V, r_ohm, terminal_V, p_bus_W, p_terminal_W, p_chemical_W;
  double loss_internal_W, loss_connection_W, p_stored_W, soc_end;
  int power_limited;
} rt_battery_step;

/* models/battery.hpp rint_solve + models/powertrain.hpp battery_step. */
static rt_battery_step rt_battery(const rt_plant *p, double soc, double p_bus, double dt, rt_hints *h) {
  rt_battery_step b;
  double disc, r_tot, i, delivered, eta;
  const rt_curve *r = p_bus < 0.0 ? &p->battery_r_chg_ohm : &p->battery_r_dis_ohm;
  b.voc_V = rt_curve_at_hint(&p->battery_voc_V, soc, &h->soc_voc);
  b.r_ohm = rt_curve_at_hint(r, soc, &h->soc_r);
  r_tot = b.r_ohm + p->battery_connection_resistance_ohm;
  disc = b.voc_V * b.voc_V - 4.0 * r_tot * p_bus;
  if (disc < 0.0) { /* beyond P_max: deliver P_max, flagged */
    i = b.voc_V / (2.0 * r_tot);
    delivered = b.voc_V * b.voc_V / (4.0 * r_tot);
    b.power_limited = 1;
  } else {
    i = 2.0 * p_bus / (b.voc_V + sqrt(disc));
    delivered = p_bus;
    b.power_limited = 0;
  }
  b.current_A = i;
  b.p_bus_W = delivered;
  b.terminal_V = b.voc_V - i * b.r_ohm;
  b.p_terminal_W = b.terminal_V * i;
  b.p_chemical_W = b.voc_V * i;
  b.loss_internal_W = i * i * b.r_ohm;
  b.loss_connection_W = i * i * p->battery_connection_resistance_ohm;
  eta = i < 0.0 ? p->battery_coulombic_eff : 1.0;
  b.p_stored_W = -b.p_chemical_W * eta;
  b.soc_end = soc - i * eta * (dt / (3600.0 * p->battery_capacity_Ah));
  return b;
}

/* ---- the ledger (ev/energy_ledger.hpp) ---- */

typedef struct {
  double dt_s, speed_mean_mps, drive_N, friction_N, regen_N, roll_N, aero_N, grade_N;
  double motor_speed_mean_rad_s, drive_torque_Nm, regen_torque_Nm, p_dis_W, p_reg_W;
  rt_battery_step battery;
} rt_step_q;

static void rt_ledger_add(rt_ledger *L, const rt_step_q *q) {
  const double dx = q->speed_mean_mps * q->dt_s;
  const double regen_wheel = q->regen_N * dx;
  const double shaft_drive = q->drive_torque_Nm * q->motor_speed_mean_rad_s * q->dt_s;
  const double shaft_regen = q->regen_torque_Nm * q->motor_speed_mean_rad_s * q->dt_s;
  const rt_battery_step *b = &q->battery;
  const double demand = q->p_dis_W - q->p_reg_W;
  L->e_traction_J += q->drive_N * dx;
  L->e_roll_J += q->roll_N * dx;
  L->e_aero_J += q->aero_N * dx;
  L->e_grade_J += q->grade_N * dx;
  L->e_brake_friction_J += q->friction_N * dx;
  L->e_brake_regen_wheel_J += regen_wheel;
  L->e_shaft_drive_J += shaft_drive;
  L->e_shaft_regen_J += shaft_regen;
  L->e_drivetrain_loss_J += (shaft_drive - q->drive_N * dx) + (regen_wheel - shaft_regen);
  L->e_dis_J += q->p_dis_W * q->dt_s;
  L->e_reg_J += q->p_reg_W * q->dt_s;
  L->e_motor_loss_J += (q->p_dis_W * q->dt_s - shaft_drive) + (shaft_regen - q->p_reg_W * q->dt_s);
  if (b->p_bus_W >= 0.0) L->e_bus_out_J += b->p_bus_W * q->dt_s;
  else L->e_bus_in_J -= b->p_bus_W * q->dt_s;
  if (b->p_terminal_W >= 0.0) L->e_battery_out_J += b->p_terminal_W * q->dt_s;
  else L->e_battery_in_J -= b->p_terminal_W * q->dt_s;
  L->e_i2r_loss_J += b->loss_internal_W * q->dt_s;
  L->e_connection_loss_J += b->loss_connection_W * q->dt_s;
  L->e_chemical_J += b->p_chemical_W * q->dt_s;
  L->e_stored_change_J += b->p_stored_W * q->dt_s;
  if (b->p_chemical_W < 0.0) L->e_coulombic_loss_J += (-b->p_chemical_W - b->p_stored_W) * q->dt_s;
  if (b->power_limited) {
    L->e_unmet_J += (demand - b->p_bus_W) * q->dt_s;
    ++L->flagged_steps;
  }
}

double rt_err_pct(const rt_ledger *l) { return l->e_dis_J > 0.0 ? 100.0 * l->e_reg_J / l->e_dis_J : 0.0; }

static double rt_balance(double lhs, const double *terms, size_t n) {
  double rhs = 0.0, largest = fabs(lhs);
  size_t i;
  for (i = 0; i < n; ++i) {
    rhs += terms[i];
    largest = rt_max(largest, fabs(terms[i]));
  }
  return largest > 0.0 ? fabs(lhs - rhs) / largest : 0.0;
}

double rt_wheel_balance_rel_error(const rt_ledger *l) {
  const double t[6] = {l->e_kin_end_J - l->e_kin_start_J, l->e_roll_J, l->e_aero_J, l->e_grade_J,
                       l->e_brake_friction_J, l->e_brake_regen_wheel_J};
  return rt_balance(l->e_traction_J, t, 6);
}

double rt_powertrain_balance_rel_error(const rt_ledger *l) {
  const double t[9] = {l->e_kin_end_J - l->e_kin_start_J, l->e_roll_J, l->e_aero_J, l->e_grade_J,
                       l->e_brake_friction_J, l->e_drivetrain_loss_J, l->e_motor_loss_J, l->e_i2r_loss_J,
                       l->e_connection_loss_J};
  return rt_balance(l->e_chemical_J + l->e_unmet_J, t, 9);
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
 * (ev_sim.cpp's CycleCursor). */
typedef struct {
  const rt_cycle *c;
  size_t j;
  double f, inv;
} rt_cursor;

static void rt_seek(rt_cursor *k, double t) {
  const rt_cycle *c = k->c;
  int moved = k->inv == 0.0;
  double t0, t1;
  while (k->j + 2 < c->n && c->time_s[k->j + 1] <= t) {
    ++k->j;
    moved = 1;
  }
  t0 = c->time_s[k->j];
  t1 = c->time_s[k->j + 1];
  if (moved) k->inv = 1.0 / (t1 - t0);
  k->f = t <= t0 ? 0.0 : (t >= t1 ? 1.0 : (t - t0) * k->inv);
}
static double rt_cur_speed(const rt_cursor *k) {
  return (1.0 - k->f) * k->c->speed_mps[k->j] + k->f * k->c->speed_mps[k->j + 1];
}
static double rt_cur_grade(const rt_cursor *k) {
  return (1.0 - k->f) * k->c->grade_rad[k->j] + k->f * k->c->grade_rad[k->j + 1];
}

double rt_top_speed_mps(const rt_plant *p) {
  const rt_axis *w = &p->motor_drive_torque_max_Nm.x;
  return w->x[w->n - 1] * p->wheel_radius_m / p->gear_ratio;
}

/* ---- the run ---- */

int rt_simulate(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt, double soc0, rt_stop *stops,
                size_t stops_cap, rt_result *r) {
  const rt_plant *p = &m->plant;
  cf_blend_params bp;
  cf_blend_state bs;
  rt_cursor cur;
  rt_hints hints;
  rt_road_coeffs road_k;
  rt_ledger led; /* accumulated here (no aliasing with *m), copied to r at the end */
  rt_ledger *L = &led;
  double t0, span, m_eq, inv_m_eq, m_eq_over_dt, fpt_drive, g_mtr, drive_full_N, g_brk, eta_drive_min,
      p_limit_floor, v, v_ref, soc, integral = 0.0, err_sq = 0.0, err_max = 0.0, snap, kw_to_rpm;
  size_t n, k, i, n_stops, stop_i = 0;
  int in_stop = 0;

  memset(r, 0, sizeof *r);
  memset(&hints, 0, sizeof hints);
  if (rt_plant_problem(p) != NULL) return CF_ERR_BADPARAM;
  if (cf_table2_check(&m->regen) != CF_OK) return CF_ERR_UNBOUND;
  if (c == NULL || c->n < 2) return CF_ERR_BADPARAM;
  if (!(dt > 0.0) || !(dt <= 1e300) || !(soc0 >= 0.0 && soc0 <= 1.0)) return CF_ERR_BADPARAM;
  t0 = c->time_s[0];
  span = c->time_s[c->n - 1] - t0;
  if (!(dt <= span)) return CF_ERR_BADPARAM;
  if (span / dt > 1e8) return CF_ERR_BADPARAM;
  n = (size_t)floor(span / dt + 1e-9);
  n_stops = rt_find_stops(c, stops, stops_cap);
  if (n_stops > stops_cap) return CF_ERR_BADPARAM;

  m_eq = p->mass_kg + 4.0 * p->wheel_mass_kg;
  inv_m_eq = 1.0 / m_eq;
  m_eq_over_dt = m_eq / dt;
  fpt_drive = p->gear_ratio * p->drivetrain_efficiency / p->wheel_radius_m;
  g_mtr = p->motor_drive_torque_max_Nm.v[0];
  for (i = 1; i < p->motor_drive_torque_max_Nm.x.n; ++i) g_mtr = rt_max(g_mtr, p->motor_drive_torque_max_Nm.v[i]);
  drive_full_N = g_mtr * fpt_drive;
  g_brk = p->brake_pedal_gain_N;
  {
    const rt_map *e = &p->motor_drive_efficiency;
    eta_drive_min = e->z[0];
    for (i = 1; i < e->x.n * e->y.n; ++i) eta_drive_min = rt_min(eta_drive_min, e->z[i]);
  }
  p_limit_floor = rt_discharge_power_floor(p);
  kw_to_rpm = 1.0 / RT_RPM_TO_RAD_PER_S;

  memset(&bp, 0, sizeof bp);
  bp.strategy = braking;
  bp.curve_n = p->brake_n;
  for (i = 0; i < p->brake_n && i < CF_BLEND_CURVE_MAX; ++i) {
    bp.curve_pedal[i] = p->brake_pedal[i];
    bp.curve_force_N[i] = p->brake_force_N[i];
  }
  bp.friction_capacity_N = p->brake_capacity_N;
  bp.sample_time_s = p->blend_sample_time_s;
  bp.torque_rate_limit_Nm = p->blend_torque_rate_limit_Nm;
  bp.force_per_torque = cf_regen_force_per_torque(p->gear_ratio, p->wheel_radius_m, p->drivetrain_efficiency);
  if (cf_blend_check_params(&bp) != CF_OK) return CF_ERR_BADPARAM;
  cf_blend_reset(&bs);

  r->braking = braking;
  r->dt_s = dt;
  r->steps = n;
  r->duration_s = (double)n * dt;
  r->soc_start = soc0;
  r->stops = n_stops;
  memset(&led, 0, sizeof led);
  road_k = rt_road_coeffs_of(p);

  cur.c = c;
  cur.j = 0;
  cur.f = 0.0;
  cur.inv = 0.0;
  rt_seek(&cur, t0);
  v = rt_cur_speed(&cur);
  v_ref = v;
  soc = soc0;
  L->e_kin_start_J = 0.5 * m_eq * v * v;
  snap = 1e-9 * dt;

  for (k = 0; k < n; ++k) {
    const double t = t0 + (double)k * dt;
    const double grade = rt_cur_grade(&cur);
    const double cos_g = grade == 0.0 ? 1.0 : cos(grade), sin_g = grade == 0.0 ? 0.0 : sin(grade);
    double v_ref_next, err, f_ff, w, tau_drive = 0.0;
    rt_road rl_ref;
    rt_driver_out drv;
    cf_blend_input bin;
    cf_blend_output bout;
    rt_long_step ls;
    rt_step_q q;

    rt_seek(&cur, t0 + (double)(k + 1) * dt);
    v_ref_next = rt_cur_speed(&cur);
    err = v_ref - v;
    err_sq += err * err;
    err_max = rt_max(err_max, fabs(err));

    /* 1-2. feed-forward of the reference, driver */
    rl_ref = rt_road_load(&road_k, v_ref, cos_g, sin_g);
    f_ff = m_eq_over_dt * (v_ref_next - v_ref) + rl_ref.roll_N + rl_ref.aero_N + rl_ref.grade_N;
    drv = rt_driver_step(p, integral, v_ref, v_ref_next, v, f_ff, drive_full_N, g_brk, dt);
    integral = drv.integral_m;

    /* 3. motor torque, or the brakes through the ECU's blending */
    w = v * p->gear_ratio / p->wheel_radius_m;
    if (drv.accelerator > 0.0) {
      tau_drive = rt_min(g_mtr * drv.accelerator, rt_curve_at_hint(&p->motor_drive_torque_max_Nm, w, &hints.tmax_w));
      if (tau_drive * w / eta_drive_min > p_limit_floor) {
        const double p_lim = rt_discharge_power_limit(p, soc, &hints);
        const double pw = rt_drive_power(p, tau_drive, w, &hints);
        if (pw > p_lim) tau_drive *= p_lim / pw;
      }
    }
    bin.pedal = drv.brake_pedal;
    bin.brake_force_cmd_N = g_brk * drv.brake_pedal;
    bin.regen_torque_max_Nm = 0.0;
    bin.dt_s = dt;
    if (drv.brake_pedal > 0.0) {
      /* The ECU's lookup: float table, float query, as flashed. */
      const float lim = cf_table2_lookup(&m->regen, (float)(soc * 100.0), (float)(w * kw_to_rpm));
      bin.regen_torque_max_Nm = lim > 0.0f ? (double)lim : 0.0;
    }
    if (cf_blend_step(&bp, &bs, &bin, &bout) != CF_OK) return CF_ERR_BADINPUT;

    /* 4. dynamics */
    ls = rt_longitudinal_step(m_eq, inv_m_eq, v, tau_drive * fpt_drive, bout.friction_force_N, bout.regen_force_N,
                              rt_road_load(&road_k, v, cos_g, sin_g), dt);

    /* 5. motor power at the mean speed, battery */
    q.dt_s = dt;
    q.speed_mean_mps = ls.speed_mean_mps;
    q.drive_N = ls.drive_N;
    q.friction_N = ls.friction_N;
    q.regen_N = ls.regen_N;
    q.roll_N = ls.road.roll_N;
    q.aero_N = ls.road.aero_N;
    q.grade_N = ls.road.grade_N;
    q.motor_speed_mean_rad_s = ls.speed_mean_mps * p->gear_ratio / p->wheel_radius_m;
    q.drive_torque_Nm = tau_drive * ls.moving_fraction;
    q.regen_torque_Nm = bout.regen_torque_Nm * ls.moving_fraction;
    q.p_dis_W = rt_drive_power(p, q.drive_torque_Nm, q.motor_speed_mean_rad_s, &hints);
    q.p_reg_W = q.regen_torque_Nm > 0.0 ? rt_gen_power(p, q.regen_torque_Nm, q.motor_speed_mean_rad_s, &hints) : 0.0;
    q.battery = rt_battery(p, soc, q.p_dis_W - q.p_reg_W, dt, &hints);
    rt_ledger_add(L, &q);
    r->distance_m += ls.distance_m;

    /* stops of the reference: [t_start, t_end) */
    while (stop_i < n_stops && t >= stops[stop_i].t_end_s - snap) {
      ++stop_i;
      in_stop = 0;
    }
    if (stop_i < n_stops && t >= stops[stop_i].t_start_s - snap && !in_stop) {
      in_stop = 1;
      stops[stop_i].e_kin_start_J = 0.5 * m_eq * v * v;
    }

    v = ls.speed_end_mps;
    v_ref = v_ref_next;
    soc = q.battery.soc_end;
  }
  L->e_kin_end_J = 0.5 * m_eq * v * v;
  r->ledger = led;
  r->soc_end = soc;
  r->speed_error_rms_mps = sqrt(err_sq / (double)n);
  r->speed_error_max_mps = err_max;
  for (i = 0; i < n_stops; ++i) r->e_kin_stops_J += stops[i].e_kin_start_J;
  return CF_OK;
}
