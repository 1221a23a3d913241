/* calforge plant kernels: the scooter's DC bus over one step (SPEC B.2,
 * paper eqs 11-13) and the run that strings the steps together, for the C++
 * simulator (ems/simulator.cpp, with the DP and ECMS through its battery
 * limits) and calforge-rt's scooter mode (rt/rt_scooter_sim.c).
 *
 * Per step: generator command -> generator (plant_genset.h) -> bus balance
 * P_m = P_re + P_ba against the battery's power limits -> Rint current ->
 * SOC -> ledger (plant_scooter_ledger.h). Nothing is clipped silently:
 *   - demand above what battery and generator can give: unmet;
 *   - regeneration the battery cannot take (charge-current limit, SOC max):
 *     cut, the mechanical brakes take it;
 *   - generator output the bus cannot take even with regeneration cut (the
 *     generator lags its command): curtailed (its fuel is burned).
 * When the charge limit cuts regeneration, the motor's operating point is
 * scaled at the efficiency of the full regeneration point (documented
 * approximation; the energy account stays exact).
 *
 * Signs: current I > 0 and battery power P_ba > 0 discharge. SOC a fraction.
 * The lookups (V_oc over SOC, the fuel rate over the generator's output) are
 * the caller's, so each simulator keeps its own hinted search.
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_SCOOTER_BUS_H
#define PLANT_SCOOTER_BUS_H

#include <math.h>

#include "plant_genset.h"
#include "plant_inline.h"
#include "plant_rint.h"
#include "plant_scooter.h"
#include "plant_scooter_ledger.h"

/* For the loop that drives a plant_scooter_run: keep it in a function of its
 * own that reaches the run through a pointer. When the run is a local of the
 * function that holds the loop, GCC (12, -O3) scalarises the ledger's sums
 * and still stores every one of them back into the struct at each step: about
 * 30 instructions a step more (callgrind, bench_runtime / bench_ems). */
/* (PLANT_NOINLINE: plant_inline.h) */

/* The Rint battery of the scooter, with the step's constants. */
typedef struct {
  double r_ohm;                                         /* R_b, > 0, charge and discharge */
  double capacity_As;                                   /* 3600 Q, > 0 */
  double charge_current_max_A, discharge_current_max_A; /* > 0 */
  double soc_min, soc_max;                              /* fractions, min < max */
} plant_scooter_battery;

/* The battery's power limits (W, magnitudes >= 0) over a step from `soc`
 * with open-circuit voltage voc (V): the current is limited by the current
 * limits, by the charge between soc and the SOC bounds (cap_per_dt =
 * 3600 Q / dt, A) and, discharging, by the Rint maximum power voc^2 / 4R at
 * voc / 2R (half_inv_r = 1 / 2R). One formula for the simulator, DP and
 * ECMS, so their SOC trajectories agree bit for bit. */
typedef struct {
  double discharge_W, charge_W;
} plant_scooter_battery_limits;

static inline plant_scooter_battery_limits plant_scooter_limits(const plant_scooter_battery *b, double soc, double voc,
                                                                double cap_per_dt, double half_inv_r) {
  plant_scooter_battery_limits l;
  double i_dis = (soc - b->soc_min) * cap_per_dt, i_chg;
  i_dis = i_dis < 0 ? 0 : (i_dis > b->discharge_current_max_A ? b->discharge_current_max_A : i_dis);
  l.discharge_W =
      i_dis >= voc * half_inv_r ? voc * voc / (4.0 * b->r_ohm) : voc * i_dis - b->r_ohm * i_dis * i_dis;
  i_chg = (b->soc_max - soc) * cap_per_dt;
  i_chg = i_chg < 0 ? 0 : (i_chg > b->charge_current_max_A ? b->charge_current_max_A : i_chg);
  l.charge_W = voc * i_chg + b->r_ohm * i_chg * i_chg;
  return l;
}

/* The Rint current (A, > 0 discharge) for terminal power p_W (W) inside the
 * limits: plant_rint_solve, the cancellation-free solve (at the maximum
 * power, and beyond as a guard, voc / 2R). */
static inline double plant_scooter_rint_current(double voc, double r_ohm, double p_W) {
  return plant_rint_solve(voc, r_ohm, p_W).current_A;
}

/* One step's bus, as the trace records it. */
typedef struct {
  double drive_W;       /* electrical drawn for traction, >= 0 */
  double regen_W;       /* regeneration available, >= 0 */
  double regen_used_W;  /* regeneration the battery took */
  double regen_mech_used_W; /* its mechanical share (at the full point's efficiency) */
  double genset_W;      /* generator output */
  double battery_W;     /* P_ba, > 0 discharge */
  double unmet_W, regen_cut_W, curtailed_W; /* >= 0 */
  double current_A, terminal_V, voc_V;
  double fuel_rate_g_per_s;
  double soc;           /* after the step */
} plant_scooter_bus;

/* A run: constants, state and ledger. */
typedef struct {
  plant_genset genset;
  plant_scooter_battery battery;
  double dt_s, lag, inv_cap, cap_per_dt, half_inv_r;
  double soc_low, soc_high; /* the energy manager's window: time outside it is counted */
  int ideal_generator;      /* 1: plant_genset_ideal_step (the DP's generator) */
  double soc;               /* at the start of the next step */
  plant_genset_state gen;   /* output over the last step */
  plant_scooter_ledger ledger;
} plant_scooter_run;

static inline void plant_scooter_run_init(plant_scooter_run *r, const plant_genset *g, const plant_scooter_battery *b,
                                          double dt_s, double soc_low, double soc_high, int ideal_generator,
                                          double soc0) {
  r->genset = *g;
  r->battery = *b;
  r->dt_s = dt_s;
  r->lag = plant_genset_lag_factor(g->time_constant_s, dt_s);
  r->inv_cap = dt_s / b->capacity_As;
  r->cap_per_dt = b->capacity_As / dt_s;
  r->half_inv_r = 0.5 / b->r_ohm;
  r->soc_low = soc_low;
  r->soc_high = soc_high;
  r->ideal_generator = ideal_generator;
  r->soc = soc0;
  r->gen.on = 0;
  r->gen.power_W = 0.0;
  plant_scooter_ledger_init(&r->ledger, soc0);
}

/* First half of a step: the generator follows the command; starts and the
 * output's rate go to the ledger. Returns the new output (also r->gen). */
static inline plant_genset_state plant_scooter_run_genset(plant_scooter_run *r, int cmd_on, double cmd_W) {
  plant_scooter_ledger *l = &r->ledger;
  const plant_genset_state next = r->ideal_generator ? plant_genset_ideal_step(&r->genset, cmd_on, cmd_W)
                                                     : plant_genset_step(&r->genset, r->gen, cmd_on, cmd_W, r->dt_s,
                                                                         r->lag);
  if (next.on && !r->gen.on) {
    ++l->genset_starts;
    l->fuel_start_g += r->genset.start_fuel_g;
  }
  if (next.on && r->gen.on) {
    l->rate_sum_W += fabs(next.power_W - r->gen.power_W); /* W per step; / dt at the end */
    ++l->rate_n;
  }
  r->gen = next;
  return next;
}

/* Second half: the bus balance with the demand d (and the step's wheel
 * power wheel_W), V_oc at the step's starting SOC (voc) and the generator's
 * fuel rate at its output (fuel_rate, 0 when off); SOC moves, the ledger
 * adds the step (d by value: the compiler keeps its fields in registers). *out (may be NULL) gets the step's values. */
static inline void plant_scooter_run_bus(plant_scooter_run *r, plant_scooter_demand d, double wheel_W,
                                         double voc, double fuel_rate, plant_scooter_bus *out) {
  const plant_scooter_battery *b = &r->battery;
  plant_scooter_ledger *l = &r->ledger;
  const double p_re = r->gen.power_W, dt = r->dt_s;
  const double p_drive = d.motor_W > 0 ? d.motor_W : 0.0;
  const double regen = d.motor_W < 0 ? -d.motor_W : 0.0;
  double p_ba = p_drive - regen - p_re;
  double unmet = 0, curtailed = 0, cut = 0, soc = r->soc;
  const plant_scooter_battery_limits lim = plant_scooter_limits(b, soc, voc, r->cap_per_dt, r->half_inv_r);
  if (p_ba > lim.discharge_W) {
    unmet = p_ba - lim.discharge_W;
    p_ba = lim.discharge_W;
    ++l->unmet_steps;
  } else if (p_ba < -lim.charge_W) {
    double excess = -lim.charge_W - p_ba;
    cut = excess < regen ? excess : regen;
    excess -= cut;
    if (cut > 0) ++l->regen_cut_steps;
    if (excess > 0) {
      curtailed = excess;
      ++l->curtailed_steps;
    }
    p_ba = -lim.charge_W;
  }
  {
    const double regen_used = regen - cut;
    const double mech_used = regen > 0 ? d.regen_mech_W * (regen_used / regen) : 0.0;
    const double i = plant_scooter_rint_current(voc, b->r_ohm, p_ba);
    const double terminal_V = voc - b->r_ohm * i;
    l->fuel_run_g += fuel_rate * dt;
    soc -= i * r->inv_cap;
    /* Rounding guard only: at a limit the current was chosen to land SOC
     * exactly on soc_min / soc_max; the Rint form can overshoot by an ulp. */
    soc = soc < b->soc_min ? b->soc_min : (soc > b->soc_max ? b->soc_max : soc);
    r->soc = soc;

    l->wheel_traction_J += (wheel_W > 0 ? wheel_W : 0.0);
    l->wheel_braking_J += (wheel_W < 0 ? -wheel_W : 0.0);
    l->transmission_loss_J += d.transmission_loss_W;
    l->motor_loss_J += (d.motor_drive_loss_W + (mech_used - regen_used));
    l->brake_J += (d.shaft_brake_W - mech_used);
    l->motor_drive_J += p_drive;
    l->motor_regen_J += regen_used;
    l->regen_cut_J += cut;
    l->battery_chemical_J += voc * i;
    l->battery_terminal_J += terminal_V * i;
    l->battery_loss_J += i * i * b->r_ohm;
    l->genset_electrical_J += (p_re - curtailed);
    l->genset_curtailed_J += curtailed;
    l->genset_shaft_J += p_re / r->genset.efficiency;
    l->unmet_J += unmet;

    plant_moments_add(&l->soc_stats, soc);
    l->soc_min = soc < l->soc_min ? soc : l->soc_min;
    l->soc_max = soc > l->soc_max ? soc : l->soc_max;
    if (soc < r->soc_low || soc > r->soc_high) l->time_outside_window_s += dt;
    l->current_min_A = l->steps == 0 || i < l->current_min_A ? i : l->current_min_A;
    l->current_max_A = l->steps == 0 || i > l->current_max_A ? i : l->current_max_A;
    l->current_sq_sum += i * i;
    if (p_ba > l->battery_power_max_W) l->battery_power_max_W = p_ba;
    if (r->gen.on) {
      plant_moments_add(&l->gen_stats, p_re);
      l->genset_on_time_s += dt;
    }
    ++l->steps;
    if (out) {
      out->drive_W = p_drive;
      out->regen_W = regen;
      out->regen_used_W = regen_used;
      out->regen_mech_used_W = mech_used;
      out->genset_W = p_re;
      out->battery_W = p_ba;
      out->unmet_W = unmet;
      out->regen_cut_W = cut;
      out->curtailed_W = curtailed;
      out->current_A = i;
      out->terminal_V = terminal_V;
      out->voc_V = voc;
      out->fuel_rate_g_per_s = fuel_rate;
      out->soc = soc;
    }
  }
}

#endif /* PLANT_SCOOTER_BUS_H */
