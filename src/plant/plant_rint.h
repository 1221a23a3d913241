/* calforge plant kernels: the Rint battery (SPEC A.5, thesis eq 2.3), the one
 * solve of every simulator and optimiser.
 *
 * One sign convention: current I > 0 discharges, power P > 0 discharges
 * (P < 0 charges). A pack of open-circuit voltage V_oc (V, > 0) behind a
 * resistance R (ohm, >= 0; the cells' R_b plus, where the caller includes it,
 * the connection resistance) delivering P (W) at its far end satisfies
 *   P = V_oc I - R I^2,   so   I = (V_oc - sqrt(D)) / (2R),  D = V_oc^2 - 4 R P.
 * That form cancels at small P (V_oc - sqrt(D) loses the digits of a small
 * difference of two close numbers); every kernel here uses the equal
 *   I = 2P / (V_oc + sqrt(D))
 * which has no cancellation and no division by R (R = 0 gives I = P / V_oc).
 * D < 0 means P is more than the pack can give, P_max = V_oc^2 / (4R): the
 * pack delivers P_max at I = V_oc / (2R), the step is flagged, never NaN
 * (SPEC A.5).
 *
 * For the optimisers, the derivatives in P (the same D):
 *   dI/dP = 1 / sqrt(D),   d2I/dP2 = 2R / D^(3/2).
 * A charging optimiser that works with magnitudes (charge power P_c = -P,
 * charge current I_c = -I) gets I_c(P_c) = -I(-P_c), dI_c/dP_c = dI/dP at
 * P = -P_c and d2I_c/dP_c2 = -d2I/dP2: negation is exact in floating point,
 * so those are the same doubles as a solve written for charging.
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_RINT_H
#define PLANT_RINT_H

#include <math.h>

/* D = V_oc^2 - 4 R P (V^2): >= 0 iff P <= P_max. */
static inline double plant_rint_discriminant(double voc_V, double r_ohm, double p_W) {
  return voc_V * voc_V - 4.0 * r_ohm * p_W;
}

/* I (A) at power P (W) with D = plant_rint_discriminant(V_oc, R, P) >= 0. */
static inline double plant_rint_current_d(double voc_V, double p_W, double d_V2) {
  return 2.0 * p_W / (voc_V + sqrt(d_V2));
}

typedef struct {
  double current_A; /* > 0 discharge, < 0 charge */
  double power_W;   /* delivered: P, or P_max when limited */
  int power_limited; /* 1: P > P_max, P_max delivered */
} plant_rint_solution;

/* The current that delivers P (W) from V_oc (V) behind R (ohm); beyond P_max
 * it delivers P_max at V_oc / 2R and says so. The terminal voltage is
 * V_oc - I R (the caller's R; with a connection resistance outside the
 * cells, V_oc - I R_b at the cells). */
static inline plant_rint_solution plant_rint_solve(double voc_V, double r_ohm, double p_W) {
  plant_rint_solution s;
  const double d = plant_rint_discriminant(voc_V, r_ohm, p_W);
  if (d < 0.0) { /* more discharge power than the pack can give: deliver P_max */
    s.current_A = voc_V / (2.0 * r_ohm);
    s.power_W = voc_V * voc_V / (4.0 * r_ohm);
    s.power_limited = 1;
  } else {
    s.current_A = plant_rint_current_d(voc_V, p_W, d);
    s.power_W = p_W;
    s.power_limited = 0;
  }
  return s;
}

/* dI/dP (A/W) with D >= 0 at the point: 1 / sqrt(D); 0 at D = 0 and
 * beyond (P_max: the delivered power, hence I, no longer follows P). */
static inline double plant_rint_di_dp(double d_V2) {
  const double sq = d_V2 > 0.0 ? sqrt(d_V2) : 0.0;
  return sq > 0.0 ? 1.0 / sq : 0.0;
}

/* d2I/dP2 (A/W^2) with D > 0: 2R / D^(3/2). */
static inline double plant_rint_d2i_dp2(double r_ohm, double d_V2) {
  return 2.0 * r_ohm / (d_V2 * sqrt(d_V2));
}

/* The largest power (W) a pack delivers at its far end without breaking the
 * discharge-current limit i_max_A (A) or the minimum voltage at the cells
 * v_min_V (V, V_oc - I R_b >= V_min), through the cells' R_b (ohm) and a
 * connection resistance r_conn (ohm): P = V_oc I - I^2 (R_b + R_conn), which
 * rises with I up to V_oc / 2(R_b + R_conn). The drive controller enforces it
 * (SPEC A.5: the limits are the controllers', not the Rint model's). */
static inline double plant_rint_discharge_power_limit(double voc_V, double r_b_ohm, double r_conn_ohm, double v_min_V,
                                                       double i_max_A) {
  const double i_v = r_b_ohm > 0.0 ? (voc_V - v_min_V) / r_b_ohm : i_max_A;
  const double i_lim = i_v < i_max_A ? i_v : i_max_A;
  const double i = i_lim > 0.0 ? i_lim : 0.0;
  const double r_tot = r_b_ohm + r_conn_ohm;
  const double i_peak = r_tot > 0.0 ? voc_V / (2.0 * r_tot) : i;
  const double ii = i_peak < i ? i_peak : i;
  return voc_V * ii - ii * ii * r_tot;
}

#endif /* PLANT_RINT_H */
