/* calforge-rt, embedded build: the model from the emitted C headers compiled
 * in — tables/<set>.h (the ECU's tables, as flashed) and tables/<set>_plant.h
 * (the plant, written by calforge beside it). No HDF5, no file. CF_RT_SET /
 * CF_RT_SET_UC name the set (lower / upper case), CF_RT_TABLES_HEADER /
 * CF_RT_PLANT_HEADER the two header files. An EV's set (the regen table)
 * by default; with CF_RT_SCOOTER defined, a scooter's (<name>_fuzzy: the
 * tuned fuzzy map, and the tuned stateful manager's two maps and scalars for
 * --manager fuzzy_state).
 *
 * The headers hold single-precision floats: the plant (and the fuzzy map,
 * which the ECU evaluates in double) are widened back to double here, so
 * they carry float rounding (~6e-8 relative); the regen table is exactly the
 * flashed one either way.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plant_ev_tables.h"
#include "plant_scooter_tables.h"
#include "rt_load.h"

#define RT_STR_(a) #a
#define RT_STR(a) RT_STR_(a)
#define RT_CAT_(a, b) a##b
#define RT_CAT(a, b) RT_CAT_(a, b)

/* CF_RT_TABLES_HEADER / CF_RT_PLANT_HEADER: "<set>.h" and "<set>_plant.h". */
#include CF_RT_TABLES_HEADER
#include CF_RT_PLANT_HEADER

int rt_load_reads_files(void) { return 0; }

void rt_loaded_free(rt_loaded *l) { l->n_owned = 0; }

/* A float of the header back to double: the shortest decimal that reads back
 * as this float, then parsed as a double. The header's floats are doubles
 * rounded once, so a parameter written as 0.2 or 9.525 comes back as exactly
 * that double rather than as 0.200000003 (which would, e.g., make 20 steps of
 * 0.01 s fall short of one 0.2 s blending sample and shift the hold). */
static double rt_widen1(float f) {
  char buf[32];
  int digits;
  for (digits = 1; digits <= 9; ++digits) {
    double d;
    snprintf(buf, sizeof buf, "%.*g", digits, (double)f);
    d = strtod(buf, NULL);
    if ((float)d == f) return d;
  }
  return (double)f;
}

static void rt_widen(double *d, const float *f, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i) d[i] = rt_widen1(f[i]);
}

/* ECU table: <set>_<name>, macro <SET>_<NAME>_N. */
#define RT_T(name) RT_CAT(CF_RT_SET, RT_CAT(_, name))
#define RT_TN(NAME) RT_CAT(CF_RT_SET_UC, RT_CAT(_, RT_CAT(NAME, _N)))
/* Plant: set <set>_plant, tables plant_<name>: <set>_plant_plant_<name>. */
#define RT_P(name) RT_CAT(CF_RT_SET, RT_CAT(_plant_plant_, name))
#define RT_PN(NAME) RT_CAT(CF_RT_SET_UC, RT_CAT(_PLANT_PLANT_, RT_CAT(NAME, _N)))
/* Every scalar of the plant's list (plant_ev_tables.h, plant_scooter_tables.h):
 * p->field = the header's plant_<id>, widened. */
#define RT_WIDEN_SCALAR(kind, field, id, unit, lo, lo_open, hi, desc) p->field = rt_widen1(RT_P(id));

/* Both plants' headers hold the motor loss maps (speed axis shared by the
 * drive and generating maps) and V_oc over SOC under the same names. */
#define RT_NW RT_PN(MOTOR_SPEED_RAD_S)
#define RT_NTD RT_PN(MOTOR_DRIVE_TORQUE_NM)
#define RT_NTG RT_PN(MOTOR_GEN_TORQUE_NM)
#define RT_NSOC RT_PN(BATTERY_SOC_FRAC)

static double rt_w[RT_NW], rt_td[RT_NTD], rt_tg[RT_NTG], rt_bsoc[RT_NSOC];
static double rt_loss_d[RT_NW * RT_NTD], rt_loss_g[RT_NW * RT_NTG], rt_voc[RT_NSOC];

/* Widens the common tables and points the plant's maps and curve at them. */
static void rt_motor_maps_and_voc(plant_map *drive, plant_map *gen, plant_curve *voc) {
  rt_widen(rt_w, RT_P(motor_speed_rad_s), RT_NW);
  rt_widen(rt_td, RT_P(motor_drive_torque_Nm), RT_NTD);
  rt_widen(rt_tg, RT_P(motor_gen_torque_Nm), RT_NTG);
  rt_widen(rt_loss_d, RT_P(motor_drive_loss_W), RT_NW * RT_NTD);
  rt_widen(rt_loss_g, RT_P(motor_gen_loss_W), RT_NW * RT_NTG);
  rt_widen(rt_bsoc, RT_P(battery_soc_frac), RT_NSOC);
  rt_widen(rt_voc, RT_P(battery_voc_V), RT_NSOC);
  drive->x.x = rt_w;
  drive->x.n = RT_NW;
  drive->y.x = rt_td;
  drive->y.n = RT_NTD;
  drive->z = rt_loss_d;
  gen->x = drive->x;
  gen->y.x = rt_tg;
  gen->y.n = RT_NTG;
  gen->z = rt_loss_g;
  voc->x.x = rt_bsoc;
  voc->x.n = RT_NSOC;
  voc->v = rt_voc;
}

#ifndef CF_RT_SCOOTER

#define RT_NPEDAL RT_PN(BRAKE_PEDAL_FRAC)

static double rt_tmax[RT_NW], rt_rdis[RT_NSOC], rt_rchg[RT_NSOC];

int rt_load(const char *path, const rt_load_options *opt, rt_loaded *out, char *err, size_t errlen) {
  plant_ev *p = &out->model.plant;
  char why[256];
  const char *problem;
  size_t i;
  int rc;
  (void)path;
  (void)opt;
  memset(out, 0, sizeof *out);
  snprintf(out->model.name, sizeof out->model.name, "%s", RT_STR(CF_RT_SET));
  rc = cf_table2_bind(&out->model.regen, RT_T(soc_pct), RT_TN(SOC_PCT), RT_T(motor_speed_rpm),
                      RT_TN(MOTOR_SPEED_RPM), RT_T(regen_torque_opt_Nm), RT_TN(SOC_PCT) * RT_TN(MOTOR_SPEED_RPM));
  if (rc != CF_OK) {
    snprintf(err, errlen, "compiled-in table %s_regen_torque_opt_Nm rejected by the runtime: %s", RT_STR(CF_RT_SET),
             cf_strerror(rc));
    return -1;
  }
  PLANT_EV_SCALARS(RT_WIDEN_SCALAR)
  if (RT_NPEDAL > CF_BLEND_CURVE_MAX) {
    snprintf(err, errlen, "compiled-in brake curve has more than %d points", CF_BLEND_CURVE_MAX);
    return -1;
  }
  p->brake_n = RT_NPEDAL;
  for (i = 0; i < (size_t)RT_NPEDAL; ++i) {
    p->brake_pedal[i] = rt_widen1(RT_P(brake_pedal_frac)[i]);
    p->brake_force_N[i] = rt_widen1(RT_P(brake_force_N)[i]);
  }
  rt_motor_maps_and_voc(&p->motor_drive_loss_W, &p->motor_gen_loss_W, &p->battery_voc_V);
  rt_widen(rt_tmax, RT_P(motor_drive_torque_max_Nm), RT_NW);
  rt_widen(rt_rdis, RT_P(battery_r_dis_ohm), RT_NSOC);
  rt_widen(rt_rchg, RT_P(battery_r_chg_ohm), RT_NSOC);
  p->motor_drive_torque_max_Nm.x = p->motor_drive_loss_W.x;
  p->motor_drive_torque_max_Nm.v = rt_tmax;
  p->battery_r_dis_ohm.x = p->battery_voc_V.x;
  p->battery_r_dis_ohm.v = rt_rdis;
  p->battery_r_chg_ohm.x = p->battery_voc_V.x;
  p->battery_r_chg_ohm.v = rt_rchg;
  problem = rt_plant_problem(p, why, sizeof why);
  if (problem != NULL) {
    snprintf(err, errlen, "compiled-in plant of %s: %s", RT_STR(CF_RT_SET), problem);
    return -1;
  }
  return 0;
}

#else /* CF_RT_SCOOTER: the scooter's set <name>_fuzzy and its plant */

#define RT_NGP RT_PN(GENSET_POWER_W)

/* The stateful manager of the set (SPEC C.2: fuzzy_state_* tables of the
 * tuned file, the tuned_state system), widened like the map and bound
 * through cf_fuzzy_state_bind (which checks and copies). */
static int rt_bind_fuzzy_state(rt_scooter_model *m, char *err, size_t errlen) {
  double soc[CF_FUZZY_SOC_SETS], pm[CF_FUZZY_PM_SETS], off[CF_FUZZY_MAP_SIZE], on[CF_FUZZY_MAP_SIZE];
  int rc;
  if (RT_TN(FUZZY_STATE_SOC_PCT) != CF_FUZZY_SOC_SETS || RT_TN(FUZZY_STATE_MOTOR_POWER_KW) != CF_FUZZY_PM_SETS) {
    snprintf(err, errlen, "compiled-in stateful maps of %s are not %d x %d", RT_STR(CF_RT_SET), CF_FUZZY_SOC_SETS,
             CF_FUZZY_PM_SETS);
    return -1;
  }
  rt_widen(soc, RT_T(fuzzy_state_soc_pct), CF_FUZZY_SOC_SETS);
  rt_widen(pm, RT_T(fuzzy_state_motor_power_kW), CF_FUZZY_PM_SETS);
  rt_widen(off, RT_T(fuzzy_state_off_battery_power_kW), CF_FUZZY_MAP_SIZE);
  rt_widen(on, RT_T(fuzzy_state_on_battery_power_kW), CF_FUZZY_MAP_SIZE);
  rc = cf_fuzzy_state_bind(&m->fuzzy_state, soc, pm, off, on, rt_widen1(RT_T(fuzzy_state_p_start_kW)),
                           rt_widen1(RT_T(fuzzy_state_p_stop_kW)), rt_widen1(RT_T(fuzzy_state_min_on_time_s)));
  if (rc != CF_OK) {
    snprintf(err, errlen, "compiled-in stateful manager of %s rejected by the runtime: %s", RT_STR(CF_RT_SET),
             cf_strerror(rc));
    return -1;
  }
  m->has_state = 1;
  return 0;
}

static double rt_gp[RT_NGP], rt_fuel[RT_NGP];

int rt_load(const char *path, const rt_load_options *opt, rt_loaded *out, char *err, size_t errlen) {
  rt_scooter_plant *p = &out->scooter.plant;
  double soc[CF_FUZZY_SOC_SETS], pm[CF_FUZZY_PM_SETS], map[CF_FUZZY_MAP_SIZE];
  char why[256];
  const char *problem;
  int rc;
  (void)path;
  (void)opt;
  memset(out, 0, sizeof *out);
  out->kind = RT_KIND_SCOOTER;
  snprintf(out->scooter.name, sizeof out->scooter.name, "%s", RT_STR(CF_RT_SET));
  if (RT_TN(FUZZY_SOC_PCT) != CF_FUZZY_SOC_SETS || RT_TN(FUZZY_MOTOR_POWER_KW) != CF_FUZZY_PM_SETS) {
    snprintf(err, errlen, "compiled-in fuzzy map of %s is not %d x %d", RT_STR(CF_RT_SET), CF_FUZZY_SOC_SETS,
             CF_FUZZY_PM_SETS);
    return -1;
  }
  rt_widen(soc, RT_T(fuzzy_soc_pct), CF_FUZZY_SOC_SETS);
  rt_widen(pm, RT_T(fuzzy_motor_power_kW), CF_FUZZY_PM_SETS);
  rt_widen(map, RT_T(fuzzy_battery_power_kW), CF_FUZZY_MAP_SIZE);
  rc = cf_fuzzy_map_bind(&out->scooter.fuzzy, soc, pm, map);
  if (rc != CF_OK) {
    snprintf(err, errlen, "compiled-in map %s_fuzzy_battery_power_kW rejected by the runtime: %s", RT_STR(CF_RT_SET),
             cf_strerror(rc));
    return -1;
  }
  if (rt_bind_fuzzy_state(&out->scooter, err, errlen) != 0) return -1;
  PLANT_SCOOTER_SCALARS(RT_WIDEN_SCALAR)
  rt_motor_maps_and_voc(&p->motor_drive_loss_W, &p->motor_gen_loss_W, &p->battery_voc_V);
  rt_widen(rt_gp, RT_P(genset_power_W), RT_NGP);
  rt_widen(rt_fuel, RT_P(genset_fuel_rate_g_per_s), RT_NGP);
  p->genset_fuel_rate_g_per_s.x.x = rt_gp;
  p->genset_fuel_rate_g_per_s.x.n = RT_NGP;
  p->genset_fuel_rate_g_per_s.v = rt_fuel;
  problem = rt_scooter_plant_problem(p, why, sizeof why);
  if (problem != NULL) {
    snprintf(err, errlen, "compiled-in plant of %s: %s", RT_STR(CF_RT_SET), problem);
    return -1;
  }
  return 0;
}

#endif /* CF_RT_SCOOTER */
