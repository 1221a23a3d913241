/* calforge plant kernels: a drive cycle as the simulators read it, time
 * series in SI (s, m/s, rad): the cursor of a forward simulation (linear
 * interpolation at non-decreasing times) and the resampler of a backward one
 * (the cycle, repeated, at a fixed step), the one implementation of each for
 * calforge (core/cycle.cpp resampled, ev/ev_sim.cpp) and calforge-rt.
 *
 * Plain C99 (static inline, also valid C++), no heap. */
#ifndef PLANT_CYCLE_H
#define PLANT_CYCLE_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "plant_inline.h"
#include "plant_interp.h"

typedef struct {
  const double *time_s;    /* n, strictly increasing */
  const double *speed_mps; /* n, >= 0 */
  const double *grade_rad; /* n */
  size_t n;
} plant_cycle;

/* Linear interpolation in the cycle's samples at non-decreasing times. The
 * current segment's ends are kept, so a step inside it costs one comparison:
 * for t in [t_j, t_j+1) the fraction (t - t_j) / (t_j+1 - t_j) is exactly
 * what the full form (0 at t <= t_j, 1 at t >= t_j+1) gives, as t = t_j
 * makes it +0. A cycle without grade (every sample 0) skips the grade's
 * interpolation: it is 0. */
typedef struct {
  const plant_cycle *c;
  size_t j;
  double f, inv, tj, tn, vj, vn, gj, gn;
  int flat;
} plant_cycle_cursor;

static inline void plant_cursor_seek_segment(plant_cycle_cursor *k, double t) {
  const plant_cycle *c = k->c;
  const int first = k->tn == -HUGE_VAL;
  const size_t j0 = k->j;
  while (k->j + 2 < c->n && c->time_s[k->j + 1] <= t) ++k->j;
  if (first || k->j != j0) {
    k->tj = c->time_s[k->j];
    k->tn = c->time_s[k->j + 1];
    k->inv = 1.0 / (k->tn - k->tj); /* one division per segment, not per step */
    k->vj = c->speed_mps[k->j];
    k->vn = c->speed_mps[k->j + 1];
    k->gj = c->grade_rad[k->j];
    k->gn = c->grade_rad[k->j + 1];
  }
  k->f = t <= k->tj ? 0.0 : (t >= k->tn ? 1.0 : (t - k->tj) * k->inv);
}
static inline void plant_cursor_init(plant_cycle_cursor *k, const plant_cycle *c) {
  size_t i;
  memset(k, 0, sizeof *k);
  k->c = c;
  k->flat = 1;
  for (i = 0; i < c->n; ++i)
    if (c->grade_rad[i] != 0.0) k->flat = 0;
  k->tn = -HUGE_VAL; /* the first seek loads segment 0 */
}
/* Inlined into each loop: the common case (t inside the current segment) is
 * one comparison. */
static PLANT_ALWAYS_INLINE void plant_cursor_seek(plant_cycle_cursor *k, double t) {
  if (t < k->tn) k->f = (t - k->tj) * k->inv;
  else plant_cursor_seek_segment(k, t);
}
static inline double plant_cursor_speed(const plant_cycle_cursor *k) { return plant_lerp(k->vj, k->vn, k->f); }
static inline double plant_cursor_grade(const plant_cycle_cursor *k) {
  return k->flat ? 0.0 : plant_lerp(k->gj, k->gn, k->f);
}

/* The cycle repeated `repeat` times (copy r shifted by r x its duration,
 * sharing its end and the next copy's start), resampled at t0 + k dt for k =
 * 0 .. k_max, clamped to the last time, without a copy: sample q of the
 * repeated cycle is copy r = (q - 1) / (n0 - 1), point q - r (n0 - 1). A
 * time within 1e-9 dt of a sample takes the sample as it is; between two
 * samples speed and grade are linear. */
typedef struct {
  const plant_cycle *c;
  size_t n0, n, j, k_max;
  double dur, t0, t_end, dt, snap;
  double tj, tn; /* segment j's end times */
  size_t ij, in; /* and their points of the cycle */
} plant_resampler;

/* Sample q of the repeated cycle: its time, and (in *i) its point. */
static inline double plant_repeated_time(const plant_resampler *r, size_t q, size_t *i) {
  const size_t copy = q < r->n0 ? 0 : (q - 1) / (r->n0 - 1);
  *i = q - copy * (r->n0 - 1);
  return copy == 0 ? r->c->time_s[*i] : r->c->time_s[*i] + (double)copy * r->dur;
}

/* The most samples a repeated or resampled cycle may have. */
#define PLANT_CYCLE_MAX_SAMPLES 1e8

/* c: at least 2 samples; repeat >= 1; dt > 0. Returns 0, or 1 if the
 * repeated cycle has more than PLANT_CYCLE_MAX_SAMPLES samples, 2 if the
 * resampled one would (*count says how many). */
static inline int plant_resampler_init(plant_resampler *r, const plant_cycle *c, int repeat, double dt_s,
                                       double *count) {
  const double total = (double)c->n + (double)(repeat - 1) * (double)(c->n - 1);
  size_t i;
  double q;
  memset(r, 0, sizeof *r);
  *count = total;
  if (!(total <= PLANT_CYCLE_MAX_SAMPLES)) return 1;
  r->c = c;
  r->n0 = c->n;
  r->n = (size_t)total;
  r->dur = c->time_s[c->n - 1] - c->time_s[0];
  r->dt = dt_s;
  r->t0 = plant_repeated_time(r, 0, &i);
  r->t_end = plant_repeated_time(r, r->n - 1, &i);
  q = (r->t_end - r->t0) / dt_s;
  *count = q + 1.0;
  if (!(q + 1.0 <= PLANT_CYCLE_MAX_SAMPLES)) return 2;
  r->snap = 1e-9 * dt_s;
  r->tj = plant_repeated_time(r, 0, &r->ij);
  r->tn = plant_repeated_time(r, 1, &r->in);
  r->k_max = (size_t)floor(q);
  if (r->t0 + (double)(r->k_max + 1) * dt_s <= r->t_end + r->snap) ++r->k_max;
  return 0;
}

/* Sample k (0 .. k_max, in increasing order: the segment only moves on):
 * its time (s), speed (m/s) and grade (rad). */
static inline void plant_resampler_at(plant_resampler *r, size_t k, double *t_s, double *v_mps, double *g_rad) {
  const double *v = r->c->speed_mps, *g = r->c->grade_rad;
  double t = r->t0 + (double)k * r->dt;
  if (t > r->t_end) t = r->t_end;
  if (r->tn <= t && r->j + 2 < r->n) {
    size_t i;
    while (r->j + 2 < r->n && plant_repeated_time(r, r->j + 1, &i) <= t) ++r->j;
    r->tj = plant_repeated_time(r, r->j, &r->ij);
    r->tn = plant_repeated_time(r, r->j + 1, &r->in);
  }
  if (fabs(t - r->tj) <= r->snap) {
    *t_s = r->tj;
    *v_mps = v[r->ij];
    *g_rad = g[r->ij];
  } else if (fabs(t - r->tn) <= r->snap) {
    *t_s = r->tn;
    *v_mps = v[r->in];
    *g_rad = g[r->in];
  } else {
    const double w = (t - r->tj) / (r->tn - r->tj);
    *t_s = t;
    *v_mps = v[r->ij] + w * (v[r->in] - v[r->ij]);
    *g_rad = g[r->ij] + w * (g[r->in] - g[r->ij]);
  }
}

#endif /* PLANT_CYCLE_H */
