/* calforge plant kernels: the lumped thermal model of a battery pack
 * (issue 21). The pack is one body of heat capacity C (J/K) at temperature T
 * (C), heated by the cells' Joule loss Q (W, the I^2 R_b of the battery step:
 * the connection resistance sits outside the pack) and cooled to the ambient
 * air T_a through a conductance G (W/K) that depends on whether the cooling
 * fan runs:
 *   C dT/dt = Q - G (T - T_a),   G = G_on if T >= T_fan else G_off.
 * The data has no entropic coefficient (dV_oc/dT measured at constant SOC),
 * so there is no reversible heat term.
 *
 * One step of dt holds Q and the fan state of its start (the fan is switched
 * by the controller at its sample instants). Over the step the equation is
 * linear with constant coefficients, so the step is its exact solution, not
 * an Euler step: with x = G dt / C and T_inf = T_a + Q / G,
 *   T(dt) = T_inf + (T - T_inf) e^-x,
 * and the heat that leaves to the air over the step is the integral of
 * G (T(t) - T_a), which for that solution is exactly Q dt - C (T(dt) - T).
 * 1 - e^-x is evaluated as -expm1(-x): no cancellation at small x (an EV pack
 * has C / G of hours, x ~ 1e-6 per step). G = 0 (an insulated pack) gives
 * T(dt) = T + Q dt / C.
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_BATTERY_THERMAL_H
#define PLANT_BATTERY_THERMAL_H

#include <math.h>

typedef struct {
  double heat_capacity_J_per_K;       /* C > 0 */
  double conductance_fan_off_W_per_K; /* G_off >= 0: natural convection through the case */
  double conductance_fan_on_W_per_K;  /* G_on >= 0: forced air through the case */
  double fan_on_C;                    /* T_fan: the fan runs at T >= T_fan */
  double ambient_C;                   /* T_a: the air around and into the pack */
} plant_pack_thermal;

typedef struct {
  double temperature_end_C; /* T at the end of the step */
  double heat_stored_J;     /* C (T_end - T): into the pack's heat capacity */
  double heat_out_J;        /* to the ambient air over the step (< 0 when the air warms the pack) */
  int fan_on;               /* 1: the step ran with the fan */
} plant_pack_thermal_step;

/* One step of dt_s (s > 0) from temperature t_C (C) with Joule heat q_W (W). */
static inline plant_pack_thermal_step plant_pack_thermal_step_at(const plant_pack_thermal *p, double t_C, double q_W,
                                                                 double dt_s) {
  plant_pack_thermal_step s;
  const double c = p->heat_capacity_J_per_K;
  double dT;
  s.fan_on = t_C >= p->fan_on_C ? 1 : 0;
  {
    const double g = s.fan_on ? p->conductance_fan_on_W_per_K : p->conductance_fan_off_W_per_K;
    if (g > 0.0) {
      const double t_inf = p->ambient_C + q_W / g;
      dT = (t_inf - t_C) * -expm1(-g * dt_s / c);
    } else {
      dT = q_W * dt_s / c;
    }
  }
  s.temperature_end_C = t_C + dT;
  s.heat_stored_J = c * dT;
  s.heat_out_J = q_W * dt_s - s.heat_stored_J;
  return s;
}

/* The run's heat balance: |Q_joule - Q_stored - Q_out| / the largest of the
 * three (J), 0 when all are 0. */
static inline double plant_pack_thermal_balance_rel_error(double joule_J, double stored_J, double out_J) {
  const double a = fabs(joule_J), b = fabs(stored_J), c = fabs(out_J);
  const double largest = a > b ? (a > c ? a : c) : (b > c ? b : c);
  return largest > 0.0 ? fabs(joule_J - stored_J - out_J) / largest : 0.0;
}

#endif /* PLANT_BATTERY_THERMAL_H */
