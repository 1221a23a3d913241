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

#include <stddef.h>

#include "plant_interp.h"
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

/* A pack whose temperature moves (issue 21): its Rint data at the cell
 * data's temperature columns t[0..nt-1] (strictly increasing, nt >= 1) over
 * the SOC axis soc[0..ns-1] (ns >= 2): maps z[i*ns + j] at (t_i, soc_j) of
 * V_oc (V), R_dis and R_chg (ohm), curves over t of the capacity (Ah) and
 * the coulombic efficiency. The C++ model (models/battery_thermal.hpp) and
 * calforge-rt point this at their arrays. */
typedef struct {
  const double *t_C;
  size_t nt;
  const double *soc;
  size_t ns;
  const double *voc_V, *r_dis_ohm, *r_chg_ohm; /* nt x ns */
  const double *capacity_Ah, *coulombic_eff;   /* nt */
} plant_pack_columns;

typedef struct {
  double voc_V, r_dis_ohm, r_chg_ohm, capacity_Ah, coulombic_eff;
  int outside_data; /* t_C outside the columns: held at the end column */
} plant_pack_state;

/* The pack at temperature t_C (C) and SOC (fraction): bilinear (along SOC
 * in each column, then between the columns), clamped at the ends. */
static inline plant_pack_state plant_pack_state_at(const plant_pack_columns *p, double t_C, double soc) {
  const size_t next_t = p->nt > 1 ? p->ns : 0;
  const plant_cell ct = plant_locate(p->t_C, p->nt, t_C);
  const plant_cell cs = plant_locate(p->soc, p->ns, soc);
  plant_pack_state s;
  s.voc_V = plant_map_value(p->voc_V, p->ns, next_t, 1, ct, cs);
  s.r_dis_ohm = plant_map_value(p->r_dis_ohm, p->ns, next_t, 1, ct, cs);
  s.r_chg_ohm = plant_map_value(p->r_chg_ohm, p->ns, next_t, 1, ct, cs);
  s.capacity_Ah = plant_curve_value(p->capacity_Ah, p->nt > 1 ? 1 : 0, ct);
  s.coulombic_eff = plant_curve_value(p->coulombic_eff, p->nt > 1 ? 1 : 0, ct);
  s.outside_data = !(t_C >= p->t_C[0] && t_C <= p->t_C[p->nt - 1]);
  return s;
}

/* A lower bound (W) of the discharge power limit at every temperature and
 * SOC: per column the limit at its lowest V_oc and highest R_dis
 * (interpolated values lie within the nodes', and the limit falls with
 * lower V_oc and higher R), the least of them. R_conn, V_min, I_max: the
 * pack's. Below it the simulators skip the limit's lookups. */
static inline double plant_pack_discharge_power_floor_W(const plant_pack_columns *p, double r_conn_ohm,
                                                        double v_min_V, double i_max_A) {
  double floor_W = 0.0;
  size_t i, j;
  for (i = 0; i < p->nt; ++i) {
    const double *voc = p->voc_V + i * p->ns, *r = p->r_dis_ohm + i * p->ns;
    double voc_min = voc[0], r_max = r[0], lim;
    for (j = 1; j < p->ns; ++j) {
      voc_min = voc[j] < voc_min ? voc[j] : voc_min;
      r_max = r[j] > r_max ? r[j] : r_max;
    }
    lim = plant_rint_discharge_power_limit(voc_min, r_max, r_conn_ohm, v_min_V, i_max_A);
    floor_W = i == 0 || lim < floor_W ? lim : floor_W;
  }
  return floor_W;
}

#endif /* PLANT_BATTERY_H */
