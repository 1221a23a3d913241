/* The EV plant tables (ev/plant_tables.hpp: the set <name>_plant), declared
 * once. PLANT_EV_SCALARS(X) lists the scalars as
 *   X(kind, field, id, unit, min, min_open, max, description)
 * with `field` the member of the EV plant struct plant_ev (plant_ev.h), `id`
 * the table name without its "plant_" prefix (also the identifier the
 * emitted C header uses: <set>_plant_plant_<id>), and the bounds: where the
 * value comes straight from a config key they are the config schema's
 * (models/vehicle.cpp, models/brake_blend.cpp, ev/sim_params.cpp; the test
 * tests/unit/plant/test_plant_tables.cpp holds them together), elsewhere the
 * least the simulator needs (> 0 where it divides). PLANT_EV_ARRAYS(Y) lists
 * the axes, curves and maps as Y(id, unit, axis0, axis1, description), the
 * axes by table name (NULL past the rank; both NULL: an axis), an axis
 * before the tables over it; their checks are structural (rt_model/rt_plant.c).
 * The writer must put each array over the axes listed (add_plant_table
 * checks), calforge-rt reads it over them (rt_load_set.c) and the embedded
 * build rebuilds the set from them (rt_embedded.c).
 *
 * The order here is not the file's: the writer (ev/plant_tables.cpp) adds the
 * tables in its own order. Plain C99, valid C++. */
#ifndef PLANT_EV_TABLES_H
#define PLANT_EV_TABLES_H

#include "plant_tables.h"

#define PLANT_EV_SCALARS(X)                                                                                           \
  X(PLANT_REAL, mass_kg, vehicle_mass_kg, "kg", 0.0, 1, 100000.0, "vehicle mass m_v")                                \
  X(PLANT_REAL, rotating_mass_kg, rotating_mass_kg, "kg", 0.0, 0, 10000.0,                                          \
    "equivalent mass of the rotating parts m_rot (m_eq = m_v + m_rot)")                                              \
  X(PLANT_REAL, frontal_area_m2, frontal_area_m2, "m^2", 0.0, 1, 50.0, "frontal area A_f")                            \
  X(PLANT_REAL, drag_coefficient, drag_coefficient, "-", 0.0, 0, 3.0, "aerodynamic drag coefficient C_d")             \
  X(PLANT_REAL, wheel_radius_m, wheel_radius_m, "m", 0.0, 1, 3.0, "tyre rolling radius R_w")                          \
  X(PLANT_REAL, rolling_resistance, rolling_resistance, "-", 0.0, 0, 0.5, "rolling resistance coefficient c_rr")      \
  X(PLANT_REAL, air_density_kg_m3, air_density_kg_m3, "kg/m^3", 0.0, 1, 2.0, "air density")                          \
  X(PLANT_REAL, gravity_mps2, gravity_mps2, "m/s^2", 9.7, 0, 9.9, "gravitational acceleration")                      \
  X(PLANT_REAL, gear_ratio, gear_ratio, "-", 0.0, 1, 100.0, "motor speed / wheel speed")                              \
  X(PLANT_REAL, drivetrain_efficiency, drivetrain_efficiency, "-", 0.0, 1, 1.0, "drivetrain efficiency eta_trans")    \
  X(PLANT_REAL, kp_per_mps, driver_kp_per_mps, "1/(m/s)", 0.0, 0, PLANT_NO_MAX,                                      \
    "PI driver: pedal fraction per m/s of speed error")                                                              \
  X(PLANT_REAL, ki_per_m, driver_ki_per_m, "1/m", 0.0, 0, PLANT_NO_MAX,                                              \
    "PI driver: pedal fraction per m of integrated speed error")                                                     \
  X(PLANT_FLAG, feed_forward, driver_feed_forward, "-", 0.0, 0, 1.0,                                                 \
    "1: feed-forward of the force the reference needs, 0: pure PI")                                                  \
  X(PLANT_REAL, brake_capacity_N, brake_capacity_N, "N", 0.0, 1, 1e6, "most force the friction brake gives")        \
  X(PLANT_REAL, brake_pedal_gain_N, brake_pedal_gain_N, "N", 0.0, 1, 1e6,                                            \
    "G_brk: braking-force demand of a full brake pedal")                                                             \
  X(PLANT_FLAG, blend_passive_curve, blend_passive_curve, "-", 0.0, 0, 1.0,                                          \
    "passive braking model: 0 fixed brake power ratio (share), 1 pedal -> friction curve")                           \
  X(PLANT_REAL, blend_passive_regen_share, blend_passive_regen_share, "-", 0.0, 0, 1.0,                              \
    "passive share model: regen share BPR_p of the braking demand")                                                  \
  X(PLANT_REAL, blend_sample_time_s, blend_sample_time_s, "s", 0.0, 1, 10.0,                                         \
    "regen torque command sample period (zero-order hold)")                                                          \
  X(PLANT_REAL, blend_torque_rate_limit_Nm, blend_torque_rate_limit_Nm, "N*m", 0.0, 1, 10000.0,                      \
    "most change of the regen torque command per sample")                                                            \
  X(PLANT_REAL, dt_s, sim_dt_s, "s", 1e-4, 0, 1.0, "fixed simulation step")                                           \
  X(PLANT_REAL, initial_soc, sim_initial_soc_frac, "-", 0.0, 0, 1.0, "battery SOC at the start of a run (fraction)")  \
  X(PLANT_REAL, battery_capacity_Ah, battery_capacity_Ah, "A*h", 0.0, 1, PLANT_NO_MAX, "pack capacity")               \
  X(PLANT_REAL, battery_coulombic_eff, battery_coulombic_efficiency, "-", 0.0, 1, 1.0,                               \
    "coulombic efficiency (on charge)")                                                                              \
  X(PLANT_REAL, battery_voltage_min_V, battery_voltage_min_V, "V", 0.0, 0, PLANT_NO_MAX,                             \
    "pack terminal-voltage limit on discharge")                                                                      \
  X(PLANT_REAL, battery_discharge_current_max_A, battery_discharge_current_max_A, "A", 0.0, 1, PLANT_NO_MAX,         \
    "pack discharge-current limit")                                                                                  \
  X(PLANT_REAL, battery_connection_resistance_ohm, battery_connection_resistance_ohm, "ohm", 0.0, 0, 10.0,           \
    "inverter <-> battery connection resistance")                                                                     \
  X(PLANT_REAL, battery_temperature_C, battery_temperature_C, "degC", -40.0, 0, 80.0,                                 \
    "pack temperature the battery tables are for (the plane of a 3-D regen table the controller uses)")            \
  X(PLANT_FLAG, thermal_enabled, thermal_enabled, "-", 0.0, 0, 1.0,                                                   \
    "1: the pack warms (lumped thermal model, [battery.thermal] enabled), 0: it stays at battery_temperature_C")    \
  X(PLANT_REAL, thermal_heat_capacity_J_per_K, thermal_heat_capacity_J_per_K, "J/K", 0.0, 0, PLANT_NO_MAX,           \
    "pack heat capacity C (0: the cell data has no thermal model)")                                                  \
  X(PLANT_REAL, thermal_conductance_fan_off_W_per_K, thermal_conductance_fan_off_W_per_K, "W/K", 0.0, 0,             \
    PLANT_NO_MAX, "pack-to-ambient conductance with the fan off")                                                    \
  X(PLANT_REAL, thermal_conductance_fan_on_W_per_K, thermal_conductance_fan_on_W_per_K, "W/K", 0.0, 0, PLANT_NO_MAX, \
    "pack-to-ambient conductance with the fan on")                                                                   \
  X(PLANT_REAL, thermal_fan_on_C, thermal_fan_on_C, "degC", -40.0, 0, 120.0, "the cooling fan runs at or above this") \
  X(PLANT_REAL, thermal_ambient_C, thermal_ambient_C, "degC", -40.0, 0, 60.0, "ambient air ([battery.thermal])")

#define PLANT_EV_ARRAYS(Y)                                                                                            \
  Y(brake_pedal_frac, "-", NULL, NULL, "brake pedal position (0 .. 1)") \
  Y(brake_force_N, "N", "plant_brake_pedal_frac", NULL, "friction force on the whole car at a pedal position (friction_scale applied)") \
  Y(motor_speed_rad_s, "rad/s", NULL, NULL, "motor speed") \
  Y(motor_drive_torque_Nm, "N*m", NULL, NULL, "motoring torque") \
  Y(motor_gen_torque_Nm, "N*m", NULL, NULL, "generating torque (magnitude)") \
  Y(motor_drive_torque_max_Nm, "N*m", "plant_motor_speed_rad_s", NULL, "motoring torque limit over speed") \
  Y(motor_drive_loss_W, "W", "plant_motor_speed_rad_s", "plant_motor_drive_torque_Nm", "electrical loss while motoring (P_dis = tau w + loss)") \
  Y(motor_gen_loss_W, "W", "plant_motor_speed_rad_s", "plant_motor_gen_torque_Nm", "electrical loss while generating (P_reg = tau w - loss)") \
  Y(battery_soc_frac, "-", NULL, NULL, "battery state of charge (fraction)") \
  Y(battery_voc_V, "V", "plant_battery_soc_frac", NULL, "pack open-circuit voltage") \
  Y(battery_r_dis_ohm, "ohm", "plant_battery_soc_frac", NULL, "pack resistance while discharging") \
  Y(battery_r_chg_ohm, "ohm", "plant_battery_soc_frac", NULL, "pack resistance while charging") \
  Y(battery_data_temperature_C, "degC", NULL, NULL, "temperatures of the cell data's columns (a pack that warms)") \
  Y(battery_voc_by_temperature_V, "V", "plant_battery_data_temperature_C", "plant_battery_soc_frac", "pack open-circuit voltage over (data temperature, SOC)") \
  Y(battery_r_dis_by_temperature_ohm, "ohm", "plant_battery_data_temperature_C", "plant_battery_soc_frac", "pack resistance while discharging over (data temperature, SOC)") \
  Y(battery_r_chg_by_temperature_ohm, "ohm", "plant_battery_data_temperature_C", "plant_battery_soc_frac", "pack resistance while charging over (data temperature, SOC)") \
  Y(battery_capacity_by_temperature_Ah, "A*h", "plant_battery_data_temperature_C", NULL, "pack capacity over data temperature") \
  Y(battery_coulombic_eff_by_temperature, "-", "plant_battery_data_temperature_C", NULL, "coulombic efficiency (on charge) over data temperature")

/* PLANT_EV_<id>: the index of each table in plant_ev_table(). */
#define PLANT_EV_ENUM_X_(kind, field, id, unit, lo, lo_open, hi, desc) PLANT_EV_##id,
#define PLANT_EV_ENUM_Y_(id, unit, x, y, desc) PLANT_EV_##id,
enum { PLANT_EV_SCALARS(PLANT_EV_ENUM_X_) PLANT_EV_ARRAYS(PLANT_EV_ENUM_Y_) PLANT_EV_TABLE_COUNT };

/* The spec of table `i` (0 <= i < PLANT_EV_TABLE_COUNT). */
static inline const plant_table_spec *plant_ev_table(int i) {
#define PLANT_EV_SPEC_X_(kind, field, id, unit, lo, lo_open, hi, desc) {"plant_" #id, unit, desc, kind, lo, lo_open, hi, {NULL, NULL}},
#define PLANT_EV_SPEC_Y_(id, unit, x, y, desc) {"plant_" #id, unit, desc, PLANT_REAL, 0.0, 0, 0.0, {x, y}},
  static const plant_table_spec specs[] = {PLANT_EV_SCALARS(PLANT_EV_SPEC_X_) PLANT_EV_ARRAYS(PLANT_EV_SPEC_Y_)};
#undef PLANT_EV_SPEC_X_
#undef PLANT_EV_SPEC_Y_
  return &specs[i];
}

/* Name and unit of table <id>, as two arguments ("plant_<id>", "<unit>"). */
#define PLANT_EV_NAME_UNIT(id) plant_ev_table(PLANT_EV_##id)->name, plant_ev_table(PLANT_EV_##id)->unit

#endif /* PLANT_EV_TABLES_H */
