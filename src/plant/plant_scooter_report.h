/* What a scooter run reports, once for both simulators: the result of a run
 * as `calforge ems simulate` (ems/simulator.hpp EmsResult, which is this
 * struct with the strategy's and the cycle's names) and calforge-rt's
 * scooter mode (rt/rt_scooter.h) hold it, filled from the finished bus ledger
 * by one function, and the JSON fields both print (ems/report.cpp
 * ems_run_json, rt/rt_report.c), named once.
 *
 * PLANT_SCOOTER_REPORT_FIELDS(X, R) calls X(key, kind, value) once per key
 * in order, R an lvalue plant_scooter_report, kind NUM or INT (plant_report.h). The run's "strategy" and "cycle" (strings) come before them.
 *
 * Units: SI (J, W, A, s, g) and SOC as a fraction in the struct; the JSON
 * keys say theirs (kWh, kW, %).
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_SCOOTER_REPORT_H
#define PLANT_SCOOTER_REPORT_H

#include "plant_report.h"
#include "plant_scooter_ledger.h"

/* The run's energy account, J over the run (the ledger's sums, scaled). */
typedef struct {
  double wheel_traction_J, wheel_braking_J;           /* positive / negative wheel work (magnitudes) */
  double transmission_loss_J, motor_loss_J, brake_J;  /* brake: the mechanical brakes at the shaft */
  double motor_drive_J, motor_regen_J;                /* electrical into / out of the drive (regen as used) */
  double regen_cut_J;                                 /* regeneration cut by the battery's charge limit */
  double battery_chemical_J, battery_terminal_J;      /* sum V_oc I dt, sum V I dt (net out) */
  double battery_loss_J;                              /* sum I^2 R dt */
  double genset_electrical_J, genset_curtailed_J;     /* delivered to the bus / not taken */
  double genset_shaft_J;                              /* engine output along the line */
  double unmet_J;
  double envelope_shortfall_J; /* wheel work beyond the motor's envelope (a capped profile's; else 0) */
} plant_scooter_energy;

typedef struct {
  int repeat;                                      /* copies of the cycle */
  double grade_pct, dt_s, duration_s, distance_m; /* %, s, s, m */
  double fuel_g, fuel_start_g, fuel_soc_corrected_g;
  double soc_start, soc_end, soc_mean, soc_std, soc_min, soc_max; /* fractions */
  double battery_current_min_A, battery_current_max_A, battery_current_rms_A; /* > 0 discharge */
  double battery_power_max_W;
  double genset_power_std_W, genset_power_rate_mean_W_per_s, genset_on_time_s;
  int genset_starts;
  double bsfc_mean_g_per_kWh; /* running fuel / shaft energy (0 if it never ran) */
  int unmet_steps, curtailed_steps, regen_cut_steps;
  int envelope_capped_steps;      /* the profile's steps at the motor's envelope (a capped profile's; else 0) */
  double time_outside_window_s; /* SOC outside the manager's window at a step end */
  plant_scooter_energy energy;
} plant_scooter_report;

/* Finishes the run's ledger (plant_scooter_ledger_finish: scaled by dt_s,
 * then J) and fills what it holds into r, with the run's SOC at its start
 * and end. The run's span (repeat, grade, duration, distance), the profile's
 * envelope figures and the SOC-corrected fuel are the caller's. */
static inline void plant_scooter_report_finish(plant_scooter_report *r, plant_scooter_ledger *l, double dt_s,
                                               double soc_start, double soc_end) {
  const plant_scooter_summary s = plant_scooter_ledger_finish(l, dt_s);
  plant_scooter_energy *e = &r->energy;
  r->dt_s = dt_s;
  r->fuel_g = s.fuel_g;
  r->fuel_start_g = l->fuel_start_g;
  r->soc_start = soc_start;
  r->soc_end = soc_end;
  r->soc_mean = s.soc_mean;
  r->soc_std = s.soc_std;
  r->soc_min = l->soc_min;
  r->soc_max = l->soc_max;
  r->battery_current_min_A = l->current_min_A;
  r->battery_current_max_A = l->current_max_A;
  r->battery_current_rms_A = s.current_rms_A;
  r->battery_power_max_W = l->battery_power_max_W;
  r->genset_power_std_W = s.genset_power_std_W;
  r->genset_power_rate_mean_W_per_s = s.genset_power_rate_mean_W_per_s;
  r->genset_on_time_s = l->genset_on_time_s;
  r->genset_starts = (int)l->genset_starts; /* a run has at most PLANT_CYCLE_MAX_SAMPLES (1e8) steps */
  r->bsfc_mean_g_per_kWh = s.bsfc_mean_g_per_kWh;
  r->unmet_steps = (int)l->unmet_steps;
  r->curtailed_steps = (int)l->curtailed_steps;
  r->regen_cut_steps = (int)l->regen_cut_steps;
  r->time_outside_window_s = l->time_outside_window_s;
  e->wheel_traction_J = l->wheel_traction_J;
  e->wheel_braking_J = l->wheel_braking_J;
  e->transmission_loss_J = l->transmission_loss_J;
  e->motor_loss_J = l->motor_loss_J;
  e->brake_J = l->brake_J;
  e->motor_drive_J = l->motor_drive_J;
  e->motor_regen_J = l->motor_regen_J;
  e->regen_cut_J = l->regen_cut_J;
  e->battery_chemical_J = l->battery_chemical_J;
  e->battery_terminal_J = l->battery_terminal_J;
  e->battery_loss_J = l->battery_loss_J;
  e->genset_electrical_J = l->genset_electrical_J;
  e->genset_curtailed_J = l->genset_curtailed_J;
  e->genset_shaft_J = l->genset_shaft_J;
  e->unmet_J = l->unmet_J;
}

#define PLANT_SCOOTER_REPORT_FIELDS(X, R)                                           \
  X("repeat", INT, (R).repeat)                                                      \
  X("grade_pct", NUM, (R).grade_pct)                                                \
  X("dt_s", NUM, (R).dt_s)                                                          \
  X("duration_s", NUM, (R).duration_s)                                              \
  X("distance_km", NUM, (R).distance_m / 1000.0)                                    \
  X("fuel_g", NUM, (R).fuel_g)                                                      \
  X("fuel_start_g", NUM, (R).fuel_start_g)                                          \
  X("fuel_soc_corrected_g", NUM, (R).fuel_soc_corrected_g)                          \
  X("soc_start_pct", NUM, 100 * (R).soc_start)                                      \
  X("soc_end_pct", NUM, 100 * (R).soc_end)                                          \
  X("soc_mean_pct", NUM, 100 * (R).soc_mean)                                        \
  X("soc_std_pct", NUM, 100 * (R).soc_std)                                          \
  X("soc_min_pct", NUM, 100 * (R).soc_min)                                          \
  X("soc_max_pct", NUM, 100 * (R).soc_max)                                          \
  X("soc_outside_window_s", NUM, (R).time_outside_window_s)                         \
  X("battery_current_min_A", NUM, (R).battery_current_min_A)                        \
  X("battery_current_max_A", NUM, (R).battery_current_max_A)                        \
  X("battery_current_rms_A", NUM, (R).battery_current_rms_A)                        \
  X("battery_power_max_kW", NUM, (R).battery_power_max_W / 1000.0)                  \
  X("genset_energy_kWh", NUM, (R).energy.genset_electrical_J / 3.6e6)               \
  X("genset_power_std_kW", NUM, (R).genset_power_std_W / 1000.0)                    \
  X("genset_power_rate_mean_kW_s", NUM, (R).genset_power_rate_mean_W_per_s / 1000.0) \
  X("genset_starts", INT, (R).genset_starts)                                        \
  X("genset_on_time_s", NUM, (R).genset_on_time_s)                                  \
  X("bsfc_mean_g_kWh", NUM, (R).bsfc_mean_g_per_kWh)                                \
  X("traction_energy_kWh", NUM, (R).energy.motor_drive_J / 3.6e6)                   \
  X("regen_energy_kWh", NUM, (R).energy.motor_regen_J / 3.6e6)                      \
  X("unmet_energy_J", NUM, (R).energy.unmet_J)                                      \
  X("unmet_steps", INT, (R).unmet_steps)                                            \
  X("envelope_capped_steps", INT, (R).envelope_capped_steps)                        \
  X("envelope_shortfall_J", NUM, (R).energy.envelope_shortfall_J)                   \
  X("regen_cut_energy_J", NUM, (R).energy.regen_cut_J)                              \
  X("curtailed_energy_J", NUM, (R).energy.genset_curtailed_J)                       \
  X("curtailed_steps", INT, (R).curtailed_steps)

#endif /* PLANT_SCOOTER_REPORT_H */
