// The driver (SPEC A.3, thesis eqs 2.11, 3.1, 3.2): a PI speed follower with
// anti-windup and an optional feed-forward of the force the reference needs.
//
//   u = K_p dV + K_i Int(dV dt) + u_ff,  dV = V_ref - V,  u clamped to [-1, 1]
//   u > 0: accelerator alpha_mtr = u,  tau_mtr,cmd = G_mtr alpha_mtr
//   u < 0: brake pedal alpha_brk = -u, F_brk,cmd  = G_brk alpha_brk
// u_ff = F_ff / F_full, with F_full the wheel force of a full pedal (G_mtr
// through the drivetrain when F_ff > 0, G_brk when F_ff < 0). With the
// feed-forward off the driver is the thesis's pure PI.
//
// Anti-windup by conditional integration: the integral does not grow while u
// is saturated in the direction the error pushes.
// At a standing reference (V_ref = 0 now and at the next step) the driver
// releases the accelerator and resets the integral, so that a stop does not
// carry wind-up into the next drive-away.
#pragma once

#include "core/config.hpp"

namespace cf {

// [driver] in a config (SI inside; the file gives %/(km/h) and %/(km/h*s)).
struct DriverParams {
  double kp_per_mps = 0;   // pedal fraction per m/s of speed error
  double ki_per_m = 0;     // pedal fraction per m of integrated speed error
  bool feed_forward = true;
};
const config::Schema<DriverParams>& driver_schema();

struct DriverState {
  double integral_m = 0;  // Int(dV dt), m
};

struct DriverInput {
  double speed_ref_mps = 0;       // V_ref now
  double speed_ref_next_mps = 0;  // V_ref at the end of the step
  double speed_mps = 0;           // V now
  double feed_forward_N = 0;      // force the reference needs (signed; used if enabled)
  double drive_force_full_N = 0;  // wheel force of a full accelerator (> 0)
  double brake_force_full_N = 0;  // G_brk (> 0)
  double dt_s = 0;
};

struct DriverOutput {
  double u = 0;            // clamped command in [-1, 1]
  double accelerator = 0;  // [0, 1]
  double brake_pedal = 0;  // [0, 1]
  DriverState next;
};

inline DriverOutput driver_step(const DriverParams& p, const DriverState& s, const DriverInput& in) {
  DriverOutput o;
  const double err = in.speed_ref_mps - in.speed_mps;
  double ff = 0.0;
  // Multiplying by the inverse lets a loop hoist it (the full forces are constant).
  if (p.feed_forward) ff = in.feed_forward_N >= 0.0 ? in.feed_forward_N * (1.0 / in.drive_force_full_N)
                                                     : in.feed_forward_N * (1.0 / in.brake_force_full_N);
  const bool standing = in.speed_ref_mps == 0.0 && in.speed_ref_next_mps == 0.0;
  double integral = standing ? 0.0 : s.integral_m + err * in.dt_s;
  double u = p.kp_per_mps * err + p.ki_per_m * integral + ff;
  if ((u > 1.0 && err > 0.0) || (u < -1.0 && err < 0.0)) {  // saturated: hold the integral
    integral = standing ? 0.0 : s.integral_m;
    u = p.kp_per_mps * err + p.ki_per_m * integral + ff;
  }
  if (standing && u > 0.0) u = 0.0;
  u = u > 1.0 ? 1.0 : (u < -1.0 ? -1.0 : u);
  o.u = u;
  o.accelerator = u > 0.0 ? u : 0.0;
  o.brake_pedal = u < 0.0 ? -u : 0.0;
  o.next.integral_m = integral;
  return o;
}

}  // namespace cf
