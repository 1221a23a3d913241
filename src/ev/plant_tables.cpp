#include "ev/plant_tables.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "core/plant_table_add.hpp"
#include "models/brake_blend.hpp"
#include "plant_ev_tables.h"
#include "models/longitudinal.hpp"

namespace cf {

TableSet plant_table_set(const EvModel& m) {
  const EvConfig& c = m.config;
  TableSet set;
  set.name = m.name + "_plant";
  set.description = "Plant of the runtime simulator calforge-rt (vehicle, driver, brake, motor, battery) of " +
                    m.provenance.config_name;
  set.provenance = m.provenance;
  // Vehicle and drivetrain (SPEC A.1, A.2).
  const VehicleParams& v = c.vehicle;
  add_plant_scalar(set, plant_ev_table(PLANT_EV_vehicle_mass_kg), v.mass_kg);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_rotating_mass_kg), v.rotating_mass_kg);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_frontal_area_m2), v.frontal_area_m2);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_drag_coefficient), v.drag_coefficient);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_wheel_radius_m), v.wheel_radius_m);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_rolling_resistance), v.rolling_resistance);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_air_density_kg_m3), v.air_density_kg_m3);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_gravity_mps2), v.gravity_mps2);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_gear_ratio), c.drivetrain.gear_ratio);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_drivetrain_efficiency), c.drivetrain.efficiency);
  // Driver (SPEC A.3), SI gains.
  add_plant_scalar(set, plant_ev_table(PLANT_EV_driver_kp_per_mps), c.driver.kp_per_mps);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_driver_ki_per_m), c.driver.ki_per_m);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_driver_feed_forward),
         c.driver.feed_forward ? 1.0 : 0.0);
  // Friction brake and blending (SPEC A.6), scaled as the runtime gets them.
  const cf_blend_params bp = make_blend_params(c.brake, c.blending, v, c.drivetrain, Braking::kActive, m.name);
  const TableAxis pedal = plant_axis(plant_ev_table(PLANT_EV_brake_pedal_frac),
                        std::vector<double>(bp.curve_pedal, bp.curve_pedal + bp.curve_n));
  add_plant_table(set, plant_ev_table(PLANT_EV_brake_force_N),
      {pedal}, std::vector<double>(bp.curve_force_N, bp.curve_force_N + bp.curve_n));
  add_plant_scalar(set, plant_ev_table(PLANT_EV_brake_capacity_N),
         bp.friction_capacity_N);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_brake_pedal_gain_N), c.driver.brake_gain_N);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_blend_passive_curve), bp.passive_model == CF_PASSIVE_CURVE ? 1.0 : 0.0);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_blend_passive_regen_share), bp.passive_regen_share);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_blend_sample_time_s),
         c.blending.sample_time_s);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_blend_torque_rate_limit_Nm),
         c.blending.torque_rate_limit_Nm);
  // Simulation defaults.
  add_plant_scalar(set, plant_ev_table(PLANT_EV_sim_dt_s), c.simulation.dt_s);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_sim_initial_soc_frac), c.simulation.initial_soc);
  // Motor + inverter (SPEC A.4, B.5), the scaled model's loss maps.
  const Motor& mo = m.motor;
  const TableAxis w = plant_axis(plant_ev_table(PLANT_EV_motor_speed_rad_s), mo.drive_torque_max_Nm.axis().values());
  const TableAxis td = plant_axis(plant_ev_table(PLANT_EV_motor_drive_torque_Nm), mo.drive_loss_W.y().values());
  const TableAxis tg = plant_axis(plant_ev_table(PLANT_EV_motor_gen_torque_Nm),
                     mo.gen_loss_W.y().values());
  add_plant_table(set, plant_ev_table(PLANT_EV_motor_drive_torque_max_Nm), {w},
      mo.drive_torque_max_Nm.values());
  add_plant_table(set, plant_ev_table(PLANT_EV_motor_drive_loss_W), {w, td},
      mo.drive_loss_W.values());
  add_plant_table(set, plant_ev_table(PLANT_EV_motor_gen_loss_W), {w, tg},
      mo.gen_loss_W.values());
  // Rint battery pack (SPEC A.5) at the configured temperature.
  const BatteryPack& b = m.pack;
  const TableAxis soc = plant_axis(plant_ev_table(PLANT_EV_battery_soc_frac),
                      b.voc_V.axis().values());
  add_plant_table(set, plant_ev_table(PLANT_EV_battery_voc_V), {soc}, b.voc_V.values());
  add_plant_table(set, plant_ev_table(PLANT_EV_battery_r_dis_ohm), {soc}, b.r_dis_ohm.values());
  add_plant_table(set, plant_ev_table(PLANT_EV_battery_r_chg_ohm), {soc}, b.r_chg_ohm.values());
  add_plant_scalar(set, plant_ev_table(PLANT_EV_battery_capacity_Ah), b.capacity_Ah);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_battery_coulombic_efficiency), b.coulombic_eff);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_battery_voltage_min_V), b.voltage_min_V);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_battery_discharge_current_max_A), b.discharge_current_max_A);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_battery_connection_resistance_ohm),
         b.connection_resistance_ohm);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_battery_temperature_C), b.temperature_C);
  // A pack that warms (issue 21): the pack at each temperature of the cell
  // data, and the lumped thermal model (zeros when the data has none).
  const BatteryPackOverTemperature& cols = m.pack_columns;
  const TableAxis tcol = plant_axis(plant_ev_table(PLANT_EV_battery_data_temperature_C), cols.temperature_C);
  add_plant_table(set, plant_ev_table(PLANT_EV_battery_voc_by_temperature_V), {tcol, soc}, cols.voc_V);
  add_plant_table(set, plant_ev_table(PLANT_EV_battery_r_dis_by_temperature_ohm), {tcol, soc}, cols.r_dis_ohm);
  add_plant_table(set, plant_ev_table(PLANT_EV_battery_r_chg_by_temperature_ohm), {tcol, soc}, cols.r_chg_ohm);
  add_plant_table(set, plant_ev_table(PLANT_EV_battery_capacity_by_temperature_Ah), {tcol}, cols.capacity_Ah);
  add_plant_table(set, plant_ev_table(PLANT_EV_battery_coulombic_eff_by_temperature), {tcol}, cols.coulombic_eff);
  const plant_pack_thermal th = m.thermal ? m.thermal->kernel : plant_pack_thermal{};
  const BatteryThermalParams& tp = m.config.battery.thermal;
  add_plant_scalar(set, plant_ev_table(PLANT_EV_thermal_enabled), tp.enabled ? 1.0 : 0.0);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_thermal_heat_capacity_J_per_K), th.heat_capacity_J_per_K);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_thermal_conductance_fan_off_W_per_K), th.conductance_fan_off_W_per_K);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_thermal_conductance_fan_on_W_per_K), th.conductance_fan_on_W_per_K);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_thermal_fan_on_C), m.thermal ? th.fan_on_C : 120.0);
  add_plant_scalar(set, plant_ev_table(PLANT_EV_thermal_ambient_C), tp.ambient_C);
  mark_plant(set);
  return set;
}

}  // namespace cf
