/* calforge plant kernels: the range-extender scooter's body, transmission and
 * traction motor (SPEC B.1, B.5; paper eqs 5-9), the one home of these
 * equations for the C++ simulator (ems/simulator.cpp, models/scooter_*.hpp)
 * and calforge-rt's scooter mode (rt/rt_scooter_sim.c).
 *
 * Backward (quasi-static) model: the speed trace is followed exactly. Per step
 * the caller gives the mean speed V (m/s), the acceleration a (m/s^2) and the
 * road angle alpha (as sin and cos, > 0 uphill); the kernels give the wheel
 * force, the motor's operating point and the electrical power of the drive.
 * Loss-map lookups stay with the caller (each simulator has its own hinted
 * search over the same tables, bit for bit the same value), so a demand step
 * is: force -> torque and envelope -> lookup -> power split (plant_motor.h).
 *
 * The transmission's torque conversion in traction and in braking follows the
 * drivetrain convention of runtime/cf_regen_blend.h (one efficiency, both
 * directions).
 *
 * Plain C99 (static inline, also valid C++), no heap, no state.
 */
#ifndef PLANT_SCOOTER_H
#define PLANT_SCOOTER_H

#include "plant_interp.h"
#include "plant_motor.h"

/* Body and road load: F = m a + A cos(alpha) + B V_kmh^2 + m g sin(alpha). */
typedef struct {
  double mass_kg;                /* m0 = scooter + rider, > 0 */
  double road_load_A_N;          /* A(m0) = a m0, >= 0 */
  double road_load_B_N_per_kmh2; /* B(m0) = b1 m0 + b0, >= 0 */
  double gravity_mps2;           /* > 0 */
} plant_scooter_body;

/* Gearbox x belt between motor and wheel, and the tyre. */
typedef struct {
  double ratio;          /* motor speed / wheel speed, > 0 */
  double efficiency;     /* (0, 1], both directions */
  double wheel_radius_m; /* > 0 */
} plant_scooter_drivetrain;

/* The motor's envelope: torque_max up to the corner speed power_max /
 * torque_max, then power_max / w, 0 beyond speed_max; the same envelope
 * limits generating torque. */
typedef struct {
  double torque_max_Nm, power_max_W, speed_max_rad_s; /* > 0 */
  double corner_speed_rad_s;                          /* power_max / torque_max */
} plant_scooter_motor;

/* Wheel tractive force (N, > 0 propels) at mean speed v (m/s), acceleration
 * a (m/s^2), road angle with sine sin_a and cosine cos_a. Rolling resistance
 * and drag act only while moving (v > 0): at rest the brakes hold the
 * scooter. */
static inline double plant_scooter_wheel_force_N(const plant_scooter_body *b, double v_mps, double a_mps2,
                                                 double sin_a, double cos_a) {
  const double inertia = b->mass_kg * a_mps2;
  const double grade = b->mass_kg * b->gravity_mps2 * sin_a;
  double v_kmh;
  if (!(v_mps > 0.0)) return inertia + grade;
  v_kmh = v_mps * 3.6;
  return inertia + b->road_load_A_N * cos_a + b->road_load_B_N_per_kmh2 * v_kmh * v_kmh + grade;
}

/* Motor speed (rad/s) at road speed v (m/s), and back. */
static inline double plant_scooter_motor_speed_rad_s(const plant_scooter_drivetrain *d, double v_mps) {
  return v_mps / d->wheel_radius_m * d->ratio;
}
static inline double plant_scooter_road_speed_mps(const plant_scooter_drivetrain *d, double w_rad_s) {
  return w_rad_s / d->ratio * d->wheel_radius_m;
}

/* Motor torque (N*m, > 0) that gives wheel force F > 0 in traction. */
static inline double plant_scooter_drive_torque_Nm(const plant_scooter_drivetrain *d, double force_N) {
  return force_N * d->wheel_radius_m / (d->ratio * d->efficiency);
}
/* Braking torque (N*m, magnitude >= 0) at the motor shaft for a wheel force
 * F < 0. */
static inline double plant_scooter_brake_torque_Nm(const plant_scooter_drivetrain *d, double force_N) {
  return -force_N * d->wheel_radius_m * d->efficiency / d->ratio;
}

/* Envelope torque (N*m, >= 0) at motor speed w (rad/s). */
static inline double plant_scooter_envelope_Nm(const plant_scooter_motor *m, double w_rad_s) {
  if (w_rad_s > m->speed_max_rad_s * (1.0 + 1e-12)) return 0.0;
  return w_rad_s <= m->corner_speed_rad_s ? m->torque_max_Nm : m->power_max_W / w_rad_s;
}

/* Electrical power (W, > 0) drawn to give shaft torque tau (N*m, > 0) at
 * speed w (rad/s) with motoring loss loss_W (W, >= 0, looked up in the loss
 * map at (w, tau)): plant_motor.h's P_dis = tau w + loss.
 *
 * The two traction-drive models of SPEC B.5 differ only in that loss: "map"
 * looks it up (and the generating loss while regenerating); "ideal" (the
 * paper's plant) is a lossless motor, loss 0 both ways, so that
 * P_m = tau w = P_wheel / eta_transmission exactly (paper: P_wheel /
 * (eta_g eta_b)) within the envelope. The callers pass
 * plant_scooter_drive_loss(ideal, lookup) (below). */
static inline double plant_scooter_drive_electrical_W(double tau_Nm, double w_rad_s, double loss_W) {
  return plant_motor_drive_power(tau_Nm, w_rad_s, loss_W);
}

/* The loss a caller passes to the kernels (W): 0 for the ideal drive, else
 * its loss-map lookup `looked_up`. */
static inline double plant_scooter_drive_loss(int ideal, double looked_up) { return ideal ? 0.0 : looked_up; }

/* What one step asks of the DC bus and where the wheel power goes (W). */
typedef struct {
  double motor_W;             /* electrical: > 0 drawn for traction, < 0 regeneration available */
  double regen_mech_W;        /* mechanical power into the motor for that full regeneration, >= 0 */
  double shaft_brake_W;       /* braking power at the motor shaft, >= 0 */
  double transmission_loss_W; /* >= 0 */
  double motor_drive_loss_W;  /* >= 0, when driving */
} plant_scooter_demand;

/* Traction: the motor gives tau (N*m) at w (rad/s) with motoring loss
 * loss_W (W, >= 0); the wheel receives wheel_delivered_W (the wheel power,
 * less what an envelope cap could not give). */
static inline plant_scooter_demand plant_scooter_traction(double tau_Nm, double w_rad_s, double loss_W,
                                                          double wheel_delivered_W) {
  plant_scooter_demand s = {0.0, 0.0, 0.0, 0.0, 0.0};
  const double shaft = tau_Nm * w_rad_s;
  s.transmission_loss_W = shaft - wheel_delivered_W;
  s.motor_W = plant_scooter_drive_electrical_W(tau_Nm, w_rad_s, loss_W);
  s.motor_drive_loss_W = s.motor_W - shaft;
  return s;
}

/* The generating torque of a braking step: the shaft's braking torque under
 * the envelope. Whether to regenerate at all (the motor's regen flag, w > 0)
 * is the caller's, who looks up the generating efficiency at this torque. */
static inline double plant_scooter_regen_torque_Nm(const plant_scooter_motor *m, double w_rad_s, double tau_brake_Nm) {
  const double env = plant_scooter_envelope_Nm(m, w_rad_s);
  return env < tau_brake_Nm ? env : tau_brake_Nm;
}

/* Braking with wheel power wheel_W < 0 and shaft braking torque tau_brake
 * (N*m) at w (rad/s): regenerates tau_gen with generating loss loss_W (W,
 * >= 0, looked up at (w, tau_gen)) when `regen` (else loss_W is ignored):
 * plant_motor.h's P_reg = tau w - loss. Where P_reg <= 0 (the loss is at
 * least the shaft power: regeneration would cost power) only the brakes act. */
static inline plant_scooter_demand plant_scooter_braking(double wheel_W, double tau_brake_Nm, double w_rad_s,
                                                         int regen, double tau_gen_Nm, double loss_W) {
  plant_scooter_demand s = {0.0, 0.0, 0.0, 0.0, 0.0};
  s.shaft_brake_W = tau_brake_Nm * w_rad_s;
  s.transmission_loss_W = -wheel_W - s.shaft_brake_W;
  if (regen) {
    const double p_reg = plant_motor_gen_power(tau_gen_Nm, w_rad_s, loss_W);
    if (p_reg > 0) {
      s.regen_mech_W = tau_gen_Nm * w_rad_s;
      s.motor_W = -p_reg;
    }
  }
  return s;
}

/* One step of the demand profile, the cycle from v0 to v1 (m/s) over dt_s
 * (s) on a road at angle alpha (sin_a, cos_a): the mean speed and the motor
 * speed there, the wheel's force and power, and for traction the torque the
 * wheel needs and the envelope's at that speed. */
typedef struct {
  double speed_mps;         /* V = (v0 + v1) / 2 */
  double motor_speed_rad_s; /* w at V */
  double force_N;           /* wheel tractive force (> 0 propels) */
  double wheel_W;           /* F V */
  double tau_Nm;            /* traction: the motor torque F needs (0 otherwise) */
  double tau_max_Nm;        /* traction: the envelope at w */
  int beyond_envelope;      /* traction needing more than the envelope (by 1e-9 relative) */
} plant_scooter_need;

static inline plant_scooter_need plant_scooter_need_at(const plant_scooter_body *b, const plant_scooter_drivetrain *d,
                                                       const plant_scooter_motor *m, double v0_mps, double v1_mps,
                                                       double dt_s, double sin_a, double cos_a) {
  plant_scooter_need n;
  n.speed_mps = 0.5 * (v0_mps + v1_mps);
  n.force_N = plant_scooter_wheel_force_N(b, n.speed_mps, (v1_mps - v0_mps) / dt_s, sin_a, cos_a);
  n.wheel_W = n.force_N * n.speed_mps;
  n.motor_speed_rad_s = plant_scooter_motor_speed_rad_s(d, n.speed_mps);
  n.tau_Nm = 0.0;
  n.tau_max_Nm = 0.0;
  n.beyond_envelope = 0;
  if (n.wheel_W > 0) {
    n.tau_Nm = plant_scooter_drive_torque_Nm(d, n.force_N);
    n.tau_max_Nm = plant_scooter_envelope_Nm(m, n.motor_speed_rad_s);
    n.beyond_envelope = n.tau_Nm > n.tau_max_Nm * (1 + 1e-9);
  }
  return n;
}

/* The motor's loss maps over (speed rad/s, torque N*m), W >= 0, and the
 * hints of their lookups (any value is safe). */
typedef struct {
  const plant_map *drive_loss_W, *gen_loss_W;
  int ideal; /* 1: the ideal drive, no loss (the maps are not read) */
  int regen; /* 1: the motor regenerates when braking */
  size_t h_speed, h_drive, h_gen;
} plant_scooter_losses;

/* What step `n` asks of the bus: traction with motor torque tau_Nm (the
 * need's, or the envelope's when the caller caps it) delivering
 * wheel_delivered_W; braking through the generator (regen on, w > 0) and the
 * friction brake; nothing when the wheel power is 0. */
static inline plant_scooter_demand plant_scooter_demand_at(const plant_scooter_need *n, double tau_Nm,
                                                           double wheel_delivered_W, const plant_scooter_drivetrain *d,
                                                           const plant_scooter_motor *m, plant_scooter_losses *l) {
  const double w = n->motor_speed_rad_s;
  plant_scooter_demand s = {0.0, 0.0, 0.0, 0.0, 0.0};
  if (n->wheel_W > 0) {
    const double loss = l->ideal ? 0.0 : plant_map_at_hint(l->drive_loss_W, w, tau_Nm, &l->h_speed, &l->h_drive);
    s = plant_scooter_traction(tau_Nm, w, loss, wheel_delivered_W);
  } else if (n->wheel_W < 0) {
    const double tau_brake = plant_scooter_brake_torque_Nm(d, n->force_N);
    const int regen = l->regen && w > 0;
    const double tau_gen = plant_scooter_regen_torque_Nm(m, w, tau_brake);
    const double loss = regen && !l->ideal ? plant_map_at_hint(l->gen_loss_W, w, tau_gen, &l->h_speed, &l->h_gen) : 0.0;
    s = plant_scooter_braking(n->wheel_W, tau_brake, w, regen, tau_gen, loss);
  }
  return s;
}

#endif /* PLANT_SCOOTER_H */
