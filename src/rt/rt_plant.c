#include "rt_model.h"
#include "plant_interp.h"
#include "rt_scooter.h"

#include <math.h>

/* Clamped lookups by binary search (plant_interp.h: the toolchain's
 * Axis::locate_clamped and Lut1/Lut2 values, same arithmetic). */
double rt_curve_at(const rt_curve *c, double x) {
  return plant_curve_value(c->v, c->x.n > 1 ? 1 : 0, plant_locate(c->x.x, c->x.n, x));
}

double rt_map_at(const rt_map *m, double x, double y) {
  const size_t ny = m->y.n;
  return plant_map_value(m->z, ny, m->x.n > 1 ? ny : 0, ny > 1 ? 1 : 0, plant_locate(m->x.x, m->x.n, x),
                         plant_locate(m->y.x, ny, y));
}

static int rt_finite(double x) { return isfinite(x) ? 1 : 0; }
static int rt_pos(double x) { return rt_finite(x) && x > 0.0; }
static int rt_nonneg(double x) { return rt_finite(x) && x >= 0.0; }

static int rt_axis_ok(const rt_axis *a) {
  size_t i;
  if (a->x == NULL || a->n == 0) return 0;
  for (i = 0; i < a->n; ++i) {
    if (!rt_finite(a->x[i])) return 0;
    if (i > 0 && !(a->x[i] > a->x[i - 1])) return 0;
  }
  return 1;
}
static int rt_values_ok(const double *v, size_t n) {
  size_t i;
  if (v == NULL) return 0;
  for (i = 0; i < n; ++i)
    if (!rt_finite(v[i])) return 0;
  return 1;
}
/* Same breakpoints, value for value. */
static int rt_same_axis(const rt_axis *a, const rt_axis *b) {
  size_t i;
  if (a->n != b->n) return 0;
  for (i = 0; i < a->n; ++i)
    if (a->x[i] != b->x[i]) return 0;
  return 1;
}

static int rt_curve_ok(const rt_curve *c) { return rt_axis_ok(&c->x) && rt_values_ok(c->v, c->x.n); }
static int rt_map_ok(const rt_map *m) {
  return rt_axis_ok(&m->x) && rt_axis_ok(&m->y) && rt_values_ok(m->z, m->x.n * m->y.n);
}
static int rt_positive_values(const double *v, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (!(v[i] > 0.0)) return 0;
  return 1;
}

const char *rt_plant_problem(const rt_plant *p) {
  if (!rt_pos(p->mass_kg) || !rt_nonneg(p->wheel_mass_kg)) return "vehicle mass must be > 0 kg (wheel mass >= 0)";
  if (!rt_nonneg(p->frontal_area_m2) || !rt_nonneg(p->drag_coefficient) || !rt_nonneg(p->air_density_kg_m3))
    return "aerodynamic parameters must be finite and >= 0";
  if (!rt_pos(p->wheel_radius_m)) return "wheel radius must be > 0 m";
  if (!rt_nonneg(p->rolling_resistance)) return "rolling resistance must be finite and >= 0";
  /* The config schema's range (models/vehicle.cpp: vehicle.gravity_mps2). */
  if (!(p->gravity_mps2 >= 9.7 && p->gravity_mps2 <= 9.9)) return "gravity must be in 9.7 .. 9.9 m/s^2";
  if (!rt_pos(p->gear_ratio)) return "gear ratio must be > 0";
  if (!rt_pos(p->drivetrain_efficiency) || p->drivetrain_efficiency > 1.0)
    return "drivetrain efficiency must be in (0, 1]";
  if (!rt_nonneg(p->kp_per_mps) || !rt_nonneg(p->ki_per_m)) return "driver gains must be finite and >= 0";
  if (p->feed_forward != 0 && p->feed_forward != 1) return "driver feed-forward flag must be 0 or 1";
  if (!rt_pos(p->brake_pedal_gain_N)) return "brake pedal gain must be > 0 N";
  if (!rt_pos(p->dt_s)) return "simulation step must be > 0 s";
  if (!(p->initial_soc >= 0.0 && p->initial_soc <= 1.0)) return "initial SOC must be in 0 .. 1";
  if (!rt_curve_ok(&p->motor_drive_torque_max_Nm) || !rt_map_ok(&p->motor_drive_efficiency) ||
      !rt_map_ok(&p->motor_gen_efficiency))
    return "motor tables must have increasing finite axes and finite values";
  if (!rt_positive_values(p->motor_drive_efficiency.z, p->motor_drive_efficiency.x.n * p->motor_drive_efficiency.y.n))
    return "motoring efficiencies must be > 0";
  if (!rt_curve_ok(&p->battery_voc_V) || !rt_curve_ok(&p->battery_r_dis_ohm) || !rt_curve_ok(&p->battery_r_chg_ohm))
    return "battery tables must have increasing finite axes and finite values";
  if (!rt_positive_values(p->battery_voc_V.v, p->battery_voc_V.x.n) ||
      !rt_positive_values(p->battery_r_dis_ohm.v, p->battery_r_dis_ohm.x.n) ||
      !rt_positive_values(p->battery_r_chg_ohm.v, p->battery_r_chg_ohm.x.n))
    return "battery voltage and resistances must be > 0";
  /* The simulator's lookups take the next breakpoint as +1: 2 points an axis. */
  if (p->motor_drive_torque_max_Nm.x.n < 2 || p->motor_drive_efficiency.y.n < 2 || p->motor_gen_efficiency.x.n < 2 ||
      p->motor_gen_efficiency.y.n < 2 || p->motor_drive_efficiency.x.n < 2 || p->battery_voc_V.x.n < 2)
    return "motor and battery tables need at least 2 breakpoints on every axis";
  if (!rt_same_axis(&p->battery_r_dis_ohm.x, &p->battery_voc_V.x) ||
      !rt_same_axis(&p->battery_r_chg_ohm.x, &p->battery_voc_V.x))
    return "battery tables must share one SOC axis"; /* the simulator locates SOC once for all three */
  if (!rt_pos(p->battery_capacity_Ah)) return "battery capacity must be > 0 A*h";
  if (!rt_pos(p->battery_coulombic_eff) || p->battery_coulombic_eff > 1.0)
    return "coulombic efficiency must be in (0, 1]";
  if (!rt_nonneg(p->battery_voltage_min_V) || !rt_pos(p->battery_discharge_current_max_A) ||
      !rt_nonneg(p->battery_connection_resistance_ohm))
    return "battery limits out of range";
  return NULL;
}

const char *rt_scooter_plant_problem(const rt_scooter_plant *p) {
  if (!rt_pos(p->mass_kg) || !rt_pos(p->gravity_mps2)) return "scooter mass and gravity must be > 0";
  if (!rt_nonneg(p->road_load_A_N) || !rt_nonneg(p->road_load_B_N_per_kmh2)) return "road loads must be finite and >= 0";
  if (!rt_pos(p->gear_ratio) || !rt_pos(p->wheel_radius_m)) return "gear ratio and wheel radius must be > 0";
  if (!rt_pos(p->drivetrain_efficiency) || p->drivetrain_efficiency > 1.0)
    return "drivetrain efficiency must be in (0, 1]";
  if (!rt_pos(p->motor_torque_max_Nm) || !rt_pos(p->motor_power_max_W) || !rt_pos(p->motor_speed_max_rad_s))
    return "motor envelope (torque, power, top speed) must be > 0";
  if (p->motor_regen != 0 && p->motor_regen != 1) return "motor regen flag must be 0 or 1";
  if (!rt_map_ok(&p->motor_drive_efficiency) || !rt_map_ok(&p->motor_gen_efficiency))
    return "motor maps must have increasing finite axes and finite values";
  if (!rt_positive_values(p->motor_drive_efficiency.z, p->motor_drive_efficiency.x.n * p->motor_drive_efficiency.y.n))
    return "motoring efficiencies must be > 0";
  if (!rt_curve_ok(&p->battery_voc_V) || !rt_positive_values(p->battery_voc_V.v, p->battery_voc_V.x.n))
    return "battery open-circuit voltage must be a curve of finite values > 0 on an increasing axis";
  if (!rt_pos(p->battery_r_ohm) || !rt_pos(p->battery_capacity_As)) return "battery resistance and capacity must be > 0";
  if (!rt_pos(p->battery_charge_current_max_A) || !rt_pos(p->battery_discharge_current_max_A))
    return "battery current limits must be > 0 A";
  if (!(p->battery_soc_min >= 0.0 && p->battery_soc_max <= 1.0 && p->battery_soc_min < p->battery_soc_max))
    return "battery SOC range must satisfy 0 <= min < max <= 1";
  if (!rt_pos(p->genset_power_min_W) || !rt_finite(p->genset_power_max_W) ||
      !(p->genset_power_max_W > p->genset_power_min_W))
    return "genset power range must satisfy 0 < min < max";
  if (!rt_pos(p->genset_efficiency) || p->genset_efficiency > 1.0) return "genset efficiency must be in (0, 1]";
  if (!rt_nonneg(p->genset_rate_limit_W_per_s) || !rt_nonneg(p->genset_time_constant_s) ||
      !rt_nonneg(p->genset_start_fuel_g) || !rt_nonneg(p->genset_best_fuel_per_elec_g_per_J))
    return "genset dynamics and fuel constants must be finite and >= 0";
  if (!rt_curve_ok(&p->genset_fuel_rate_g_per_s)) return "genset fuel curve must have an increasing finite axis and finite values";
  if (!(p->ems_soc_low >= 0.0 && p->ems_soc_high <= 1.0 && p->ems_soc_low < p->ems_soc_high))
    return "energy-manager SOC window must satisfy 0 <= low < high <= 1";
  if (!rt_pos(p->dt_s)) return "simulation step must be > 0 s";
  if (!(p->initial_soc >= p->battery_soc_min && p->initial_soc <= p->battery_soc_max))
    return "initial SOC must lie in the battery's SOC range";
  return NULL;
}
