/* calforge-rt, scooter mode: demand profile and run (rt_scooter.h). The
 * loops are the plant kernels' (src/plant: plant_scooter_profile.h for the
 * demand profile, plant_scooter_bus.h for the run), the ones the C++
 * simulator (ems/simulator.cpp) runs; the cycle is repeated and resampled by
 * plant_cycle.h's resampler, which gives the samples of core/cycle.cpp's
 * repeated() + resampled(), so that the two simulators print the same
 * doubles; the cross-check test holds them together. */
#include "rt_scooter.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cf_status.h"
#include "plant_cycle.h"
#include "plant_road.h"
#include "plant_scooter_bus.h"
#include "plant_scooter_profile.h"

/* The plant's motor envelope as the kernels take it. */
static plant_scooter_motor rt_motor(const rt_scooter_plant *p) {
  plant_scooter_motor m;
  m.torque_max_Nm = p->motor_torque_max_Nm;
  m.power_max_W = p->motor_power_max_W;
  m.speed_max_rad_s = p->motor_speed_max_rad_s;
  m.corner_speed_rad_s = p->motor_power_max_W / p->motor_torque_max_Nm;
  return m;
}

/* The repeated cycle resampled at dt, sample by sample and without a copy
 * (plant_cycle.h, the resampler core/cycle.cpp's resampled() runs too).
 * 0, or -1 with err if the run has more than PLANT_CYCLE_MAX_SAMPLES. */
static int rt_resampler_init(plant_resampler *r, const plant_cycle *c, int repeat, double dt, char *err,
                             size_t errlen) {
  double count;
  const int rc = plant_resampler_init(r, c, repeat, dt, &count);
  if (rc == 1)
    snprintf(err, errlen, "--repeat %d: %.0f samples, more than %.0f", repeat, count, PLANT_CYCLE_MAX_SAMPLES);
  else if (rc == 2)
    snprintf(err, errlen, "--dt = %g s: %.0f samples over %g s, more than %.0f", dt, count, r->t_end - r->t0,
             PLANT_CYCLE_MAX_SAMPLES);
  return rc == 0 ? 0 : -1;
}

void rt_scooter_profile_free(rt_scooter_profile *p) {
  free(p->speed_mps); /* the one block all arrays live in */
  memset(p, 0, sizeof *p);
}

/* The profile loop's sink: step k into the profile's arrays. */
static PLANT_ALWAYS_INLINE int rt_profile_step(void *ctx, size_t k, const plant_scooter_profile_step *s) {
  rt_scooter_profile *p = (rt_scooter_profile *)ctx;
  p->speed_mps[k] = s->need.speed_mps;
  p->wheel_W[k] = s->need.wheel_W;
  p->motor_W[k] = s->demand.motor_W;
  p->regen_mech_W[k] = s->demand.regen_mech_W;
  p->shaft_brake_W[k] = s->demand.shaft_brake_W;
  p->transmission_loss_W[k] = s->demand.transmission_loss_W;
  p->motor_drive_loss_W[k] = s->demand.motor_drive_loss_W;
  return 0;
}

int rt_scooter_profile_build(const rt_scooter_model *m, const rt_cycle *c, int repeat, double grade_pct, double dt,
                             rt_scooter_profile *p, char *err, size_t errlen) {
  const rt_scooter_plant *pl = &m->plant;
  const plant_scooter_body body = {pl->mass_kg, pl->road_load_A_N, pl->road_load_B_N_per_kmh2, pl->gravity_mps2};
  const plant_scooter_drivetrain drive = {pl->gear_ratio, pl->drivetrain_efficiency, pl->wheel_radius_m};
  const plant_scooter_motor env = rt_motor(pl);
  const plant_cycle pc = {c->time_s, c->speed_mps, c->grade_rad, c->n};
  plant_scooter_losses losses;
  plant_scooter_profile_in in;
  plant_scooter_profile_totals tot;
  plant_scooter_profile_fault f;
  plant_resampler rs;
  size_t n;
  double *block;
  int rc;
  memset(p, 0, sizeof *p);
  memset(&losses, 0, sizeof losses);
  losses.drive_loss_W = &pl->motor_drive_loss_W;
  losses.gen_loss_W = &pl->motor_gen_loss_W;
  losses.ideal = pl->motor_ideal == 1.0;
  losses.regen = pl->motor_regen == 1.0;
  if (c->n < 2 || repeat < 1 || !(dt > 0.0) || !isfinite(grade_pct)) {
    snprintf(err, errlen, "the run is unusable: %lu cycle samples, repeat %d, dt %g s, grade %g %%",
             (unsigned long)c->n, repeat, dt, grade_pct);
    return -1;
  }
  if (rt_resampler_init(&rs, &pc, repeat, dt, err, errlen) != 0) return -1;
  n = rs.k_max;
  block = (double *)malloc((n ? n : 1) * 7 * sizeof(double));
  if (block == NULL) {
    snprintf(err, errlen, "out of memory (%lu steps)", (unsigned long)n);
    return -1;
  }
  p->n = n;
  p->repeat = repeat;
  p->grade_pct = grade_pct;
  p->dt_s = dt;
  p->speed_mps = block;
  p->wheel_W = block + n;
  p->motor_W = block + 2 * n;
  p->regen_mech_W = block + 3 * n;
  p->shaft_brake_W = block + 4 * n;
  p->transmission_loss_W = block + 5 * n;
  p->motor_drive_loss_W = block + 6 * n;
  memset(&in, 0, sizeof in);
  in.body = &body;
  in.drive = &drive;
  in.motor = &env;
  in.losses = &losses;
  in.constant_grade = 1; /* the file's grade column is replaced, as calforge ems does */
  in.grade_rad = plant_grade_rad(grade_pct);
  in.step = rt_profile_step;
  in.ctx = p;
  rc = plant_scooter_profile_run(&in, &rs, dt, &tot, &f);
  p->t0_s = tot.t0_s;
  p->distance_m = tot.distance_m;
  if (rc == PLANT_PROFILE_OK) return 0;
  if (rc == PLANT_PROFILE_TOO_FAST)
    snprintf(err, errlen, "--cycle: cycle %s at t = %g s: %.4g km/h is beyond the scooter's top speed %.4g km/h (motor %g rpm)",
             c->name, f.t0_s, f.speed_mps * 3.6, f.top_speed_mps * 3.6, pl->motor_speed_max_rad_s / RT_RPM_TO_RAD_PER_S);
  else
    snprintf(err, errlen,
             "--grade-pct: the motor cannot follow cycle %s at grade %g %%: at t = %g .. %g s (%.4g km/h, %.5g rpm) "
             "it needs %.4g N*m, its envelope gives %.4g N*m",
             c->name, tan(f.alpha_rad) * 100, f.t0_s, f.t1_s, f.need.speed_mps * 3.6,
             f.need.motor_speed_rad_s / RT_RPM_TO_RAD_PER_S, f.need.tau_Nm, f.need.tau_max_Nm);
  rt_scooter_profile_free(p);
  return -1;
}

double rt_scooter_battery_energy_between_J(const rt_scooter_plant *p, double soc_a, double soc_b) {
  const plant_curve *v = &p->battery_voc_V;
  return plant_scooter_energy_between_J(p->battery_capacity_As, v->x.x, v->v, v->x.n, soc_a, soc_b);
}

/* The run's steps: the ECU's fuzzy manager, the generator, the bus. Kept
 * out of line (PLANT_NOINLINE, plant_scooter_bus.h says why) so that the run
 * is reached through a pointer, not kept as a local of the loop. */
static PLANT_NOINLINE void rt_scooter_steps(const rt_scooter_model *m, const rt_scooter_profile *prof,
                                            rt_manager mgr, plant_scooter_run *run) {
  const rt_scooter_plant *b = &m->plant;
  const double pmin = b->genset_power_min_W, pmax = b->genset_power_max_W;
  size_t k, h_voc = 0, h_fuel = 0;
  const double *const motor = prof->motor_W, *const wheel = prof->wheel_W, *const regen_mech = prof->regen_mech_W;
  const double *const shaft_brake = prof->shaft_brake_W, *const trans_loss = prof->transmission_loss_W;
  const double *const drive_loss = prof->motor_drive_loss_W;
  const size_t n = prof->n; /* the profile's arrays held in registers: the run writes only its own state */
  cf_fuzzy_state_mem mem;
  cf_fuzzy_state_reset(&mem, 0); /* every run starts with the generator off */
  for (k = 0; k < n; ++k) {
    const double motor_W = motor[k];
    plant_genset_state cmd, gen;
    if (mgr == RT_MANAGER_FUZZY_STATE) {
      /* The ECU's stateful manager (ems/fuzzy_state.hpp FuzzyStateStrategy):
       * on/off from its state machine, the request unclamped (the
       * generator's step clamps it into its range). */
      double p_re_kW = 0.0;
      (void)cf_fuzzy_state_step(&m->fuzzy_state, &mem, 100.0 * run->soc, 0.001 * motor_W, prof->dt_s, &p_re_kW);
      cmd.on = mem.on;
      cmd.power_W = 1000.0 * p_re_kW;
    } else {
      /* The ECU's fuzzy manager (ems/strategies.hpp FuzzyStrategy). */
      const double p_ba_W = 1000.0 * cf_fuzzy_map_eval(&m->fuzzy, 100.0 * run->soc, 0.001 * motor_W);
      cmd = plant_genset_request(motor_W - p_ba_W, pmin, pmax);
    }
    gen = plant_scooter_run_genset(run, cmd.on, cmd.power_W);
    const double voc = plant_curve_at_hint(&b->battery_voc_V, run->soc, &h_voc);
    const double fuel = gen.on ? plant_curve_at_hint(&b->genset_fuel_rate_g_per_s, gen.power_W, &h_fuel) : 0.0;
    plant_scooter_demand d;
    d.motor_W = motor_W;
    d.regen_mech_W = regen_mech[k];
    d.shaft_brake_W = shaft_brake[k];
    d.transmission_loss_W = trans_loss[k];
    d.motor_drive_loss_W = drive_loss[k];
    plant_scooter_run_bus(run, d, wheel[k], voc, fuel, NULL);
  }
}

int rt_scooter_simulate(const rt_scooter_model *m, const rt_scooter_profile *prof, double soc0, rt_manager mgr,
                        rt_scooter_result *r) {
  const rt_scooter_plant *b = &m->plant;
  const double pmin = b->genset_power_min_W, pmax = b->genset_power_max_W;
  const plant_genset g = {pmin, pmax, b->genset_rate_limit_W_per_s, b->genset_time_constant_s, b->genset_start_fuel_g,
                          b->genset_efficiency};
  const plant_scooter_battery bat = {b->battery_r_ohm, b->battery_capacity_As, b->battery_charge_current_max_A,
                                     b->battery_discharge_current_max_A, b->battery_soc_min, b->battery_soc_max};
  plant_scooter_run run;
  memset(r, 0, sizeof *r);
  if (!(soc0 >= b->battery_soc_min && soc0 <= b->battery_soc_max)) return CF_ERR_BADPARAM;
  if (mgr == RT_MANAGER_FUZZY_STATE && !m->has_state) return CF_ERR_BADPARAM;
  plant_scooter_run_init(&run, &g, &bat, prof->dt_s, b->ems_soc_low, b->ems_soc_high, 0, soc0);
  rt_scooter_steps(m, prof, mgr, &run);
  plant_scooter_report_finish(r, &run.ledger, prof->dt_s, soc0, run.soc);
  r->repeat = prof->repeat;
  r->grade_pct = prof->grade_pct;
  r->duration_s = prof->dt_s * (double)prof->n;
  r->distance_m = prof->distance_m;
  r->fuel_soc_corrected_g =
      r->fuel_g + rt_scooter_battery_energy_between_J(b, soc0, run.soc) * b->genset_best_fuel_per_elec_g_per_J;
  return CF_OK;
}
