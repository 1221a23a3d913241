/* calforge plant kernels: the EV forward simulation (SPEC A.2-A.7), the one
 * loop of both simulators: calforge's `ev simulate` (src/ev/ev_sim.cpp, the
 * regen limit a double-precision table of the C++ models) and calforge-rt
 * (src/rt/rt_sim.c, the limit the ECU's float table). The caller gives the
 * plant (plant_ev.h), the cycle, the blending's parameters and the regen
 * limit as a function; the loop runs the plant kernels (plant_road.h,
 * plant_driver.h, plant_motor.h, plant_battery.h, plant_battery_thermal.h,
 * plant_ev_ledger.h) and the ECU's blending step (cf_regen_blend_step.h).
 *
 * One step k, from t_k to t_k + dt (forces at the start, works at the mean
 * speed):
 *   1. reference V_ref(t_k), V_ref(t_k + dt), linear in the cycle's samples;
 *      feed-forward force m_eq dV_ref/dt + road load at V_ref
 *   2. driver -> accelerator / brake pedal
 *   3. accelerator: tau = min(G_mtr alpha, tau_max(w_k), battery discharge
 *      limit); brake pedal: F_cmd = G_brk alpha, the regen limit at (SOC_k,
 *      w_k, T_k), cf_blend_step -> regen torque and friction force
 *   4. longitudinal step -> V_{k+1} (stopping inside the step if need be)
 *   5. motor electrical power at the mean motor speed; battery step at
 *      P_e = P_dis - P_reg -> SOC_{k+1}; with the thermal model the pack's
 *      data at T_k and the thermal step -> T_{k+1}
 * Every step's quantities go into the ledger, which therefore closes.
 *
 * Plain C99 (static inline, also valid C++), no heap: the caller passes the
 * cycle's stops (plant_ev_find_stops). Units SI: m/s, rad/s, N, N*m, W, J,
 * SOC as a fraction, temperatures in C.
 */
#ifndef PLANT_EV_SIM_H
#define PLANT_EV_SIM_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "cf_regen_blend_step.h"
#include "cf_status.h"
#include "plant_battery.h"
#include "plant_battery_thermal.h"
#include "plant_cycle.h"
#include "plant_driver.h"
#include "plant_ev.h"
#include "plant_ev_ledger.h"
#include "plant_inline.h"
#include "plant_interp.h"
#include "plant_motor.h"
#include "plant_road.h"

/* The most steps a run may take (a step's sums stay exact far beyond). */
#define PLANT_EV_SIM_MAX_STEPS 100000000.0

/* ---- the cycle's stops ---- */

/* One stop of the reference: its final strictly decreasing run of samples
 * down to standstill, [t_start, t_end], and what the car did over it. */
typedef struct {
  double t_start_s, t_end_s;
  double speed_start_mps; /* actual speed at t_start */
  double e_kin_start_J;   /* 1/2 m_eq V^2 at t_start (the thesis's "total kinetic energy") */
  double e_roll_J, e_aero_J, e_brake_friction_J, e_brake_regen_wheel_J; /* over the stop */
  double e_reg_J;                                                       /* electrical, over the stop */
} plant_ev_stop;

/* The stops of a cycle, written to buf (at most cap; NULL to count them).
 * Returns how many there are (may exceed cap: then only cap are written). */
static inline size_t plant_ev_find_stops(const plant_cycle *c, plant_ev_stop *buf, size_t cap) {
  size_t i, count = 0;
  for (i = 1; i < c->n; ++i) {
    size_t j;
    if (!(c->speed_mps[i] == 0.0 && c->speed_mps[i - 1] > 0.0)) continue;
    j = i - 1;
    while (j > 0 && c->speed_mps[j - 1] > c->speed_mps[j]) --j;
    if (buf != NULL && count < cap) {
      memset(&buf[count], 0, sizeof buf[count]);
      buf[count].t_start_s = c->time_s[j];
      buf[count].t_end_s = c->time_s[i];
    }
    ++count;
  }
  return count;
}

/* The first step k (of n) whose start t0 + k dt is at or after t - snap:
 * where a stop boundary at t takes effect. */
static inline size_t plant_first_step_from(double t, double t0, double dt, double snap, size_t n) {
  const double guess = ceil((t - snap - t0) / dt);
  size_t k = guess <= 0.0 ? 0 : (guess >= (double)n ? n : (size_t)guess);
  while (k > 0 && t0 + (double)(k - 1) * dt >= t - snap) --k; /* the guess rounds either way: settle */
  while (k < n && !(t0 + (double)k * dt >= t - snap)) ++k;
  return k;
}

/* From stop i on, the first stop that some step falls in (its begin step
 * before its end step): its index (n_stops if none), its begin and end steps. */
static inline size_t plant_ev_next_stop(const plant_ev_stop *stops, size_t n_stops, size_t i, double t0, double dt,
                                        size_t n, size_t *k_begin, size_t *k_end) {
  const double snap = 1e-9 * dt;
  for (; i < n_stops; ++i) {
    const size_t k0 = plant_first_step_from(stops[i].t_start_s, t0, dt, snap, n);
    const size_t k1 = plant_first_step_from(stops[i].t_end_s, t0, dt, snap, n);
    if (k0 < k1) {
      *k_begin = k0;
      *k_end = k1;
      return i;
    }
  }
  *k_begin = *k_end = n;
  return n_stops;
}

/* A stop's energies: the run's sums over its steps (at its end minus at its
 * start), times dt. */
static inline void plant_ev_close_stop(plant_ev_stop *s, const plant_ev_sums *at_start, const plant_ev_sums *now,
                                       double dt) {
  s->e_roll_J = (now->roll_W - at_start->roll_W) * dt;
  s->e_aero_J = (now->aero_W - at_start->aero_W) * dt;
  s->e_brake_friction_J = (now->friction_W - at_start->friction_W) * dt;
  s->e_brake_regen_wheel_J = (now->regen_wheel_W - at_start->regen_wheel_W) * dt;
  s->e_reg_J = (now->reg_W - at_start->reg_W) * dt;
}

/* Where the run stands in the cycle's stops: the stop now open or next,
 * the step of its next event (begin, or end when open), the sums when the
 * open stop began. */
typedef struct {
  plant_ev_stop *stops;
  size_t n_stops, i, k, k_end, n;
  double t0, dt;
  int open;
  plant_ev_sums at_start;
} plant_ev_stop_cursor;

static inline void plant_ev_stop_cursor_init(plant_ev_stop_cursor *e, plant_ev_stop *stops, size_t n_stops, double t0,
                                             double dt, size_t n) {
  memset(e, 0, sizeof *e);
  e->stops = stops;
  e->n_stops = n_stops;
  e->t0 = t0;
  e->dt = dt;
  e->n = n;
  e->i = plant_ev_next_stop(stops, n_stops, 0, t0, dt, n, &e->k, &e->k_end);
}

/* The events at step k (an end and the next stop's begin may share a step:
 * the end first); v the car's speed at the step's start, m_eq its
 * equivalent mass, now the run's sums before the step. A stop whose end
 * step is past the run stays open (plant_ev_stop_cursor_close). Out of
 * line: inlined, its few lines cost the step 7 % of its instructions in
 * registers (callgrind, calforge-rt on FTP-75). */
static PLANT_NOINLINE PLANT_MAYBE_UNUSED void plant_ev_stop_events(plant_ev_stop_cursor *e, size_t k, double v, double m_eq, const plant_ev_sums *now) {
  while (k == e->k) {
    if (e->open) {
      plant_ev_close_stop(&e->stops[e->i], &e->at_start, now, e->dt);
      e->open = 0;
      e->i = plant_ev_next_stop(e->stops, e->n_stops, e->i + 1, e->t0, e->dt, e->n, &e->k, &e->k_end);
    } else {
      e->stops[e->i].speed_start_mps = v;
      e->stops[e->i].e_kin_start_J = 0.5 * m_eq * v * v;
      e->at_start = *now;
      e->open = 1;
      e->k = e->k_end;
    }
  }
}
static inline void plant_ev_stop_cursor_close(plant_ev_stop_cursor *e, const plant_ev_sums *now) {
  if (e->open) plant_ev_close_stop(&e->stops[e->i], &e->at_start, now, e->dt);
}

/* ---- the run's inputs and results ---- */

/* One step's row of the trace (at the step's start; the forces, torques and
 * battery quantities the step's). */
typedef struct {
  double t_s, speed_ref_mps, speed_mps;
  double motor_torque_Nm; /* drive - regen, N*m */
  double motor_speed_rad_s, regen_force_N, friction_force_N;
  double regen_limit_Nm; /* the limit looked up this step (0 without the brake pedal) */
  double battery_power_W, battery_current_A, battery_voltage_V; /* at the terminals */
  double soc, battery_temperature_C;
} plant_ev_trace_row;

/* The regen limit tau* (N*m, >= 0) at SOC (fraction), motor speed (rad/s)
 * and pack temperature (C): the controller's table. */
typedef double (*plant_ev_regen_limit_fn)(void *ctx, double soc, double w_rad_s, double battery_C);
typedef void (*plant_ev_trace_fn)(void *ctx, const plant_ev_trace_row *row);

typedef struct {
  const plant_ev *plant;
  plant_cycle cycle;
  cf_blend_params blend; /* the braking strategy's (cf_blend_check_params accepts them) */
  double dt_s, soc_start;
  double temperature_start_C; /* the pack's: where it stays, or where it starts warming */
  double ambient_C;           /* reported; with the thermal model the kernel's */
  /* A pack that warms: its thermal model and its data over temperature
   * (read only by the thermal instantiation). */
  const plant_pack_thermal *thermal;
  const plant_pack_columns *columns;
  plant_ev_regen_limit_fn regen_limit;
  void *regen_ctx;
  plant_ev_trace_fn trace; /* an observed run's trace; NULL: none */
  void *trace_ctx;
  /* An observed run counts the time above these: the charge current
   * (magnitude, A) and terminal voltage (V) a step must exceed. */
  double charge_current_over_A, voltage_over_V;
  /* The cycle's stops (plant_ev_find_stops), filled in by the run. */
  plant_ev_stop *stops;
  size_t n_stops;
} plant_ev_run_in;

/* The battery's extremes over a run and the time above the limits given. */
typedef struct {
  double charge_current_max_A;   /* largest charge current (magnitude, >= 0) */
  double terminal_voltage_max_V; /* highest terminal voltage */
  double over_charge_current_s, over_voltage_s;
} plant_ev_extremes;

/* The pack's temperature over a run: heat_joule_J = heat_stored_J +
 * heat_out_J. Without the thermal model the pack sits at its start. */
typedef struct {
  int enabled;
  double ambient_C, temperature_start_C, temperature_end_C, temperature_max_C, heat_capacity_J_per_K;
  double heat_joule_J, heat_stored_J, heat_out_J, fan_on_s, outside_data_s;
} plant_ev_thermal_result;

typedef struct {
  cf_braking_t braking;
  double dt_s;
  size_t steps;
  double duration_s, distance_m;
  double soc_start, soc_end; /* fractions */
  plant_ev_ledger ledger;
  double speed_error_rms_mps, speed_error_max_mps;
  size_t stops;
  double e_kin_stops_J; /* sum of the stops' E_kin */
  plant_ev_extremes battery; /* an observed run's (else 0) */
  plant_ev_thermal_result thermal;
  double failed_at_s; /* where the blending step rejected its input (CF_ERR_BADINPUT) */
} plant_ev_run_out;

/* ---- the plant's lookups ---- */

/* Interval hints of the plant's lookups (values as without them). */
typedef struct {
  size_t tmax_w, drive_w, drive_t, gen_w, gen_t, soc_voc, soc_lim;
} plant_ev_hints;

/* Motor powers (plant_motor.h): no lookup when not driving. */
static PLANT_ALWAYS_INLINE double plant_ev_drive_power(const plant_ev *p, double tau, double w, plant_ev_hints *h) {
  if (!plant_motor_drives(tau, w)) return 0.0;
  return plant_motor_drive_power(tau, w, plant_map_at_hint2(&p->motor_drive_loss_W, w, tau, &h->drive_w, &h->drive_t));
}
static PLANT_ALWAYS_INLINE double plant_ev_gen_power(const plant_ev *p, double tau, double w, plant_ev_hints *h) {
  return plant_motor_gen_power(tau, w, plant_map_at_hint2(&p->motor_gen_loss_W, w, tau, &h->gen_w, &h->gen_t));
}
static inline double plant_ev_power_limit(const plant_ev *p, double voc, double r) {
  return plant_rint_discharge_power_limit(voc, r, p->battery_connection_resistance_ohm, p->battery_voltage_min_V,
                                          p->battery_discharge_current_max_A);
}
/* The battery curves share one SOC axis (plant_ev_sim_problem checks it). */
static inline double plant_ev_discharge_power_limit(const plant_ev *p, double soc, plant_ev_hints *h) {
  const plant_cell c = plant_locate_near2(&p->battery_voc_V.x, soc, &h->soc_lim);
  return plant_ev_power_limit(p, plant_curve_value(p->battery_voc_V.v, 1, c),
                              plant_curve_value(p->battery_r_dis_ohm.v, 1, c));
}
/* No discharge limit can bind below this inverter power: the pack at its
 * one temperature as a single column of plant_pack_discharge_power_floor_W. */
static inline double plant_ev_discharge_power_floor(const plant_ev *p) {
  plant_pack_columns one;
  one.t_C = &p->battery_temperature_C;
  one.nt = 1;
  one.soc = p->battery_voc_V.x.x;
  one.ns = p->battery_voc_V.x.n;
  one.voc_V = p->battery_voc_V.v;
  one.r_dis_ohm = p->battery_r_dis_ohm.v;
  one.r_chg_ohm = p->battery_r_chg_ohm.v;
  one.capacity_Ah = &p->battery_capacity_Ah;
  one.coulombic_eff = &p->battery_coulombic_eff;
  return plant_pack_discharge_power_floor_W(&one, p->battery_connection_resistance_ohm, p->battery_voltage_min_V,
                                            p->battery_discharge_current_max_A);
}
/* The battery step at the pack's fixed temperature: one SOC locate for V_oc
 * and R_b. */
static PLANT_ALWAYS_INLINE plant_battery_step plant_ev_battery(const plant_ev *p, double soc, double p_bus, double dt,
                                                               plant_ev_hints *h) {
  const plant_curve *r = p_bus < 0.0 ? &p->battery_r_chg_ohm : &p->battery_r_dis_ohm;
  const plant_cell c = plant_locate_near2(&p->battery_voc_V.x, soc, &h->soc_voc);
  return plant_battery_step_at(plant_curve_value(p->battery_voc_V.v, 1, c), plant_curve_value(r->v, 1, c),
                               p->battery_connection_resistance_ohm, p->battery_coulombic_eff, p->battery_capacity_Ah,
                               soc, p_bus, dt);
}

/* What the loop indexes without bounds tests: the motor's and the pack's
 * curves on axes of at least 2 points, the pack's three curves on one SOC
 * axis. NULL if fine, else what is wrong (a static sentence). */
static inline const char *plant_ev_sim_problem(const plant_ev *p) {
  const plant_curve *b[3];
  size_t i;
  b[0] = &p->battery_voc_V;
  b[1] = &p->battery_r_dis_ohm;
  b[2] = &p->battery_r_chg_ohm;
  if (p->motor_drive_torque_max_Nm.x.n < 2) return "the motoring torque curve needs at least 2 speeds";
  if (p->motor_drive_loss_W.x.n < 2 || p->motor_drive_loss_W.y.n < 2 || p->motor_gen_loss_W.x.n < 2 ||
      p->motor_gen_loss_W.y.n < 2)
    return "a motor loss map needs at least 2 speeds and 2 torques";
  for (i = 0; i < 3; ++i) {
    size_t j;
    if (b[i]->x.n < 2) return "a battery curve needs at least 2 SOC points";
    if (b[i]->x.n != b[0]->x.n) return "the battery curves must share one SOC axis";
    for (j = 0; j < b[0]->x.n; ++j)
      if (b[i]->x.x[j] != b[0]->x.x[j]) return "the battery curves must share one SOC axis";
  }
  return NULL;
}

static inline cf_blend_input plant_ev_blend_in(double pedal, double cmd_N, double regen_max_Nm, double dt) {
  cf_blend_input in;
  in.pedal = pedal;
  in.brake_force_cmd_N = cmd_N;
  in.regen_torque_max_Nm = regen_max_Nm;
  in.dt_s = dt;
  return in;
}

/* ---- the run ---- */

/* The run, for a caller to instantiate with `thermal` and `observed`
 * constants. thermal 0: the fixed pack, with nothing of the warming path
 * left in its loop; 1: the pack warms, its Rint data from in->columns at the
 * step's temperature, the thermal step in->thermal. observed 0: the ledger,
 * the stops and the tracking error only (calforge-rt); 1: also the battery's
 * extremes against in->*_over_*, and the trace when in->trace is set (ev
 * simulate). Each is a constant so that a loop carries only what it reports:
 * the extremes' four accumulators alone cost calforge-rt's loop 9 % of its
 * instructions in registers they took from the step.
 * Returns CF_OK; CF_ERR_BADPARAM when the cycle, dt, SOC, start temperature,
 * stops or plant cannot run (the callers check them first, with their own
 * messages); CF_ERR_BADINPUT when the blending step rejected an input
 * (out->failed_at_s says when). */
static PLANT_ALWAYS_INLINE int plant_ev_sim_run(const plant_ev_run_in *in, const int thermal, const int observed,
                                                plant_ev_run_out *r) {
  /* The step reads the plant and the blending's parameters and state from
   * locals whose address no outside function sees: the compiler can keep
   * them in registers across the stores to stops[] and the limit's call. */
  const plant_ev plant = *in->plant;
  const plant_ev *p = &plant;
  const plant_cycle cycle = in->cycle;
  const cf_blend_params bp = in->blend;
  const double dt = in->dt_s, soc0 = in->soc_start;
  /* The run's inputs and accumulators in locals too: the limit's call is
   * opaque, and anything behind a pointer would be reloaded after it. */
  const plant_ev_regen_limit_fn regen_limit = in->regen_limit;
  void *const regen_ctx = in->regen_ctx;
  const plant_ev_trace_fn trace = in->trace;
  void *const trace_ctx = in->trace_ctx;
  const int traced = observed && trace != NULL;
  const double i_charge_over = in->charge_current_over_A, v_over = in->voltage_over_V;
  plant_ev_stop *const stops = in->stops;
  const size_t n_stops = in->n_stops;
  plant_ev_extremes ext = {0.0, 0.0, 0.0, 0.0};
  double heat_out = 0.0, fan_on_s = 0.0, outside_s = 0.0;
  plant_driver_params driver;
  cf_blend_state bs;
  plant_cycle_cursor cur;
  plant_ev_hints hints;
  plant_road_coeffs road_k;
  plant_ev_sums sums; /* the run's */
  plant_ev_stop_cursor events;
  plant_pack_thermal kernel;
  plant_pack_columns columns;
  double t0, span, m_eq, inv_m_eq, m_eq_over_dt, fpt_drive, g_mtr, drive_full_N, g_brk, drive_loss_max,
      p_limit_floor, v, v_ref, soc, integral = 0.0, err_sq = 0.0, err_max = 0.0, e_kin_start;
  double temp, temp_max, chem_in_eta = 0.0; /* chem_in_eta: sum of eta_c V_oc I over the charging steps */
  size_t n, k, i;

  memset(r, 0, sizeof *r);
  memset(&hints, 0, sizeof hints);
  memset(&sums, 0, sizeof sums);
  memset(&kernel, 0, sizeof kernel);
  memset(&columns, 0, sizeof columns);
  if (plant_ev_sim_problem(p) != NULL || regen_limit == NULL) return CF_ERR_BADPARAM;
  if (cycle.n < 2 || (n_stops > 0 && stops == NULL)) return CF_ERR_BADPARAM;
  if (!(dt > 0.0) || !(dt <= 1e300) || !(soc0 >= 0.0 && soc0 <= 1.0)) return CF_ERR_BADPARAM;
  t0 = cycle.time_s[0];
  span = cycle.time_s[cycle.n - 1] - t0;
  if (!(dt <= span)) return CF_ERR_BADPARAM;
  if (!(floor(span / dt + 1e-9) <= PLANT_EV_SIM_MAX_STEPS)) return CF_ERR_BADPARAM;
  n = (size_t)floor(span / dt + 1e-9);

  m_eq = plant_equivalent_mass_kg(p->mass_kg, p->rotating_mass_kg);
  inv_m_eq = 1.0 / m_eq;
  m_eq_over_dt = m_eq / dt;
  fpt_drive = plant_drive_force_per_torque(p->gear_ratio, p->drivetrain_efficiency, p->wheel_radius_m);
  g_mtr = p->motor_drive_torque_max_Nm.v[0]; /* G_mtr: the peak torque */
  for (i = 1; i < p->motor_drive_torque_max_Nm.x.n; ++i)
    if (g_mtr < p->motor_drive_torque_max_Nm.v[i]) g_mtr = p->motor_drive_torque_max_Nm.v[i];
  drive_full_N = g_mtr * fpt_drive;
  g_brk = p->brake_pedal_gain_N; /* G_brk (SPEC A.3) */
  {
    const plant_map *e = &p->motor_drive_loss_W; /* its largest node: P_dis <= tau w + this */
    drive_loss_max = e->z[0];
    for (i = 1; i < e->x.n * e->y.n; ++i)
      if (drive_loss_max < e->z[i]) drive_loss_max = e->z[i];
  }
  p_limit_floor = plant_ev_discharge_power_floor(p);
  temp = temp_max = in->temperature_start_C;
  r->thermal.ambient_C = in->ambient_C;
  if (thermal) {
    if (in->thermal == NULL || in->columns == NULL || in->columns->nt == 0 ||
        !(in->thermal->heat_capacity_J_per_K > 0.0))
      return CF_ERR_BADPARAM;
    kernel = *in->thermal;
    columns = *in->columns;
    if (!(temp >= columns.t_C[0] && temp <= columns.t_C[columns.nt - 1])) return CF_ERR_BADPARAM;
    p_limit_floor = plant_pack_discharge_power_floor_W(&columns, p->battery_connection_resistance_ohm,
                                                       p->battery_voltage_min_V, p->battery_discharge_current_max_A);
    r->thermal.enabled = 1;
    r->thermal.ambient_C = kernel.ambient_C;
    r->thermal.heat_capacity_J_per_K = kernel.heat_capacity_J_per_K;
  }
  r->thermal.temperature_start_C = temp;
  driver.kp_per_mps = p->kp_per_mps;
  driver.ki_per_m = p->ki_per_m;
  driver.feed_forward = p->feed_forward == 1.0;
  cf_blend_reset(&bs);

  r->braking = bp.strategy;
  r->dt_s = dt;
  r->steps = n;
  r->duration_s = (double)n * dt;
  r->soc_start = soc0;
  r->stops = n_stops;
  road_k = plant_road_coeffs_of(p->mass_kg, p->gravity_mps2, p->rolling_resistance, p->air_density_kg_m3,
                                p->drag_coefficient, p->frontal_area_m2);

  plant_cursor_init(&cur, &cycle);
  plant_cursor_seek(&cur, t0);
  v = plant_cursor_speed(&cur);
  v_ref = v;
  soc = soc0;
  e_kin_start = 0.5 * m_eq * v * v;
  plant_ev_stop_cursor_init(&events, stops, n_stops, t0, dt, n);

  for (k = 0; k < n; ++k) {
    double grade, v_ref_next, err, w, tau_drive = 0.0, tau_limit = 0.0;
    plant_slope slope;
    plant_driver_out drv;
    cf_blend_input bin;
    cf_blend_output bout;
    plant_longitudinal ls;
    plant_battery_step bat;
    plant_ev_step q;
    plant_pack_state ps = {0.0, 0.0, 0.0, 0.0, 1.0, 0}; /* read only when thermal */
    double temp_next = temp;
    double w_mean, drive_tau, regen_tau, p_dis, p_reg, i_charge;

    /* A stop of the reference begins or ends at this step: rare, out of the
     * step's line. */
    if (k == events.k) plant_ev_stop_events(&events, k, v, m_eq, &sums);
    grade = plant_cursor_grade(&cur); /* the segment of t_k (the cursor sits at t_k here) */
    plant_cursor_seek(&cur, t0 + (double)(k + 1) * dt);
    v_ref_next = plant_cursor_speed(&cur);

    /* Standing on the flat with the reference standing: the full step would
     * give no error, no road load, no pedal (the integral reset), no force,
     * no power and I = 0, so every sum, V and SOC stay exactly as they are
     * (adding +0). Only the driver's reset and the blending's clock (its
     * zero-order hold runs on) change. A traced or warming run takes the
     * full step; tests compare the two bit for bit. */
    if (v == 0.0 && v_ref == 0.0 && v_ref_next == 0.0 && grade == 0.0 && !traced && !thermal) {
      integral = 0.0;
      bin = plant_ev_blend_in(0.0, 0.0, 0.0, dt);
      if (cf_blend_step_inline(&bp, &bs, &bin, &bout) != CF_OK) {
        r->failed_at_s = t0 + (double)k * dt;
        return CF_ERR_BADINPUT;
      }
      continue;
    }
    slope = plant_slope_of(grade);
    err = v_ref - v;
    err_sq += err * err;
    err_max = err_max > fabs(err) ? err_max : fabs(err);

    /* 1-2. feed-forward of the reference, driver */
    drv = plant_driver_step(&driver, integral, v_ref, v_ref_next, v,
                            plant_feed_forward_N(m_eq_over_dt, v_ref, v_ref_next, plant_road_load_at(&road_k, v_ref, slope)),
                            drive_full_N, g_brk, dt);
    integral = drv.integral_m;

    /* 3. motor torque, or the brakes through the ECU's blending */
    w = plant_motor_speed_rad_s(v, p->gear_ratio, p->wheel_radius_m);
    if (thermal) ps = plant_pack_state_at(&columns, temp, soc);
    if (drv.accelerator > 0.0) {
      const double tmax = plant_curve_at_hint2(&p->motor_drive_torque_max_Nm, w, &hints.tmax_w);
      tau_drive = g_mtr * drv.accelerator < tmax ? g_mtr * drv.accelerator : tmax;
      if (tau_drive * w + drive_loss_max > p_limit_floor) { /* the battery might limit: check */
        const double p_lim = thermal ? plant_ev_power_limit(p, ps.voc_V, ps.r_dis_ohm)
                                     : plant_ev_discharge_power_limit(p, soc, &hints);
        const double pw = plant_ev_drive_power(p, tau_drive, w, &hints);
        if (pw > p_lim) tau_drive *= p_lim / pw;
      }
    }
    if (drv.brake_pedal > 0.0) {
      tau_limit = regen_limit(regen_ctx, soc, w, temp);
      bin = plant_ev_blend_in(drv.brake_pedal, g_brk * drv.brake_pedal, tau_limit, dt);
      if (cf_blend_step_inline(&bp, &bs, &bin, &bout) != CF_OK) {
        r->failed_at_s = t0 + (double)k * dt;
        return CF_ERR_BADINPUT;
      }
    } else {
      /* The same input with pedal 0 (G_brk x 0 = 0, no lookup), as
       * constants: this inlined copy of the step folds its range checks. */
      bin = plant_ev_blend_in(0.0, 0.0, 0.0, dt);
      if (cf_blend_step_inline(&bp, &bs, &bin, &bout) != CF_OK) {
        r->failed_at_s = t0 + (double)k * dt;
        return CF_ERR_BADINPUT;
      }
    }

    /* 4. dynamics */
    ls = plant_longitudinal_step(m_eq, inv_m_eq, v, plant_road_load_at(&road_k, v, slope), tau_drive * fpt_drive,
                                 bout.friction_force_N, bout.regen_force_N, dt);

    /* 5. motor power at the mean speed, battery, the ledger's sums */
    w_mean = plant_motor_speed_rad_s(ls.speed_mean_mps, p->gear_ratio, p->wheel_radius_m);
    drive_tau = tau_drive * ls.moving_fraction;
    regen_tau = bout.regen_torque_Nm * ls.moving_fraction;
    p_dis = plant_ev_drive_power(p, drive_tau, w_mean, &hints);
    p_reg = regen_tau > 0.0 ? plant_ev_gen_power(p, regen_tau, w_mean, &hints) : 0.0;
    if (thermal) {
      const double p_bus = p_dis - p_reg;
      plant_pack_thermal_step ts;
      bat = plant_battery_step_at(ps.voc_V, p_bus < 0.0 ? ps.r_chg_ohm : ps.r_dis_ohm, p->battery_connection_resistance_ohm,
                                  ps.coulombic_eff, ps.capacity_Ah, soc, p_bus, dt);
      if (bat.current_A < 0.0) chem_in_eta += ps.coulombic_eff * bat.p_chemical_W;
      ts = plant_pack_thermal_step_at(&kernel, temp, bat.loss_internal_W, dt);
      temp_next = ts.temperature_end_C;
      heat_out += ts.heat_out_J;
      if (ts.fan_on) fan_on_s += dt;
      if (ps.outside_data) outside_s += dt;
    } else {
      bat = plant_ev_battery(p, soc, p_dis - p_reg, dt, &hints);
    }
    q = plant_ev_step_of(&ls, w_mean, drive_tau, regen_tau, p_dis, p_reg, &bat);
    plant_ev_sums_add(&sums, &q);
    if (observed) {
      i_charge = -bat.current_A;
      if (ext.charge_current_max_A < i_charge) ext.charge_current_max_A = i_charge;
      if (ext.terminal_voltage_max_V < bat.terminal_V) ext.terminal_voltage_max_V = bat.terminal_V;
      if (i_charge > i_charge_over) ext.over_charge_current_s += dt;
      if (bat.terminal_V > v_over) ext.over_voltage_s += dt;
    }

    if (traced) {
      plant_ev_trace_row row;
      row.t_s = t0 + (double)k * dt;
      row.speed_ref_mps = v_ref;
      row.speed_mps = v;
      row.motor_torque_Nm = drive_tau - regen_tau;
      row.motor_speed_rad_s = w;
      row.regen_force_N = ls.regen_N;
      row.friction_force_N = ls.friction_N;
      row.regen_limit_Nm = tau_limit;
      row.battery_power_W = bat.p_terminal_W;
      row.battery_current_A = bat.current_A;
      row.battery_voltage_V = bat.terminal_V;
      row.soc = soc;
      row.battery_temperature_C = temp;
      trace(trace_ctx, &row);
    }

    v = ls.speed_end_mps;
    v_ref = v_ref_next;
    soc = bat.soc_end;
    if (thermal) {
      temp = temp_next;
      if (temp_max < temp) temp_max = temp;
    }
  }
  plant_ev_stop_cursor_close(&events, &sums);
  /* With the temperature moving, eta_c moved too: the ledger's one eta_c is
   * the charge-weighted mean, so that eta_c Sum(V_oc I) is the steps' sum. */
  r->ledger = plant_ev_ledger_of(&sums, dt, p->battery_connection_resistance_ohm,
                                 thermal && sums.chem_in_W != 0.0 ? chem_in_eta / sums.chem_in_W
                                                                  : p->battery_coulombic_eff);
  r->battery = ext;
  r->thermal.heat_out_J = heat_out;
  r->thermal.fan_on_s = fan_on_s;
  r->thermal.outside_data_s = outside_s;
  r->thermal.temperature_end_C = temp;
  r->thermal.temperature_max_C = temp_max;
  r->thermal.heat_joule_J = sums.i2r_W * dt;
  r->thermal.heat_stored_J = r->thermal.heat_capacity_J_per_K * (temp - in->temperature_start_C); /* 0 when fixed */
  r->ledger.e_kin_start_J = e_kin_start;
  r->ledger.e_kin_end_J = 0.5 * m_eq * v * v;
  r->distance_m = sums.distance_mps * dt;
  r->soc_end = soc;
  r->speed_error_rms_mps = sqrt(err_sq / (double)n);
  r->speed_error_max_mps = err_max;
  for (i = 0; i < n_stops; ++i) r->e_kin_stops_J += stops[i].e_kin_start_J;
  return CF_OK;
}

#endif /* PLANT_EV_SIM_H */
