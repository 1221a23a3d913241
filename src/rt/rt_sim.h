/* calforge-rt: the EV forward simulation (SPEC A.2-A.7) over the runtime:
 * the loop of src/plant/plant_ev_sim.h, the one the C++ simulator runs,
 * with the regen limit looked up in the ECU's float32 table (cf_table2 /
 * cf_table3, computing in the runtime's cf_real) and the brakes blended by cf_regen_blend, the code an ECU runs.
 *
 * No heap: the caller passes a buffer for the cycle's stops.
 */
#ifndef RT_SIM_H
#define RT_SIM_H

#include <stddef.h>

#include "cf_regen_blend.h"
#include "rt_cycle.h"
#include "plant_ev_sim.h"
#include "rt_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The run's results, its stops and the pack's temperature: the shared
 * loop's (plant_ev_sim.h). The energy ledger (J) is plant_ev_ledger.h's, as
 * the C++ simulator's EnergyLedger; ERR and the balances: plant_ev_err_pct,
 * plant_ev_wheel_balance, plant_ev_powertrain_balance. */
typedef plant_ev_ledger rt_ledger;
typedef plant_ev_stop rt_stop;
typedef plant_ev_thermal_result rt_thermal_result;
typedef plant_ev_run_out rt_result;

/* A pack that warms (issue 21): the ambient air and the pack's temperature
 * at the start, C. */
typedef struct {
  double ambient_C, temperature_start_C;
} rt_thermal_run;

/* Stops of a cycle, written to buf (at most cap; the cycle has at most n/2).
 * Returns how many there are (may exceed cap: then only cap are written). */
size_t rt_find_stops(const rt_cycle *c, rt_stop *buf, size_t cap);

/* Top speed (m/s) the motor's speed range allows through the drivetrain. */
double rt_top_speed_mps(const plant_ev *p);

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
