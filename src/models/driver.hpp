// The driver (SPEC A.3) with the config's types: a PI speed follower with
// anti-windup and an optional feed-forward, u = K_p dV + K_i Int(dV dt) +
// u_ff clamped to [-1, 1] (u > 0 accelerator, u < 0 brake pedal). The law is
// written once, in src/plant/plant_driver.h; this is its typed wrapper and
// the [driver] schema. The brake pedal asks for F_brk,cmd = G_brk alpha_brk,
// G_brk = brake_gain_N, a value of its own, independent of the friction
// curve (SPEC A.3): 4000 N lets the thesis car follow 90 -> 0 km/h in 10 s.
#pragma once

#include "core/config.hpp"
#include "plant_driver.h"

namespace cf {

// [driver] in a config (SI inside; the file gives %/(km/h) and %/(km/h*s)).
struct DriverParams {
  double kp_per_mps = 0;   // pedal fraction per m/s of speed error
  double ki_per_m = 0;     // pedal fraction per m of integrated speed error
  bool feed_forward = true;
  double brake_gain_N = 4000;  // G_brk: braking-force demand of a full brake pedal, N (SPEC A.3)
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

// One step (plant_driver.h: the one PI + feed-forward law of both simulators).
inline DriverOutput driver_step(const DriverParams& p, const DriverState& s, const DriverInput& in) {
  const plant_driver_params k{p.kp_per_mps, p.ki_per_m, p.feed_forward ? 1 : 0};
  const plant_driver_out d = plant_driver_step(&k, s.integral_m, in.speed_ref_mps, in.speed_ref_next_mps, in.speed_mps,
                                               in.feed_forward_N, in.drive_force_full_N, in.brake_force_full_N, in.dt_s);
  DriverOutput o;
  o.u = d.u;
  o.accelerator = d.accelerator;
  o.brake_pedal = d.brake_pedal;
  o.next.integral_m = d.integral_m;
  return o;
}

}  // namespace cf
