#include "ems/scooter_plant_tables.hpp"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/plant_table_add.hpp"
#include "plant_scooter_tables.h"

namespace cf {

TableSet scooter_plant_table_set(const ScooterModel& m) {
  const ScooterConfig& c = m.config;
  TableSet set;
  set.name = m.name + "_fuzzy_plant";  // the plant of the table set <name>_fuzzy, as ev/plant_tables
  set.description = "Plant of calforge-rt's scooter mode (vehicle, transmission, motor, battery, genset) of " +
                    m.provenance.config_name;
  set.provenance = m.provenance;
  // Body and road load (SPEC B.1, paper eqs 5-9), transmission.
  const ScooterVehicleParams& v = c.vehicle;
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_scooter_mass_kg), v.mass_kg);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_road_load_A_N), road_load_A_N(v));
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_road_load_B_N_per_kmh2),
         road_load_B_N_per_kmh2(v));
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_gravity_mps2), v.gravity_mps2);
  const ScooterDrivetrain& d = m.drivetrain;
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_gear_ratio), d.ratio);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_drivetrain_efficiency), d.efficiency);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_wheel_radius_m), d.wheel_radius_m);
  // Motor (SPEC B.1, B.5): envelope and the scaled loss maps.
  const ScooterMotor& mo = m.motor;
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_motor_torque_max_Nm), mo.torque_max_Nm);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_motor_power_max_W), mo.power_max_W);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_motor_speed_max_rad_s), mo.speed_max_rad_s);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_motor_regen), mo.regen ? 1.0 : 0.0);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_motor_ideal), mo.ideal ? 1.0 : 0.0);
  const Lut2& de = mo.map.drive_loss_W;
  const Lut2& ge = mo.map.gen_loss_W;
  if (de.x().values() != ge.x().values())
    throw std::logic_error("scooter_plant_table_set: drive and generating maps on different speed axes");
  const TableAxis w = plant_axis(plant_scooter_table(PLANT_SCOOTER_motor_speed_rad_s), de.x().values());
  const TableAxis td = plant_axis(plant_scooter_table(PLANT_SCOOTER_motor_drive_torque_Nm), de.y().values());
  const TableAxis tg = plant_axis(plant_scooter_table(PLANT_SCOOTER_motor_gen_torque_Nm), ge.y().values());
  add_plant_table(set, plant_scooter_table(PLANT_SCOOTER_motor_drive_loss_W), {w, td},
      de.values());
  add_plant_table(set, plant_scooter_table(PLANT_SCOOTER_motor_gen_loss_W), {w, tg},
      ge.values());
  // Rint battery (paper eqs 11-12); a constant V_oc is a curve of one point.
  const ScooterBattery& b = m.battery;
  const TableAxis soc = plant_axis(plant_scooter_table(PLANT_SCOOTER_battery_soc_frac), b.voc_V.axis().values());
  add_plant_table(set, plant_scooter_table(PLANT_SCOOTER_battery_voc_V), {soc},
      b.voc_V.values());
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_battery_r_ohm), b.r_ohm);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_battery_capacity_As), b.capacity_As);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_battery_charge_current_max_A), b.charge_current_max_A);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_battery_discharge_current_max_A), b.discharge_current_max_A);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_battery_soc_min_frac), b.soc_min);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_battery_soc_max_frac), b.soc_max);
  // Engine-generator (SPEC B.1, B.5): effective range, dynamics, fuel curve.
  const Genset& g = m.genset;
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_genset_power_min_W), g.power_min_W);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_genset_power_max_W),
         g.power_max_W);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_genset_efficiency), g.efficiency);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_genset_rate_limit_W_per_s), g.rate_limit_W_per_s);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_genset_time_constant_s), g.time_constant_s);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_genset_start_fuel_g), g.start_fuel_g);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_genset_best_fuel_per_elec_g_per_J), g.best_fuel_per_elec_g_per_J);
  const TableAxis gp = plant_axis(plant_scooter_table(PLANT_SCOOTER_genset_power_W), g.fuel_rate_g_per_s.axis().values());
  add_plant_table(set, plant_scooter_table(PLANT_SCOOTER_genset_fuel_rate_g_per_s), {gp},
      g.fuel_rate_g_per_s.values());
  // Energy manager window and the run defaults.
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_ems_soc_low_frac), c.ems.soc_low);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_ems_soc_high_frac), c.ems.soc_high);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_sim_dt_s), c.ems.dt_s);
  add_plant_scalar(set, plant_scooter_table(PLANT_SCOOTER_sim_initial_soc_frac), c.ems.soc0);
  mark_plant(set);
  return set;
}

}  // namespace cf
