/* calforge plant kernels: the scooter's demand profile, the one loop of
 * `calforge ems` (ems/simulator.cpp make_ems_demand_profile) and calforge-rt's
 * scooter mode (rt/rt_scooter_sim.c rt_scooter_profile_build): a drive cycle
 * resampled at dt (plant_cycle.h's resampler) turned into, per step, what
 * the traction drive asks of the bus (plant_scooter.h's need and demand).
 * It does not depend on the energy manager and is computed once per run.
 *
 * Step k covers samples k and k + 1 of the resampled cycle: mean speed,
 * acceleration (v1 - v0) / dt, the road angle the mean of the two samples'
 * (or the run's one constant). The trace is followed exactly:
 *   - a sample faster than the motor's top speed is refused
 *     (PLANT_PROFILE_TOO_FAST, the first such sample);
 *   - a step that needs more torque than the motor's envelope is refused
 *     (PLANT_PROFILE_ENVELOPE, the first such step), unless the caller caps
 *     it: then the motor gives its envelope torque, the wheel gets
 *     tau_max w eta_t and the rest is the step's envelope shortfall.
 * A too-fast sample anywhere is reported before an envelope step (the whole
 * trace is scanned for it), so both programs name the same fault first.
 *
 * Plain C99 (static inline, also valid C++), no heap: the steps go to the
 * caller's sink.
 */
#ifndef PLANT_SCOOTER_PROFILE_H
#define PLANT_SCOOTER_PROFILE_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "plant_cycle.h"
#include "plant_inline.h"
#include "plant_scooter.h"

/* One step of the profile, as the sink receives it. */
typedef struct {
  plant_scooter_need need;     /* the trace's: mean speed, wheel power, torques */
  plant_scooter_demand demand; /* what the drive asks of the bus */
  double envelope_shortfall_W; /* wheel power beyond the envelope (a capped step), else 0 */
} plant_scooter_profile_step;

/* What the loop reads: the scooter, the run's options and the sink. */
typedef struct {
  const plant_scooter_body *body;
  const plant_scooter_drivetrain *drive;
  const plant_scooter_motor *motor;
  plant_scooter_losses *losses; /* its lookup hints move */
  int cap_envelope;             /* 1: cap a step beyond the envelope instead of refusing it */
  int constant_grade;           /* 1: the road angle is grade_rad throughout (the samples' grades unused) */
  double grade_rad;
  int wheel_work_parts;         /* 1: sum the closed-form parts of the wheel work (grade, rolling, aero) */
  /* Step k, in order. Nonzero stops the loop (PLANT_PROFILE_SINK), e.g.
   * out of memory. */
  int (*step)(void *ctx, size_t k, const plant_scooter_profile_step *s);
  void *ctx;
} plant_scooter_profile_in;

/* The run's sums over the steps delivered. */
typedef struct {
  size_t steps;
  double t0_s;       /* the first sample's time */
  double distance_m; /* sum of V dt */
  /* closed-form parts of the wheel work (J), for the energy balance */
  double kinetic_J; /* 1/2 m (v_end^2 - v_0^2) */
  /* with wheel_work_parts (else 0): */
  double grade_J;   /* sum of m g sin(alpha) V dt */
  double rolling_J; /* sum of A cos(alpha) V dt (moving steps) */
  double aero_J;    /* sum of B V_kmh^2 V dt */
  /* capped steps (cap_envelope) */
  size_t envelope_capped_steps;
  double envelope_shortfall_J;       /* sum of the shortfall x dt */
  double envelope_torque_excess_max; /* largest needed / envelope - 1 */
  double envelope_worst_time_s;      /* start time of that step */
} plant_scooter_profile_totals;

enum {
  PLANT_PROFILE_OK = 0,
  PLANT_PROFILE_TOO_FAST = 1, /* fault: t0_s, speed_mps, top_speed_mps */
  PLANT_PROFILE_ENVELOPE = 2, /* fault: t0_s .. t1_s, alpha_rad, need */
  PLANT_PROFILE_SINK = 3      /* the sink stopped the loop */
};

/* The first fault of a refused run. */
typedef struct {
  double t0_s, t1_s;                /* the sample's time (too fast), the step's span (envelope) */
  double speed_mps, top_speed_mps;  /* too fast */
  double alpha_rad;                 /* envelope: the step's road angle */
  plant_scooter_need need;          /* envelope: what the step needed */
} plant_scooter_profile_fault;

/* Runs the profile over the resampler's samples 0 .. k_max (a fresh one:
 * plant_resampler_init). Returns PLANT_PROFILE_*; on a fault, *fault names
 * it and the sink has received the steps before the first envelope fault. */
static PLANT_ALWAYS_INLINE int plant_scooter_profile_run(const plant_scooter_profile_in *in, plant_resampler *rs,
                                                         double dt_s, plant_scooter_profile_totals *tot,
                                                         plant_scooter_profile_fault *fault) {
  /* Everything the loop reads, and its sums, in locals: the sink writes
   * through pointers the compiler cannot tell from these. */
  const plant_scooter_body b = *in->body;
  const plant_scooter_drivetrain d = *in->drive;
  const plant_scooter_motor mot = *in->motor;
  plant_scooter_losses *const losses = in->losses;
  int (*const sink)(void *, size_t, const plant_scooter_profile_step *) = in->step;
  void *const ctx = in->ctx;
  const int cap = in->cap_envelope, constant_grade = in->constant_grade, parts = in->wheel_work_parts;
  const double grade_rad = in->grade_rad;
  const double vmax = plant_scooter_road_speed_mps(&d, mot.speed_max_rad_s);
  const double A = b.road_load_A_N, B = b.road_load_B_N_per_kmh2, mg = b.mass_kg * b.gravity_mps2;
  const double sin_c = constant_grade ? sin(grade_rad) : 0.0, cos_c = constant_grade ? cos(grade_rad) : 1.0;
  const size_t n = rs->k_max;
  double t0, v0, g0, t1 = 0.0, v1 = 0.0, g1 = 0.0, v_start;
  double distance = 0.0, grade_J = 0.0, rolling_J = 0.0, aero_J = 0.0;
  double shortfall_J = 0.0, excess_max = 0.0, worst_t = 0.0;
  size_t k, delivered = 0, capped = 0;
  int status = PLANT_PROFILE_OK, too_fast = 0;
  memset(tot, 0, sizeof *tot);
  memset(fault, 0, sizeof *fault);
  plant_resampler_at(rs, 0, &t0, &v0, &g0);
  tot->t0_s = t0;
  v_start = v0;
  if (v0 > vmax * (1.0 + 1e-12)) {
    too_fast = 1;
    fault->t0_s = t0;
    fault->speed_mps = v0;
  }
  for (k = 0; k < (too_fast ? 0 : n); ++k, t0 = t1, v0 = v1, g0 = g1) {
    plant_resampler_at(rs, k + 1, &t1, &v1, &g1);
    if (v1 > vmax * (1.0 + 1e-12)) {
      too_fast = 1;
      fault->t0_s = t1;
      fault->speed_mps = v1;
      break;
    }
    if (status != PLANT_PROFILE_OK) continue; /* only the top speed is still checked */
    {
      const double alpha = constant_grade ? grade_rad : 0.5 * (g0 + g1);
      const double sin_a = constant_grade ? sin_c : sin(alpha), cos_a = constant_grade ? cos_c : cos(alpha);
      plant_scooter_profile_step s;
      double tau, V;
      s.need = plant_scooter_need_at(&b, &d, &mot, v0, v1, dt_s, sin_a, cos_a);
      s.envelope_shortfall_W = 0.0;
      tau = s.need.tau_Nm;
      V = s.need.speed_mps;
      distance += V * dt_s;
      if (parts) grade_J += mg * sin_a * V * dt_s;
      if (parts && V > 0) {
        const double vk = V * 3.6;
        rolling_J += A * cos_a * V * dt_s;
        aero_J += B * vk * vk * V * dt_s;
      }
      if (s.need.beyond_envelope) {
        const double tau_max = s.need.tau_max_Nm, excess = tau / tau_max - 1;
        if (!cap) {
          status = PLANT_PROFILE_ENVELOPE;
          fault->t0_s = t0;
          fault->t1_s = t1;
          fault->alpha_rad = alpha;
          fault->need = s.need;
          continue;
        }
        if (excess > excess_max) {
          excess_max = excess;
          worst_t = t0;
        }
        tau = tau_max;
        s.envelope_shortfall_W = s.need.wheel_W - tau * s.need.motor_speed_rad_s * d.efficiency;
        shortfall_J += s.envelope_shortfall_W * dt_s;
        ++capped;
      }
      s.demand = plant_scooter_demand_at(&s.need, tau, s.need.wheel_W - s.envelope_shortfall_W, &d, &mot, losses);
      if (sink(ctx, k, &s) != 0) {
        status = PLANT_PROFILE_SINK;
        break;
      }
      delivered = k + 1;
    }
  }
  tot->steps = delivered;
  tot->distance_m = distance;
  tot->grade_J = grade_J;
  tot->rolling_J = rolling_J;
  tot->aero_J = aero_J;
  tot->envelope_capped_steps = capped;
  tot->envelope_shortfall_J = shortfall_J;
  tot->envelope_torque_excess_max = excess_max;
  tot->envelope_worst_time_s = worst_t;
  if (too_fast) {
    fault->top_speed_mps = vmax;
    return PLANT_PROFILE_TOO_FAST;
  }
  if (status == PLANT_PROFILE_OK && n > 0) tot->kinetic_J = 0.5 * b.mass_kg * (v0 * v0 - v_start * v_start);
  return status;
}

#endif /* PLANT_SCOOTER_PROFILE_H */
