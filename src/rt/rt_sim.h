/* calforge-rt: the EV forward simulation (SPEC A.2-A.7), the C port of the
 * C++ simulator (src/ev/ev_sim.cpp) over the runtime: the regen limit is
 * looked up in the ECU's float table with cf_table2_lookup and the brakes are
 * blended by cf_regen_blend, the code an ECU runs; the plant (longitudinal
 * car, PI + feed-forward driver, motor maps, Rint battery, ledger) is the
 * plant kernels of src/plant/, the same functions the C++ simulator calls,
 * so both give the same energies.
 *
 * One step k, from t_k to t_k + dt: reference and feed-forward, driver,
 * motor torque or brake blending, longitudinal step (stopping inside the
 * step if need be), motor power at the mean speed, battery step; every
 * step's quantities go into the ledger, which therefore closes.
 *
 * No heap: the caller passes a buffer for the cycle's stops.
 */
#ifndef RT_SIM_H
#define RT_SIM_H

#include <stddef.h>

#include "cf_regen_blend.h"
#include "rt_cycle.h"
#include "plant_ev_ledger.h"
#include "rt_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The energy ledger (J): the plant kernels' (plant_ev_ledger.h), as the C++
 * simulator's EnergyLedger. ERR and the balances: plant_ev_err_pct,
 * plant_ev_wheel_balance, plant_ev_powertrain_balance. */
typedef plant_ev_ledger rt_ledger;

/* One stop of the reference: its final strictly decreasing run of samples
 * down to standstill, [t_start, t_end]. */
typedef struct {
  double t_start_s, t_end_s;
  double e_kin_start_J; /* 1/2 m_eq V^2 of the car at t_start */
} rt_stop;

/* A pack that warms (issue 21): the ambient air and the pack's temperature
 * at the start, C. */
typedef struct {
  double ambient_C, temperature_start_C;
} rt_thermal_run;

/* The pack's temperature over a run (ev/ev_sim.hpp BatteryThermalResult):
 * heat_joule_J = heat_stored_J + heat_out_J. */
typedef struct {
  int enabled;
  double ambient_C, temperature_start_C, temperature_end_C, temperature_max_C, heat_capacity_J_per_K;
  double heat_joule_J, heat_stored_J, heat_out_J, fan_on_s, outside_data_s;
} rt_thermal_result;

typedef struct {
  cf_braking_t braking;
  double dt_s;
  size_t steps;
  double duration_s, distance_m;
  double soc_start, soc_end; /* fractions */
  rt_ledger ledger;
  double speed_error_rms_mps, speed_error_max_mps;
  size_t stops;
  double e_kin_stops_J;
  rt_thermal_result thermal;
} rt_result;

/* Stops of a cycle, written to buf (at most cap; the cycle has at most n/2).
 * Returns how many there are (may exceed cap: then only cap are written). */
size_t rt_find_stops(const rt_cycle *c, rt_stop *buf, size_t cap);

/* Top speed (m/s) the motor's speed range allows through the drivetrain. */
double rt_top_speed_mps(const rt_plant *p);

/* Runs the cycle at step dt_s from SOC soc0 (fraction) with `braking`.
 * `stops` must hold rt_find_stops(c, NULL, 0) entries. Returns CF_OK, or
 * CF_ERR_BADPARAM (plant, dt, SOC, cycle unusable), CF_ERR_UNBOUND (regen
 * table), CF_ERR_BADINPUT (the blending step rejected an input). */
int rt_simulate(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt_s, double soc0,
                rt_stop *stops, size_t stops_cap, rt_result *r);
/* The same with the pack warming (th != NULL): its Rint data at the step's
 * temperature (bilinear over the data's columns, held at the ends and
 * counted), a 3-D regen table looked up there, the lumped thermal step
 * (plant_battery_thermal.h). CF_ERR_BADPARAM also when the plant has no
 * thermal model or the start temperature lies outside the cell data. */
int rt_simulate_thermal(const rt_model *m, const rt_cycle *c, cf_braking_t braking, double dt_s, double soc0,
                        const rt_thermal_run *th, rt_stop *stops, size_t stops_cap, rt_result *r);

#ifdef __cplusplus
}
#endif

#endif /* RT_SIM_H */
