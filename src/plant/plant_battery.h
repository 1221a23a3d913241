/* calforge plant kernels: one step of the EV's battery (SPEC A.5) behind the
 * inverter. The inverter's DC power P_e (W, > 0 discharging) flows through
 * the connection resistance R_conn into the Rint pack (plant_rint.h):
 *   I = rint(V_oc, R_b + R_conn, P_e),  V_b = V_oc - I R_b,
 *   dSOC/dt = -I eta_b / (3600 Q)   (eta_b on charge only)
 * with R_b = R_chg when charging (P_e < 0), R_dis otherwise (the caller looks
 * both up at the step's SOC). Demands beyond P_max = V_oc^2 / 4(R_b + R_conn)
 * are delivered at P_max and flagged.
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_BATTERY_H
#define PLANT_BATTERY_H

#include "plant_rint.h"

typedef struct {
  double current_A;         /* > 0 discharging */
  double voc_V;
  double r_ohm;             /* R_b used (R_chg or R_dis), without R_conn */
  double terminal_V;        /* V_b = V_oc - I R_b */
  double p_bus_W;           /* delivered at the inverter's DC side (= demand unless limited) */
  double p_terminal_W;      /* V_b I */
  double p_chemical_W;      /* V_oc I: drawn from the cells' EMF */
  double loss_internal_W;   /* I^2 R_b */
  double loss_connection_W; /* I^2 R_conn */
  double p_stored_W;        /* -V_oc I eta (charge) or -V_oc I (discharge): change of stored energy */
  double soc_end;           /* fraction */
  int power_limited;
} plant_battery_step;

/* One step of dt_s (s) at SOC `soc` (fraction) with demand p_bus_W (W, > 0
 * discharging): V_oc (V) and R_b (ohm) at this SOC for the demand's sign,
 * R_conn (ohm), coulombic efficiency eta_c (on charge), capacity (Ah, > 0). */
static inline plant_battery_step plant_battery_step_at(double voc_V, double r_b_ohm, double r_conn_ohm, double eta_c,
                                                       double capacity_Ah, double soc, double p_bus_W, double dt_s) {
  plant_battery_step b;
  const plant_rint_solution s = plant_rint_solve(voc_V, r_b_ohm + r_conn_ohm, p_bus_W);
  const double eta = s.current_A < 0.0 ? eta_c : 1.0;
  b.voc_V = voc_V;
  b.r_ohm = r_b_ohm;
  b.current_A = s.current_A;
  b.power_limited = s.power_limited;
  b.p_bus_W = s.power_W;
  b.terminal_V = voc_V - s.current_A * r_b_ohm;
  b.p_terminal_W = b.terminal_V * s.current_A;
  b.p_chemical_W = voc_V * s.current_A;
  b.loss_internal_W = s.current_A * s.current_A * r_b_ohm;
  b.loss_connection_W = s.current_A * s.current_A * r_conn_ohm;
  b.p_stored_W = -b.p_chemical_W * eta;
  /* dt / 3600 Q is loop-invariant: written so that the compiler hoists it. */
  b.soc_end = soc - s.current_A * eta * (dt_s / (3600.0 * capacity_Ah));
  return b;
}

#endif /* PLANT_BATTERY_H */
