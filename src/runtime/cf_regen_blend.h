/* calforge runtime: brake blending between the friction brake and the
 * regenerating motor (SPEC A.6), as an ECU runs it.
 *
 * Plain C99, no heap, no globals: the caller owns the parameter and state
 * structs. The offline simulator (src/ev/) calls exactly this code, so an
 * offline result is a runtime result.
 *
 * Precision: cf_real (cf_real.h): float on an ECU, double in calforge's
 * simulators.
 *
 * Units: forces in N at the wheels (whole car), torques in N*m at the motor
 * shaft, as MAGNITUDES (>= 0, braking), times in s, pedal as a fraction in
 * [0, 1].
 *
 * Two strategies:
 *   passive ("mechanical first"), two models of it:
 *     share (the thesis's eq 3.3/3.4, the default): a fixed brake power
 *       ratio BPR_p = passive_regen_share, F_reg = min(BPR_p F_cmd,
 *       F_reg,max), F_mech = F_cmd - F_reg (friction makes up the rest),
 *       clamped to the friction brake's capacity;
 *     curve (a measured pedal map): F_mech = f_mech(pedal);
 *       F_reg = min(max(0, F_cmd - F_mech), F_reg,max)
 *   active  ("regen first"):      F_reg  = min(F_cmd, F_reg,max);
 *       F_mech = F_cmd - F_reg, clamped to the friction brake's capacity.
 * F_reg,max is the regen-torque limit of the optimal regen table tau*(SOC,
 * motor speed), looked up by the caller, converted through the drivetrain.
 *
 * Regen torque command (thesis 3.2.7): sampled every sample_time_s and held
 * in between (zero-order hold); at each sample it moves towards the request r
 * by at most torque_rate_limit_Nm:
 *     |r - tau(k-1)| < lim:  tau(k) = r,   else tau(k) = tau(k-1) +- lim.
 * tau(k-1) is the torque the motor last applied. Between samples the held
 * command is additionally clamped, at every call, to the table limit and to
 * the driver's present demand: a held torque the battery or the driver no
 * longer accepts (the table falls to 0 at standstill, the driver lifts off
 * the pedal) is never applied.
 */
#ifndef CF_REGEN_BLEND_H
#define CF_REGEN_BLEND_H

#include <stddef.h>

#include "cf_real.h"
#include "cf_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Return codes: the runtime's shared codes (cf_status.h, cf_strerror). */
#define CF_BLEND_OK CF_OK
#define CF_BLEND_EBADPARAM CF_ERR_BADPARAM /* a parameter is not finite or out of range */
#define CF_BLEND_EBADINPUT CF_ERR_BADINPUT /* an input is not finite or out of range */
#define CF_BLEND_ENULL CF_ERR_NULL         /* a null pointer */

/* Most breakpoints of the pedal -> friction-force curve. */
#define CF_BLEND_CURVE_MAX 16

typedef enum { CF_BRAKING_PASSIVE = 0, CF_BRAKING_ACTIVE = 1 } cf_braking_t;

/* The passive strategy's model (SPEC A.6): a fixed brake power ratio, or the
 * pedal -> friction curve with the motor filling the gap above it. */
typedef enum { CF_PASSIVE_SHARE = 0, CF_PASSIVE_CURVE = 1 } cf_passive_model_t;

/* The regen drivetrain convention (SPEC A.2), stated once for the whole
 * toolchain: in regeneration the drivetrain keeps a share of the wheel power
 * (P_shaft = eta * P_wheel), so a motor braking torque tau (magnitude) holds
 * the car back with F = tau * n / (R_w * eta). Returns n / (R_w * eta), the
 * wheel force per N*m of regen torque (N per N*m); 0 for invalid arguments. */
cf_real cf_regen_force_per_torque(cf_real gear_ratio, cf_real wheel_radius_m, cf_real efficiency);

typedef struct {
  cf_braking_t strategy;
  cf_passive_model_t passive_model; /* passive only: share or curve */
  cf_real passive_regen_share;       /* BPR_p in [0, 1] (passive share model) */
  /* Pedal -> friction force curve, already scaled (friction_scale applied):
   * n points, pedal strictly increasing in [0, 1], forces >= 0 N. Linear
   * between points, clamped at the ends. Used by the passive curve model
   * only; always checked. */
  size_t curve_n;
  cf_real curve_pedal[CF_BLEND_CURVE_MAX];
  cf_real curve_force_N[CF_BLEND_CURVE_MAX];
  cf_real friction_capacity_N;   /* > 0: most force the friction brake gives */
  cf_real sample_time_s;         /* > 0: regen command sample period (0.2 s) */
  cf_real torque_rate_limit_Nm;  /* > 0: most change of the command per sample */
  cf_real force_per_torque;      /* > 0: cf_regen_force_per_torque() of the car */
} cf_blend_params;

typedef struct {
  cf_real since_sample_s; /* time since the last sample */
  cf_real held_Nm;        /* the held command tau(k) */
  cf_real applied_Nm;     /* the torque applied at the last call */
  int sampled;           /* 0 until the first sample */
} cf_blend_state;

typedef struct {
  cf_real pedal;                /* brake pedal, [0, 1] */
  cf_real brake_force_cmd_N;    /* total braking-force demand F_cmd >= 0 */
  cf_real regen_torque_max_Nm;  /* table limit tau*(SOC, speed) >= 0 */
  cf_real dt_s;                 /* time since the previous call, > 0 */
} cf_blend_input;

typedef struct {
  cf_real regen_torque_Nm;   /* applied regen torque (magnitude) */
  cf_real regen_force_N;     /* regen_torque_Nm * force_per_torque */
  cf_real friction_force_N;  /* friction brake force */
  cf_real request_Nm;        /* what demand and table allow now, min(F_reg,cmd / k, tau*) */
  int sampled_now;          /* 1 if this call took a sample */
} cf_blend_output;

/* Checks the parameters; CF_BLEND_OK or CF_BLEND_EBADPARAM. */
int cf_blend_check_params(const cf_blend_params *p);

/* Resets the state: nothing held, a sample at the next call. */
void cf_blend_reset(cf_blend_state *s);

/* Friction force of the (scaled) curve at a pedal position, clamped to the
 * capacity. 0 for a NULL or malformed (curve_n outside 1..CF_BLEND_CURVE_MAX)
 * parameter struct: never reads outside the curve arrays. */
cf_real cf_blend_friction_force(const cf_blend_params *p, cf_real pedal);

/* One call per control step. The first call samples. On an error code the
 * state is left unchanged and *out is zeroed. */
int cf_blend_step(const cf_blend_params *p, cf_blend_state *s, const cf_blend_input *in,
                  cf_blend_output *out);

#ifdef __cplusplus
}
#endif

#endif /* CF_REGEN_BLEND_H */
