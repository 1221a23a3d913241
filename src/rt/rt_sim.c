#include "rt_sim.h"

#include <math.h>
#include <string.h>

#include "cf_regen_blend_step.h"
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
  size_t tmax_w, drive_w, drive_t, gen_w, gen_t, soc_voc, soc_lim_voc, soc_lim_r;
} rt_hints;

/* models/powertrain.hpp */
static double rt_drive_power(const rt_plant *p, double tau, double w, rt_hints *h) {
  if (tau <= 0.0 || w <= 0.0) return 0.0;
  return tau * w / rt_map_at_hint2(&p->motor_drive_efficiency, w, tau, &h->drive_w, &h->drive_t);
}
static double rt_gen_power(const rt_plant *p, double tau, double w, rt_hints *h) {
  return tau * w * rt_map_at_hint2(&p->motor_gen_efficiency, w, tau, &h->gen_w, &h->gen_t);
}
static double rt_power_limit(const rt_plant *p, double voc, double r) {
  const double i_v = r > 0.0 ? (voc - p->battery_voltage_min_V) / r : p->battery_discharge_current_max_A;
  const double i = rt_max(0.0, rt_min(p->battery_discharge_current_max_A, i_v));
  const double r_tot = r + p->battery_connection_resistance_ohm;
  const double ii = r_tot > 0.0 ? rt_min(i, voc / (2.0 * r_tot)) : i;
  return voc * ii - ii * ii * r_tot;
}
static double rt_discharge_power_limit(const rt_plant *p, double soc, rt_hints *h) {
  return rt_power_limit(p, rt_curve_at_hint2(&p->battery_voc_V, soc, &h->soc_lim_voc),
                        rt_curve_at_hint2(&p->battery_r_dis_ohm, soc, &h->soc_lim_r));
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
  double t;
  /* The three battery curves share one SOC axis (rt_plant_problem checks it):
   * one locate serves both lookups, as in models/powertrain.hpp. */
  const size_t i_soc = rt_locate_near2(&p->battery_voc_V.x, soc, &t, &h->soc_voc);
  b.voc_V = rt_curve_value2(&p->battery_voc_V, i_soc, t);
  b.r_ohm = rt_curve_value2(r, i_soc, t);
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

/* ---- the ledger (ev/energy_ledger.hpp: EvLedgerSums) ----
 * Per-step power sums (every step has the same dt, so the ledger is the sums
 * times dt, formed once at the end); battery sums split by the sign of the
 * current, which the chemical, terminal and bus powers share. */

typedef struct {
  double distance_mps;
  double traction_W, roll_W, aero_W, grade_W, friction_W, regen_wheel_W;
  double shaft_drive_W, shaft_regen_W, dis_W, reg_W;
  double bus_out_W, bus_in_W, chem_out_W, chem_in_W, i2r_W, i2r_in_W, i2_A2, unmet_W;
  size_t flagged_steps;
} rt_sums;

static void rt_ledger_of_sums(const rt_sums *S, double dt, double r_conn, double eta_c, rt_ledger *L) {
  L->e_traction_J = S->traction_W * dt;
  L->e_roll_J = S->roll_W * dt;
  L->e_aero_J = S->aero_W * dt;
  L->e_grade_J = S->grade_W * dt;
  L->e_brake_friction_J = S->friction_W * dt;
  L->e_brake_regen_wheel_J = S->regen_wheel_W * dt;
  L->e_shaft_drive_J = S->shaft_drive_W * dt;
  L->e_shaft_regen_J = S->shaft_regen_W * dt;
  L->e_drivetrain_loss_J = (S->shaft_drive_W - S->traction_W + S->regen_wheel_W - S->shaft_regen_W) * dt;
  L->e_dis_J = S->dis_W * dt;
  L->e_reg_J = S->reg_W * dt;
  L->e_motor_loss_J = (S->dis_W - S->shaft_drive_W + S->shaft_regen_W - S->reg_W) * dt;
  L->e_bus_out_J = S->bus_out_W * dt;
  L->e_bus_in_J = -S->bus_in_W * dt;
  L->e_battery_out_J = (S->chem_out_W - (S->i2r_W - S->i2r_in_W)) * dt; /* V_b I = V_oc I - I^2 R_b */
  L->e_battery_in_J = -(S->chem_in_W - S->i2r_in_W) * dt;
  L->e_i2r_loss_J = S->i2r_W * dt;
  L->e_connection_loss_J = r_conn * S->i2_A2 * dt;
  L->e_chemical_J = (S->chem_out_W + S->chem_in_W) * dt;
  L->e_stored_change_J = -(S->chem_out_W + eta_c * S->chem_in_W) * dt;
  L->e_coulombic_loss_J = -(1.0 - eta_c) * S->chem_in_W * dt;
  L->e_unmet_J = S->unmet_W * dt;
  L->flagged_steps = S->flagged_steps;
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
static void rt_seek(rt_cursor *k, double t) {
  if (t < k->tn) k->f = (t - k->tj) * k->inv;
  else rt_seek_segment(k, t);
}
static double rt_cur_speed(const rt_cursor *k) { return (1.0 - k->f) * k->vj + k->f * k->vn; }
static double rt_cur_grade(const rt_cursor *k) { return k->flat ? 0.0 : (1.0 - k->f) * k->gj + k->f * k->gn; }

double rt_top_speed_mps(const rt_plant *p) {
  const rt_axis *w = &p->motor_drive_torque_max_Nm.x;
  return w->x[w->n - 1] * p->wheel_radius_m / p->gear_ratio;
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

/* ---- the run ---- */

int rt_simulate(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt, double soc0, rt_stop *stops,
                size_t stops_cap, rt_result *r) {
  /* The step reads the plant and the blending's parameters and state from
   * locals whose address no outside function sees: the compiler can keep
   * them in registers across the stores to stops[] and the table lookup. */
  const rt_plant plant = m->plant;
  const rt_plant *p = &plant;
  cf_blend_params bp, bp_checked;
  cf_blend_state bs, bs_reset;
  rt_cursor cur;
  rt_hints hints;
  rt_road_coeffs road_k;
  rt_sums sums; /* accumulated here (no aliasing with *m), the ledger formed at the end */
  double t0, span, m_eq, inv_m_eq, m_eq_over_dt, fpt_drive, g_mtr, drive_full_N, g_brk, eta_drive_min,
      p_limit_floor, v, v_ref, soc, integral = 0.0, err_sq = 0.0, err_max = 0.0, kw_to_rpm, e_kin_start;
  size_t n, k, i, n_stops, stop_i, stop_k;

  memset(r, 0, sizeof *r);
  memset(&hints, 0, sizeof hints);
  if (rt_plant_problem(&m->plant) != NULL) return CF_ERR_BADPARAM;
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
  road_k = rt_road_coeffs_of(p);

  rt_cursor_init(&cur, c);
  rt_seek(&cur, t0);
  v = rt_cur_speed(&cur);
  v_ref = v;
  soc = soc0;
  e_kin_start = 0.5 * m_eq * v * v;
  stop_i = rt_next_stop(stops, n_stops, 0, t0, dt, n, &stop_k);

  for (k = 0; k < n; ++k) {
    const double grade = rt_cur_grade(&cur);
    double cos_g, sin_g, v_ref_next, err, f_ff, w, tau_drive = 0.0, regen_max_Nm = 0.0;
    rt_road rl_ref;
    rt_driver_out drv;
    cf_blend_input bin;
    cf_blend_output bout;
    rt_long_step ls;
    rt_battery_step bat;
    double vm, w_mean, drive_tau, regen_tau, p_dis, p_reg, i2, i2r;

    rt_seek(&cur, t0 + (double)(k + 1) * dt);
    v_ref_next = rt_cur_speed(&cur);

    /* Standing on the flat with the reference standing: the full step gives
     * no error, no pedal, no force, no power and I = 0, so every sum, V and
     * SOC stay as they are; only the driver's reset and the blending's clock
     * change (ev_sim.cpp takes the same short path). No stop begins here:
     * the reference moves at a stop's first step. */
    if (v == 0.0 && v_ref == 0.0 && v_ref_next == 0.0 && grade == 0.0 && k != stop_k) {
      integral = 0.0;
      bin = rt_blend_in(0.0, 0.0, 0.0, dt);
      if (cf_blend_step_inline(&bp, &bs, &bin, &bout) != CF_OK) return CF_ERR_BADINPUT;
      continue;
    }
    cos_g = grade == 0.0 ? 1.0 : cos(grade);
    sin_g = grade == 0.0 ? 0.0 : sin(grade);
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
      tau_drive = rt_min(g_mtr * drv.accelerator, rt_curve_at_hint2(&p->motor_drive_torque_max_Nm, w, &hints.tmax_w));
      if (tau_drive * w / eta_drive_min > p_limit_floor) {
        const double p_lim = rt_discharge_power_limit(p, soc, &hints);
        const double pw = rt_drive_power(p, tau_drive, w, &hints);
        if (pw > p_lim) tau_drive *= p_lim / pw;
      }
    }
    if (drv.brake_pedal > 0.0) {
      /* The ECU's lookup: float table, float query, as flashed. */
      const float lim = cf_table2_lookup(&m->regen, (float)(soc * 100.0), (float)(w * kw_to_rpm));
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
    ls = rt_longitudinal_step(m_eq, inv_m_eq, v, tau_drive * fpt_drive, bout.friction_force_N, bout.regen_force_N,
                              rt_road_load(&road_k, v, cos_g, sin_g), dt);

    /* 5. motor power at the mean speed, battery */
    vm = ls.speed_mean_mps;
    w_mean = vm * p->gear_ratio / p->wheel_radius_m;
    drive_tau = tau_drive * ls.moving_fraction;
    regen_tau = bout.regen_torque_Nm * ls.moving_fraction;
    p_dis = rt_drive_power(p, drive_tau, w_mean, &hints);
    p_reg = regen_tau > 0.0 ? rt_gen_power(p, regen_tau, w_mean, &hints) : 0.0;
    bat = rt_battery(p, soc, p_dis - p_reg, dt, &hints);

    /* the ledger's sums (EvLedgerSums::add) */
    sums.distance_mps += vm;
    sums.traction_W += ls.drive_N * vm;
    sums.roll_W += ls.road.roll_N * vm;
    sums.aero_W += ls.road.aero_N * vm;
    sums.grade_W += ls.road.grade_N * vm;
    sums.friction_W += ls.friction_N * vm;
    sums.regen_wheel_W += ls.regen_N * vm;
    sums.shaft_drive_W += drive_tau * w_mean;
    sums.shaft_regen_W += regen_tau * w_mean;
    sums.dis_W += p_dis;
    sums.reg_W += p_reg;
    i2 = bat.current_A * bat.current_A;
    i2r = i2 * bat.r_ohm;
    sums.i2_A2 += i2;
    sums.i2r_W += i2r;
    if (bat.current_A >= 0.0) {
      sums.bus_out_W += bat.p_bus_W;
      sums.chem_out_W += bat.p_chemical_W;
    } else {
      sums.bus_in_W += bat.p_bus_W;
      sums.chem_in_W += bat.p_chemical_W;
      sums.i2r_in_W += i2r;
    }
    if (bat.power_limited) {
      sums.unmet_W += (p_dis - p_reg) - bat.p_bus_W;
      ++sums.flagged_steps;
    }

    /* a stop of the reference begins: its kinetic energy */
    if (k == stop_k) {
      stops[stop_i].e_kin_start_J = 0.5 * m_eq * v * v;
      stop_i = rt_next_stop(stops, n_stops, stop_i + 1, t0, dt, n, &stop_k);
    }

    v = ls.speed_end_mps;
    v_ref = v_ref_next;
    soc = bat.soc_end;
  }
  rt_ledger_of_sums(&sums, dt, p->battery_connection_resistance_ohm, p->battery_coulombic_eff, &r->ledger);
  r->ledger.e_kin_start_J = e_kin_start;
  r->ledger.e_kin_end_J = 0.5 * m_eq * v * v;
  r->distance_m = sums.distance_mps * dt;
  r->soc_end = soc;
  r->speed_error_rms_mps = sqrt(err_sq / (double)n);
  r->speed_error_max_mps = err_max;
  for (i = 0; i < n_stops; ++i) r->e_kin_stops_J += stops[i].e_kin_start_J;
  return CF_OK;
}
