/* calforge plant kernels: motor + inverter power conversions (SPEC A.4).
 * Torques are MAGNITUDES (N*m, >= 0), speeds in rad/s, powers in W at the
 * inverter's DC side; the efficiencies come from the caller's maps.
 *
 *   driving:     P_dis = tau w / eta_drive(w, tau)   (thesis eq 3.11)
 *   generating:  P_reg = tau w eta_gen(w, tau)       (thesis eq 3.10)
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_MOTOR_H
#define PLANT_MOTOR_H

/* Whether the motor draws power to drive: tau > 0 and w > 0 (else P_dis = 0
 * and the efficiency need not be looked up). */
static inline int plant_motor_drives(double tau_Nm, double w_rad_s) { return tau_Nm > 0.0 && w_rad_s > 0.0; }

/* P_dis (W) at torque tau, speed w and motoring efficiency eta (0, 1]. */
static inline double plant_motor_drive_power(double tau_Nm, double w_rad_s, double eta_drive) {
  return tau_Nm * w_rad_s / eta_drive;
}

/* P_reg (W, > 0 into the DC bus) at torque tau, speed w and generating
 * efficiency eta_gen (electrical out / mechanical in). */
static inline double plant_motor_gen_power(double tau_Nm, double w_rad_s, double eta_gen) {
  return tau_Nm * w_rad_s * eta_gen;
}

#endif /* PLANT_MOTOR_H */
