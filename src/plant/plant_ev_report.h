/* What an EV run reports, named once: the keys, their order, their units and
 * the value each is computed from. `calforge ev simulate --json`
 * (ev/ev_report.cpp) and `calforge-rt --json` (rt/rt_report.c) both expand
 * these lists, so a quantity added, renamed or rescaled here changes in both
 * programs' output at once (each keeps its own number formatting: nlohmann's
 * shortest round trip, calforge-rt's %.17g; the doubles are the same).
 *
 * PLANT_EV_REPORT_FIELDS(X, R, L, N_STOPS) calls X(key, kind, value) once per
 * key in order, where
 *   R        the run: an lvalue with the fields of plant_ev_run_out (dt_s,
 *            steps, duration_s, distance_m, e_kin_stops_J, soc_start,
 *            soc_end, speed_error_rms_mps, speed_error_max_mps), such as
 *            (*out) in C or a SimResult in C++;
 *   L        a `const plant_ev_ledger *` of the run's ledger;
 *   N_STOPS  the number of stops of the reference (size_t);
 *   kind     NUM, COUNT or BOOL (plant_report.h).
 * The run's "cycle" and "braking" (strings) come before these fields, the
 * thermal block (PLANT_EV_THERMAL_REPORT_FIELDS, only with the thermal
 * model, as "battery_thermal") after them.
 *
 * Plain C99 macros over plant_ev_ledger.h and plant_battery_thermal.h, also
 * valid C++. */
#ifndef PLANT_EV_REPORT_H
#define PLANT_EV_REPORT_H

#include "plant_battery_thermal.h"
#include "plant_ev_ledger.h"
#include "plant_report.h"

/* km/h per m/s. */
#define PLANT_KMH_PER_MPS 3.6

/* Speed-tracking RMS error (km/h) above which the driver did not follow the
 * cycle and a run's energies are not to be trusted ("tracking_ok", and the
 * warning both programs print). */
#define PLANT_EV_TRACKING_RMS_LIMIT_KMH 1.0

/* 1 when the run followed its trace within PLANT_EV_TRACKING_RMS_LIMIT_KMH. */
static inline int plant_ev_tracking_ok(double speed_error_rms_mps) {
  return speed_error_rms_mps * PLANT_KMH_PER_MPS <= PLANT_EV_TRACKING_RMS_LIMIT_KMH ? 1 : 0;
}

#define PLANT_EV_REPORT_FIELDS(X, R, L, N_STOPS)                                       \
  X("dt_s", NUM, (R).dt_s)                                                             \
  X("steps", COUNT, (R).steps)                                                         \
  X("duration_s", NUM, (R).duration_s)                                                 \
  X("distance_km", NUM, (R).distance_m / 1000.0)                                       \
  X("e_dis_J", NUM, (L)->e_dis_J)                                                      \
  X("e_reg_J", NUM, (L)->e_reg_J)                                                      \
  X("err_pct", NUM, plant_ev_err_pct(L))                                               \
  X("e_traction_J", NUM, (L)->e_traction_J)                                            \
  X("e_kin_start_J", NUM, (L)->e_kin_start_J)                                          \
  X("e_kin_end_J", NUM, (L)->e_kin_end_J)                                              \
  X("e_kin_stops_J", NUM, (R).e_kin_stops_J)                                           \
  X("stops", COUNT, (N_STOPS))                                                         \
  X("e_aero_J", NUM, (L)->e_aero_J)                                                    \
  X("e_roll_J", NUM, (L)->e_roll_J)                                                    \
  X("e_grade_J", NUM, (L)->e_grade_J)                                                  \
  X("e_brake_friction_J", NUM, (L)->e_brake_friction_J)                                \
  X("e_brake_regen_wheel_J", NUM, (L)->e_brake_regen_wheel_J)                          \
  X("e_drivetrain_loss_J", NUM, (L)->e_drivetrain_loss_J)                              \
  X("e_motor_loss_J", NUM, (L)->e_motor_loss_J)                                        \
  X("e_battery_out_J", NUM, (L)->e_battery_out_J)                                      \
  X("e_battery_in_J", NUM, (L)->e_battery_in_J)                                        \
  X("e_battery_i2r_loss_J", NUM, (L)->e_i2r_loss_J)                                    \
  X("e_connection_loss_J", NUM, (L)->e_connection_loss_J)                              \
  X("e_battery_chemical_J", NUM, (L)->e_chemical_J)                                    \
  X("e_coulombic_loss_J", NUM, (L)->e_coulombic_loss_J)                                \
  X("soc_start_pct", NUM, (R).soc_start * 100.0)                                       \
  X("soc_end_pct", NUM, (R).soc_end * 100.0)                                           \
  X("delta_soc_pct", NUM, ((R).soc_end - (R).soc_start) * 100.0)                       \
  X("speed_error_rms_kmh", NUM, (R).speed_error_rms_mps * PLANT_KMH_PER_MPS)           \
  X("speed_error_max_kmh", NUM, (R).speed_error_max_mps * PLANT_KMH_PER_MPS)           \
  X("tracking_ok", BOOL, plant_ev_tracking_ok((R).speed_error_rms_mps))                \
  X("energy_balance_rel_error", NUM, plant_ev_wheel_balance(L).rel_error)              \
  X("powertrain_balance_rel_error", NUM, plant_ev_powertrain_balance(L).rel_error)     \
  X("flagged_steps", COUNT, (L)->flagged_steps)

/* The pack's temperature over the run ("battery_thermal"): T an lvalue with
 * the fields of plant_ev_thermal_result. */
#define PLANT_EV_THERMAL_REPORT_FIELDS(X, T)                                                              \
  X("ambient_C", NUM, (T).ambient_C)                                                                      \
  X("temperature_start_C", NUM, (T).temperature_start_C)                                                  \
  X("temperature_end_C", NUM, (T).temperature_end_C)                                                      \
  X("temperature_max_C", NUM, (T).temperature_max_C)                                                      \
  X("heat_capacity_J_per_K", NUM, (T).heat_capacity_J_per_K)                                              \
  X("heat_joule_J", NUM, (T).heat_joule_J)                                                                \
  X("heat_stored_J", NUM, (T).heat_stored_J)                                                              \
  X("heat_out_J", NUM, (T).heat_out_J)                                                                    \
  X("heat_balance_rel_error", NUM,                                                                        \
    plant_pack_thermal_balance_rel_error((T).heat_joule_J, (T).heat_stored_J, (T).heat_out_J))            \
  X("fan_on_s", NUM, (T).fan_on_s)                                                                        \
  X("outside_data_s", NUM, (T).outside_data_s)

#endif /* PLANT_EV_REPORT_H */
