/* calforge plant kernels: motor + inverter power conversions (SPEC A.4, B.5).
 * Torques are MAGNITUDES (N*m, >= 0), speeds in rad/s, powers in W at the
 * inverter's DC side.
 *
 * Motor maps are LOSS maps (SPEC B.5): the caller looks up the electrical
 * loss P_loss(w, tau) (W, >= 0) in its loss map (models/motor.hpp builds it
 * from the published efficiency map) and the kernels give
 *
 *   driving:     P_dis = tau w + P_loss_drive(w, tau)   (thesis eq 3.11 in loss form)
 *   generating:  P_reg = tau w - P_loss_gen(w, tau)     (thesis eq 3.10 in loss form)
 *
 * and the efficiencies derived from them. The loss, not the efficiency, is
 * what is interpolated between the map's nodes.
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_MOTOR_H
#define PLANT_MOTOR_H

/* Whether the motor draws power to drive: tau > 0 and w > 0 (else the
 * inverter is off, P_dis = 0, and the loss need not be looked up). */
static inline int plant_motor_drives(double tau_Nm, double w_rad_s) { return tau_Nm > 0.0 && w_rad_s > 0.0; }

/* P_dis (W, >= 0) at torque tau, speed w and motoring loss loss_W (>= 0). */
static inline double plant_motor_drive_power(double tau_Nm, double w_rad_s, double loss_W) {
  return tau_Nm * w_rad_s + loss_W;
}

/* P_reg (W, > 0 into the DC bus; < 0 where the loss exceeds the shaft power,
 * i.e. generating would cost power) at torque tau, speed w and generating
 * loss loss_W (>= 0); 0 at tau = 0 or w = 0. */
static inline double plant_motor_gen_power(double tau_Nm, double w_rad_s, double loss_W) {
  /* No braking torque or no speed: the inverter is off and no loss is paid
   * electrically (as on the driving side, plant_motor_drives). */
  if (!(tau_Nm > 0.0 && w_rad_s > 0.0)) return 0.0;
  return tau_Nm * w_rad_s - loss_W;
}

/* Motoring efficiency (mechanical out / electrical in) derived from the loss:
 * tau w / (tau w + loss), in (0, 1] for tau > 0, w > 0 and loss >= 0 (the
 * only arguments it is defined for: at tau w = 0 there is no output). */
static inline double plant_motor_drive_efficiency(double tau_Nm, double w_rad_s, double loss_W) {
  const double p = tau_Nm * w_rad_s;
  return p / (p + loss_W);
}

/* Generating efficiency (electrical out / mechanical in) derived from the
 * loss: 1 - loss / (tau w), <= 1; <= 0 where the loss is at least the shaft
 * power (tau > 0, w > 0). */
static inline double plant_motor_gen_efficiency(double tau_Nm, double w_rad_s, double loss_W) {
  return 1.0 - loss_W / (tau_Nm * w_rad_s);
}

#endif /* PLANT_MOTOR_H */
