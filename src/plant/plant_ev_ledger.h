/* calforge plant kernels: the energy ledger of one EV run (SPEC A.7), built
 * from the very step quantities that drive the dynamics, so its balances
 * close by construction:
 *
 *   wheel:      W_traction = dE_kin + E_roll + E_aero + E_grade
 *                            + E_brake,friction + E_brake,regen(wheel)
 *   powertrain: E_chemical + E_unmet = dE_kin + E_roll + E_aero + E_grade
 *                            + E_brake,friction + drivetrain loss
 *                            + motor/inverter loss + I^2 R_b + I^2 R_conn
 * Every work is F V_mean dt of the step (plant_road.h); E_chemical = Int V_oc
 * I dt is what the cells' EMF gives (net); E_unmet the demand beyond P_max.
 *
 * A run accumulates power sums (W; every step has the same dt, so the ledger
 * is the sums times dt, formed once at the end). The battery sums are split
 * by the sign of the current: with V_oc > 0 the chemical, terminal and bus
 * powers share it (V_b > V_oc / 2 > 0 on discharge), so one split serves all.
 *
 * Plain C99 (static inline, also valid C++), no heap. Energies in J.
 */
#ifndef PLANT_EV_LEDGER_H
#define PLANT_EV_LEDGER_H

#include <math.h>
#include <stddef.h>

#include "plant_battery.h"
#include "plant_road.h"

typedef struct {
  double distance_mps; /* Sum V_mean */
  double traction_W, roll_W, aero_W, grade_W, friction_W, regen_wheel_W; /* Sum F V_mean */
  double shaft_drive_W, shaft_regen_W;                                    /* Sum tau w_mean */
  double dis_W, reg_W;                                                    /* Sum P_dis, Sum P_reg */
  double bus_out_W, bus_in_W;   /* delivered inverter DC power, I >= 0 / I < 0 (signed) */
  double chem_out_W, chem_in_W; /* V_oc I (signed) */
  double i2r_W, i2r_in_W;       /* I^2 R_b, all steps and charging steps */
  double i2_A2;                 /* Sum I^2 (the connection loss is R_conn Sum I^2) */
  double unmet_W;               /* demand beyond P_max */
  size_t flagged_steps;
} plant_ev_sums;

/* Everything one step did (forces already averaged over the step, N). */
typedef struct {
  double speed_mean_mps;
  double drive_N, friction_N, regen_N;
  double roll_N, aero_N, grade_N;
  double motor_speed_mean_rad_s;
  double drive_torque_Nm; /* >= 0 */
  double regen_torque_Nm; /* >= 0 (magnitude) */
  double p_dis_W;         /* electrical into the inverter while driving */
  double p_reg_W;         /* electrical out of the inverter while regenerating */
  plant_battery_step battery; /* at P_e = p_dis - p_reg */
} plant_ev_step;

/* The step quantities of a longitudinal step `ls`, the motor's torques (N*m)
 * at the mean motor speed (rad/s), its electrical powers (W) and the battery
 * step: what a simulator hands the ledger. */
static inline plant_ev_step plant_ev_step_of(const plant_longitudinal *ls, double w_mean_rad_s, double drive_torque_Nm,
                                             double regen_torque_Nm, double p_dis_W, double p_reg_W,
                                             const plant_battery_step *b) {
  plant_ev_step q;
  q.speed_mean_mps = ls->speed_mean_mps;
  q.drive_N = ls->drive_N;
  q.friction_N = ls->friction_N;
  q.regen_N = ls->regen_N;
  q.roll_N = ls->road.roll_N;
  q.aero_N = ls->road.aero_N;
  q.grade_N = ls->road.grade_N;
  q.motor_speed_mean_rad_s = w_mean_rad_s;
  q.drive_torque_Nm = drive_torque_Nm;
  q.regen_torque_Nm = regen_torque_Nm;
  q.p_dis_W = p_dis_W;
  q.p_reg_W = p_reg_W;
  q.battery = *b;
  return q;
}

static inline void plant_ev_sums_add(plant_ev_sums *s, const plant_ev_step *q) {
  const double vm = q->speed_mean_mps;
  const plant_battery_step *b = &q->battery;
  const double i2 = b->current_A * b->current_A;
  const double i2r = i2 * b->r_ohm;
  s->distance_mps += vm;
  s->traction_W += q->drive_N * vm;
  s->roll_W += q->roll_N * vm;
  s->aero_W += q->aero_N * vm;
  s->grade_W += q->grade_N * vm;
  s->friction_W += q->friction_N * vm;
  s->regen_wheel_W += q->regen_N * vm;
  s->shaft_drive_W += q->drive_torque_Nm * q->motor_speed_mean_rad_s;
  s->shaft_regen_W += q->regen_torque_Nm * q->motor_speed_mean_rad_s;
  s->dis_W += q->p_dis_W;
  s->reg_W += q->p_reg_W;
  s->i2_A2 += i2;
  s->i2r_W += i2r;
  if (b->current_A >= 0.0) {
    s->bus_out_W += b->p_bus_W;
    s->chem_out_W += b->p_chemical_W;
  } else {
    s->bus_in_W += b->p_bus_W;
    s->chem_in_W += b->p_chemical_W;
    s->i2r_in_W += i2r;
  }
  if (b->power_limited) {
    s->unmet_W += (q->p_dis_W - q->p_reg_W) - b->p_bus_W;
    ++s->flagged_steps;
  }
}

typedef struct {
  /* at the wheels */
  double e_traction_J; /* Int F_drv V dt */
  double e_roll_J, e_aero_J;
  double e_grade_J; /* signed (> 0 climbing) */
  double e_brake_friction_J;
  double e_brake_regen_wheel_J; /* Int F_brk,reg V dt */
  double e_kin_start_J, e_kin_end_J; /* 1/2 m_eq V^2 at the start and end of the run (the caller's) */
  /* drivetrain and motor */
  double e_shaft_drive_J, e_shaft_regen_J; /* Int tau w dt */
  double e_drivetrain_loss_J;
  double e_motor_loss_J; /* motor + inverter */
  double e_dis_J;        /* E_dis = Int P_dis dt */
  double e_reg_J;        /* E_reg = Int P_reg dt */
  /* battery */
  double e_bus_out_J, e_bus_in_J;         /* inverter DC side, delivered, out of / into the pack */
  double e_battery_out_J, e_battery_in_J; /* at the terminals (V_b I); in >= 0 */
  double e_i2r_loss_J;                    /* I^2 R_b */
  double e_connection_loss_J;             /* I^2 R_conn */
  double e_chemical_J;       /* Int V_oc I dt, net (> 0: the cells gave energy) */
  double e_stored_change_J;  /* Int -V_oc I eta dt */
  double e_coulombic_loss_J; /* V_oc |I| (1 - eta_b) while charging */
  double e_unmet_J;          /* demand beyond P_max, not delivered */
  size_t flagged_steps;
} plant_ev_ledger;

/* The ledger of steps of dt_s (s) with sums S; R_conn (ohm) and the
 * coulombic efficiency eta_c are the pack's. Leaves e_kin_* at 0. */
static inline plant_ev_ledger plant_ev_ledger_of(const plant_ev_sums *S, double dt_s, double r_conn_ohm,
                                                 double eta_c) {
  plant_ev_ledger L;
  const double dt = dt_s;
  L.e_traction_J = S->traction_W * dt;
  L.e_roll_J = S->roll_W * dt;
  L.e_aero_J = S->aero_W * dt;
  L.e_grade_J = S->grade_W * dt;
  L.e_brake_friction_J = S->friction_W * dt;
  L.e_brake_regen_wheel_J = S->regen_wheel_W * dt;
  L.e_kin_start_J = 0.0;
  L.e_kin_end_J = 0.0;
  L.e_shaft_drive_J = S->shaft_drive_W * dt;
  L.e_shaft_regen_J = S->shaft_regen_W * dt;
  L.e_drivetrain_loss_J = (S->shaft_drive_W - S->traction_W + S->regen_wheel_W - S->shaft_regen_W) * dt;
  L.e_dis_J = S->dis_W * dt;
  L.e_reg_J = S->reg_W * dt;
  L.e_motor_loss_J = (S->dis_W - S->shaft_drive_W + S->shaft_regen_W - S->reg_W) * dt;
  L.e_bus_out_J = S->bus_out_W * dt;
  L.e_bus_in_J = -S->bus_in_W * dt;
  /* terminal power V_b I = V_oc I - I^2 R_b */
  L.e_battery_out_J = (S->chem_out_W - (S->i2r_W - S->i2r_in_W)) * dt;
  L.e_battery_in_J = -(S->chem_in_W - S->i2r_in_W) * dt;
  L.e_i2r_loss_J = S->i2r_W * dt;
  L.e_connection_loss_J = r_conn_ohm * S->i2_A2 * dt;
  L.e_chemical_J = (S->chem_out_W + S->chem_in_W) * dt;
  /* stored energy changes by -V_oc I, times eta_c on charge (SPEC A.5) */
  L.e_stored_change_J = -(S->chem_out_W + eta_c * S->chem_in_W) * dt;
  L.e_coulombic_loss_J = -(1.0 - eta_c) * S->chem_in_W * dt;
  L.e_unmet_J = S->unmet_W * dt;
  L.flagged_steps = S->flagged_steps;
  return L;
}

/* ERR = E_reg / E_dis, % (thesis eq 2.21); 0 when nothing was driven. */
static inline double plant_ev_err_pct(const plant_ev_ledger *l) {
  return l->e_dis_J > 0.0 ? 100.0 * l->e_reg_J / l->e_dis_J : 0.0;
}

/* A balance lhs = Sum terms: the sides (J), the largest term and |lhs - rhs|
 * / largest term (0 when every term is 0). */
typedef struct {
  double lhs_J, rhs_J, largest_term_J, rel_error;
} plant_balance;

static inline plant_balance plant_balance_of(double lhs_J, const double *terms_J, size_t n) {
  plant_balance b;
  size_t i;
  b.lhs_J = lhs_J;
  b.rhs_J = 0.0;
  b.largest_term_J = fabs(lhs_J);
  for (i = 0; i < n; ++i) {
    const double a = fabs(terms_J[i]);
    b.rhs_J += terms_J[i];
    if (b.largest_term_J < a) b.largest_term_J = a;
  }
  b.rel_error = b.largest_term_J > 0.0 ? fabs(b.lhs_J - b.rhs_J) / b.largest_term_J : 0.0;
  return b;
}

/* SPEC A.7's wheel balance. */
static inline plant_balance plant_ev_wheel_balance(const plant_ev_ledger *l) {
  const double t[6] = {l->e_kin_end_J - l->e_kin_start_J, l->e_roll_J, l->e_aero_J, l->e_grade_J,
                       l->e_brake_friction_J, l->e_brake_regen_wheel_J};
  return plant_balance_of(l->e_traction_J, t, 6);
}

/* From the cells' EMF to the road. */
static inline plant_balance plant_ev_powertrain_balance(const plant_ev_ledger *l) {
  const double t[9] = {l->e_kin_end_J - l->e_kin_start_J, l->e_roll_J, l->e_aero_J, l->e_grade_J,
                       l->e_brake_friction_J, l->e_drivetrain_loss_J, l->e_motor_loss_J, l->e_i2r_loss_J,
                       l->e_connection_loss_J};
  return plant_balance_of(l->e_chemical_J + l->e_unmet_J, t, 9);
}

#endif /* PLANT_EV_LEDGER_H */
