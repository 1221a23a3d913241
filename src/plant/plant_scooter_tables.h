/* The scooter plant tables (ems/scooter_plant_tables.hpp: the set
 * <name>_fuzzy_plant), declared once, as plant_ev_tables.h does for the EV:
 * PLANT_SCOOTER_SCALARS(X) as X(kind, field, id, unit, min, min_open, max,
 * description) with `field` the member of rt_scooter_plant (rt/rt_scooter.h),
 * and PLANT_SCOOTER_ARRAYS(Y) as Y(id, unit, axis0, axis1, description)
 * (the axes as in plant_ev_tables.h). Bounds: the config
 * schema's where the value is a config key's (models/scooter_vehicle.cpp,
 * models/scooter_battery.cpp, models/genset.cpp, ems/scooter_config.cpp),
 * elsewhere the least the simulator needs. The rules between two tables
 * (min < max, the initial SOC inside the battery's range) are rt_model/rt_plant.c's.
 * Plain C99, valid C++. */
#ifndef PLANT_SCOOTER_TABLES_H
#define PLANT_SCOOTER_TABLES_H

#include "plant_tables.h"

#define PLANT_SCOOTER_SCALARS(X)                                                                                      \
  X(PLANT_REAL, mass_kg, scooter_mass_kg, "kg", 0.0, 1, 2000.0, "scooter + rider mass m0")                           \
  X(PLANT_REAL, road_load_A_N, road_load_A_N, "N", 0.0, 0, PLANT_NO_MAX,                                             \
    "rolling road load A(m0) = a m0 (times cos alpha)")                                                              \
  X(PLANT_REAL, road_load_B_N_per_kmh2, road_load_B_N_per_kmh2, "N/(km/h)^2", 0.0, 0, PLANT_NO_MAX,                  \
    "aerodynamic road load B(m0) = b1 m0 + b0 (times V_kmh^2)")                                                      \
  X(PLANT_REAL, gravity_mps2, gravity_mps2, "m/s^2", 9.7, 0, 9.9, "gravitational acceleration")                      \
  X(PLANT_REAL, gear_ratio, gear_ratio, "-", 0.0, 1, PLANT_NO_MAX, "motor speed / wheel speed (gearbox x belt)")      \
  X(PLANT_REAL, drivetrain_efficiency, drivetrain_efficiency, "-", 0.0, 1, 1.0,                                      \
    "transmission efficiency, both directions")                                                                      \
  X(PLANT_REAL, wheel_radius_m, wheel_radius_m, "m", 0.0, 1, 1.0, "tyre radius")                                      \
  X(PLANT_REAL, motor_torque_max_Nm, motor_torque_max_Nm, "N*m", 0.0, 1, PLANT_NO_MAX,                               \
    "envelope torque below the corner speed")                                                                        \
  X(PLANT_REAL, motor_power_max_W, motor_power_max_W, "W", 0.0, 1, PLANT_NO_MAX, "envelope power above the corner speed") \
  X(PLANT_REAL, motor_speed_max_rad_s, motor_speed_max_rad_s, "rad/s", 0.0, 1, PLANT_NO_MAX,                         \
    "motor top speed (envelope 0 above it)")                                                                         \
  X(PLANT_FLAG, motor_regen, motor_regen, "-", 0.0, 0, 1.0, "1: regenerate while braking, 0: mechanical brakes only") \
  X(PLANT_FLAG, motor_ideal, motor_ideal, "-", 0.0, 0, 1.0,                                                     \
    "1: ideal drive (lossless motor, the efficiency maps unused), 0: the efficiency maps")                            \
  X(PLANT_REAL, battery_r_ohm, battery_r_ohm, "ohm", 0.0, 1, PLANT_NO_MAX, "internal resistance R_b, charge and discharge") \
  X(PLANT_REAL, battery_capacity_As, battery_capacity_As, "A*s", 0.0, 1, PLANT_NO_MAX, "capacity 3600 Q_b (coulombs)") \
  X(PLANT_REAL, battery_charge_current_max_A, battery_charge_current_max_A, "A", 0.0, 1, 10000.0,                    \
    "charge-current limit")                                                                                          \
  X(PLANT_REAL, battery_discharge_current_max_A, battery_discharge_current_max_A, "A", 0.0, 1, 10000.0,              \
    "discharge-current limit")                                                                                       \
  X(PLANT_REAL, battery_soc_min, battery_soc_min_frac, "-", 0.0, 0, 1.0, "never discharged below (fraction)")        \
  X(PLANT_REAL, battery_soc_max, battery_soc_max_frac, "-", 0.0, 0, 1.0, "never charged above (fraction)")           \
  X(PLANT_REAL, genset_power_min_W, genset_power_min_W, "W", 0.0, 1, PLANT_NO_MAX, "electrical output when on, minimum") \
  X(PLANT_REAL, genset_power_max_W, genset_power_max_W, "W", 0.0, 1, PLANT_NO_MAX,                                   \
    "electrical output when on, maximum (effective: engine limit applied)")                                          \
  X(PLANT_REAL, genset_efficiency, genset_efficiency, "-", 0.0, 1, 1.0, "generator + DC/DC efficiency (shaft -> bus)") \
  X(PLANT_REAL, genset_rate_limit_W_per_s, genset_rate_limit_W_per_s, "W/s", 0.0, 0, PLANT_NO_MAX,                   \
    "output rate limit (0: none)")                                                                                   \
  X(PLANT_REAL, genset_time_constant_s, genset_time_constant_s, "s", 0.0, 0, 1000.0,                                 \
    "first-order lag of the output (0: none)")                                                                       \
  X(PLANT_REAL, genset_start_fuel_g, genset_start_fuel_g, "g", 0.0, 0, 1000.0, "fuel per engine start")              \
  X(PLANT_REAL, genset_best_fuel_per_elec_g_per_J, genset_best_fuel_per_elec_g_per_J, "g/J", 0.0, 0, PLANT_NO_MAX,   \
    "fuel per electrical energy at the best point (values the SOC change in fuel)")                                  \
  X(PLANT_REAL, ems_soc_low, ems_soc_low_frac, "-", 0.0, 0, 1.0, "SOC window low (time outside it is reported)")     \
  X(PLANT_REAL, ems_soc_high, ems_soc_high_frac, "-", 0.0, 0, 1.0, "SOC window high")                                \
  X(PLANT_REAL, dt_s, sim_dt_s, "s", 0.0, 1, 60.0, "simulation step")                                                 \
  X(PLANT_REAL, initial_soc, sim_initial_soc_frac, "-", 0.0, 0, 1.0, "battery SOC at the start of a run (fraction)")

#define PLANT_SCOOTER_ARRAYS(Y)                                                                                       \
  Y(motor_speed_rad_s, "rad/s", NULL, NULL, "motor speed") \
  Y(motor_drive_torque_Nm, "N*m", NULL, NULL, "motoring torque") \
  Y(motor_gen_torque_Nm, "N*m", NULL, NULL, "generating torque (magnitude)") \
  Y(motor_drive_loss_W, "W", "plant_motor_speed_rad_s", "plant_motor_drive_torque_Nm", "electrical loss while motoring (P_dis = tau w + loss)") \
  Y(motor_gen_loss_W, "W", "plant_motor_speed_rad_s", "plant_motor_gen_torque_Nm", "electrical loss while generating (P_reg = tau w - loss)") \
  Y(battery_soc_frac, "-", NULL, NULL, "battery state of charge (fraction)") \
  Y(battery_voc_V, "V", "plant_battery_soc_frac", NULL, "open-circuit voltage (one point: constant)") \
  Y(genset_power_W, "W", NULL, NULL, "electrical output") \
  Y(genset_fuel_rate_g_per_s, "g/s", "plant_genset_power_W", NULL, "fuel rate along the operating line (or the measured curve)")

/* PLANT_SCOOTER_<id>: the index of each table in plant_scooter_table(). */
#define PLANT_SCOOTER_ENUM_X_(kind, field, id, unit, lo, lo_open, hi, desc) PLANT_SCOOTER_##id,
#define PLANT_SCOOTER_ENUM_Y_(id, unit, x, y, desc) PLANT_SCOOTER_##id,
enum { PLANT_SCOOTER_SCALARS(PLANT_SCOOTER_ENUM_X_) PLANT_SCOOTER_ARRAYS(PLANT_SCOOTER_ENUM_Y_) PLANT_SCOOTER_TABLE_COUNT };

/* The spec of table `i` (0 <= i < PLANT_SCOOTER_TABLE_COUNT). */
static inline const plant_table_spec *plant_scooter_table(int i) {
#define PLANT_SCOOTER_SPEC_X_(kind, field, id, unit, lo, lo_open, hi, desc) \
  {"plant_" #id, unit, desc, kind, lo, lo_open, hi, {NULL, NULL}},
#define PLANT_SCOOTER_SPEC_Y_(id, unit, x, y, desc) {"plant_" #id, unit, desc, PLANT_REAL, 0.0, 0, 0.0, {x, y}},
  static const plant_table_spec specs[] = {PLANT_SCOOTER_SCALARS(PLANT_SCOOTER_SPEC_X_)
                                               PLANT_SCOOTER_ARRAYS(PLANT_SCOOTER_SPEC_Y_)};
#undef PLANT_SCOOTER_SPEC_X_
#undef PLANT_SCOOTER_SPEC_Y_
  return &specs[i];
}

/* Name and unit of table <id>, as two arguments ("plant_<id>", "<unit>"). */
#define PLANT_SCOOTER_NAME_UNIT(id) plant_scooter_table(PLANT_SCOOTER_##id)->name, plant_scooter_table(PLANT_SCOOTER_##id)->unit

#endif /* PLANT_SCOOTER_TABLES_H */
