/* calforge plant kernels: the scooter run's ledger, the one set of sums
 * behind ems/simulator.hpp EmsResult and calforge-rt's rt_scooter_result:
 * the energy account (paper eq 13 and the losses around it), the fuel, the
 * genset's starts and rate, SOC and current statistics.
 *
 * The energy sums add powers (W x steps) during the run and are scaled by dt
 * once at the end (plant_scooter_ledger_finish), which then holds J. The
 * mean and standard deviation use sums shifted by the first sample, which
 * keeps the cancellation small without a division per sample.
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_SCOOTER_LEDGER_H
#define PLANT_SCOOTER_LEDGER_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "plant_interp.h"

/* Mean and population standard deviation of a stream of samples. */
typedef struct {
  double ref, n, s1, s2;
  int has_ref;
} plant_moments;

static inline void plant_moments_add(plant_moments *s, double x) {
  double d;
  if (!s->has_ref) {
    s->ref = x;
    s->has_ref = 1;
  }
  d = x - s->ref;
  s->n += 1;
  s->s1 += d;
  s->s2 += d * d;
}
static inline double plant_moments_mean(const plant_moments *s) { return s->n > 0 ? s->ref + s->s1 / s->n : 0.0; }
static inline double plant_moments_std(const plant_moments *s) {
  double m, v;
  if (s->n <= 0) return 0.0;
  m = s->s1 / s->n;
  v = s->s2 / s->n - m * m;
  return v > 0 ? sqrt(v) : 0.0;
}

typedef struct {
  /* energy account: W x steps during the run, J after finish */
  double wheel_traction_J, wheel_braking_J;     /* positive / negative wheel work (magnitudes) */
  double transmission_loss_J, motor_loss_J;     /* >= 0 */
  double brake_J;                               /* mechanical brakes at the shaft */
  double motor_drive_J, motor_regen_J;          /* electrical into / out of the drive (regen as used) */
  double regen_cut_J;                           /* regeneration cut by the battery's charge limit */
  double battery_chemical_J, battery_terminal_J; /* sum V_oc I, sum V I (net out) */
  double battery_loss_J;                        /* sum I^2 R */
  double genset_electrical_J, genset_curtailed_J; /* delivered to the bus / not taken */
  double genset_shaft_J;                        /* engine output along the line */
  double unmet_J;
  /* fuel (g) and the generator */
  double fuel_run_g, fuel_start_g;
  double rate_sum_W; /* sum |dP| over running steps (W per step) */
  size_t rate_n, genset_starts;
  double genset_on_time_s;
  plant_moments gen_stats; /* output while on */
  /* steps flagged by the bus (plant_scooter_bus.h) */
  size_t steps, unmet_steps, curtailed_steps, regen_cut_steps;
  /* SOC (fraction) and current (A, > 0 discharge) */
  plant_moments soc_stats;
  double soc_min, soc_max, time_outside_window_s;
  double current_min_A, current_max_A, current_sq_sum;
  double battery_power_max_W;
} plant_scooter_ledger;

/* Summary values of a finished ledger. */
typedef struct {
  double fuel_g;                      /* running + starts */
  double soc_mean, soc_std;
  double current_rms_A;
  double genset_power_std_W, genset_power_rate_mean_W_per_s;
  double bsfc_mean_g_per_kWh;         /* running fuel / shaft energy, 0 if it never ran */
} plant_scooter_summary;

/* All zero, SOC statistics started at soc0. */
static inline void plant_scooter_ledger_init(plant_scooter_ledger *l, double soc0) {
  memset(l, 0, sizeof *l);
  plant_moments_add(&l->soc_stats, soc0);
  l->soc_min = soc0;
  l->soc_max = soc0;
}

/* The energy sums scaled by the step (s): W x steps -> J. Once. */
static inline void plant_scooter_ledger_scale(plant_scooter_ledger *l, double dt_s) {
  double *const sums[] = {&l->wheel_traction_J,   &l->wheel_braking_J,    &l->transmission_loss_J,
                          &l->motor_loss_J,       &l->brake_J,            &l->motor_drive_J,
                          &l->motor_regen_J,      &l->regen_cut_J,        &l->battery_chemical_J,
                          &l->battery_terminal_J, &l->battery_loss_J,     &l->genset_electrical_J,
                          &l->genset_curtailed_J, &l->genset_shaft_J,     &l->unmet_J};
  size_t s;
  for (s = 0; s < sizeof sums / sizeof sums[0]; ++s) *sums[s] *= dt_s;
}

/* Scales the sums (plant_scooter_ledger_scale) and gives the summary. */
static inline plant_scooter_summary plant_scooter_ledger_finish(plant_scooter_ledger *l, double dt_s) {
  plant_scooter_summary s;
  const double n = (double)l->steps;
  plant_scooter_ledger_scale(l, dt_s);
  s.fuel_g = l->fuel_run_g + l->fuel_start_g;
  s.soc_mean = plant_moments_mean(&l->soc_stats);
  s.soc_std = plant_moments_std(&l->soc_stats);
  s.current_rms_A = n > 0 ? sqrt(l->current_sq_sum / n) : 0.0;
  s.genset_power_std_W = plant_moments_std(&l->gen_stats);
  s.genset_power_rate_mean_W_per_s = l->rate_n ? l->rate_sum_W / dt_s / (double)l->rate_n : 0.0;
  s.bsfc_mean_g_per_kWh = l->genset_shaft_J > 0 ? l->fuel_run_g / (l->genset_shaft_J / 3.6e6) : 0.0;
  return s;
}

/* The energy the pack stores between SOC b and SOC a (J, > 0 when a > b):
 * capacity (A s) x the integral of V_oc over SOC (fraction), exact for the
 * clamped piecewise-linear V_oc(soc[0..n-1]); one point: a constant V_oc.
 * The SOC correction of the fuel (SPEC B.3) in calforge and calforge-rt. */
static inline double plant_scooter_energy_between_J(double capacity_As, const double *soc, const double *voc_V, size_t n,
                                                    double soc_a, double soc_b) {
  if (n == 1) return capacity_As * voc_V[0] * (soc_a - soc_b);
  return capacity_As * plant_curve_integral(soc, voc_V, n, soc_b, soc_a);
}

#endif /* PLANT_SCOOTER_LEDGER_H */
