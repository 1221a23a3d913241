/* calforge plant kernels: the driver (SPEC A.3, thesis eqs 2.11, 3.1, 3.2),
 * a PI speed follower with anti-windup and an optional feed-forward.
 *
 *   u = K_p dV + K_i Int(dV dt) + u_ff,  dV = V_ref - V,  u clamped to [-1, 1]
 *   u > 0: accelerator alpha_mtr = u;  u < 0: brake pedal alpha_brk = -u
 * u_ff = F_ff / F_full, F_full the wheel force of a full pedal (drive when
 * F_ff >= 0, brake when F_ff < 0). Anti-windup by conditional integration:
 * the integral does not grow while u is saturated in the direction the error
 * pushes. At a standing reference (V_ref = 0 now and at the next step) the
 * driver releases the accelerator and resets the integral, so a stop carries
 * no wind-up into the next drive-away.
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_DRIVER_H
#define PLANT_DRIVER_H

typedef struct {
  double kp_per_mps; /* pedal fraction per m/s of speed error */
  double ki_per_m;   /* pedal fraction per m of integrated speed error */
  int feed_forward;  /* 1: add u_ff */
} plant_driver_params;

typedef struct {
  double u;           /* clamped command, [-1, 1] */
  double accelerator; /* [0, 1] */
  double brake_pedal; /* [0, 1] */
  double integral_m;  /* Int(dV dt) after the step, m */
} plant_driver_out;

/* One step of dt_s (s) from the integral integral_m (m): speeds in m/s,
 * forces in N (drive_full_N, brake_full_N > 0). */
static inline plant_driver_out plant_driver_step(const plant_driver_params *p, double integral_m, double v_ref,
                                                 double v_ref_next, double v, double feed_forward_N,
                                                 double drive_full_N, double brake_full_N, double dt_s) {
  plant_driver_out o;
  const double err = v_ref - v;
  double ff = 0.0, integral, u;
  int standing;
  /* Multiplying by the inverse lets a loop hoist it (the full forces are constant). */
  if (p->feed_forward)
    ff = feed_forward_N >= 0.0 ? feed_forward_N * (1.0 / drive_full_N) : feed_forward_N * (1.0 / brake_full_N);
  standing = v_ref == 0.0 && v_ref_next == 0.0;
  integral = standing ? 0.0 : integral_m + err * dt_s;
  u = p->kp_per_mps * err + p->ki_per_m * integral + ff;
  if ((u > 1.0 && err > 0.0) || (u < -1.0 && err < 0.0)) { /* saturated: hold the integral */
    integral = standing ? 0.0 : integral_m;
    u = p->kp_per_mps * err + p->ki_per_m * integral + ff;
  }
  if (standing && u > 0.0) u = 0.0;
  u = u > 1.0 ? 1.0 : (u < -1.0 ? -1.0 : u);
  o.u = u;
  o.accelerator = u > 0.0 ? u : 0.0;
  o.brake_pedal = u < 0.0 ? -u : 0.0;
  o.integral_m = integral;
  return o;
}

#endif /* PLANT_DRIVER_H */
