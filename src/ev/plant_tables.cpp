#include "ev/plant_tables.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "models/brake_blend.hpp"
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
  set.add_scalar("plant_vehicle_mass_kg", "kg", "vehicle mass m_v", v.mass_kg);
  set.add_scalar("plant_wheel_mass_kg", "kg", "mass of each of the 4 wheels m_w (m_eq = m_v + 4 m_w)", v.wheel_mass_kg);
  set.add_scalar("plant_frontal_area_m2", "m^2", "frontal area A_f", v.frontal_area_m2);
  set.add_scalar("plant_drag_coefficient", "-", "aerodynamic drag coefficient C_d", v.drag_coefficient);
  set.add_scalar("plant_wheel_radius_m", "m", "tyre rolling radius R_w", v.wheel_radius_m);
  set.add_scalar("plant_rolling_resistance", "-", "rolling resistance coefficient c_rr", v.rolling_resistance);
  set.add_scalar("plant_air_density_kg_m3", "kg/m^3", "air density", v.air_density_kg_m3);
  set.add_scalar("plant_gravity_mps2", "m/s^2", "gravitational acceleration", v.gravity_mps2);
  set.add_scalar("plant_gear_ratio", "-", "motor speed / wheel speed", c.drivetrain.gear_ratio);
  set.add_scalar("plant_drivetrain_efficiency", "-", "drivetrain efficiency eta_trans", c.drivetrain.efficiency);
  // Driver (SPEC A.3), SI gains.
  set.add_scalar("plant_driver_kp_per_mps", "1/(m/s)", "PI driver: pedal fraction per m/s of speed error", c.driver.kp_per_mps);
  set.add_scalar("plant_driver_ki_per_m", "1/m", "PI driver: pedal fraction per m of integrated speed error", c.driver.ki_per_m);
  set.add_scalar("plant_driver_feed_forward", "-", "1: feed-forward of the force the reference needs, 0: pure PI",
         c.driver.feed_forward ? 1.0 : 0.0);
  // Friction brake and blending (SPEC A.6), scaled as the runtime gets them.
  const cf_blend_params bp = make_blend_params(c.brake, c.blending, v, c.drivetrain, Braking::kActive, m.name);
  const TableAxis pedal{"plant_brake_pedal_frac", "-", "brake pedal position (0 .. 1)",
                        std::vector<double>(bp.curve_pedal, bp.curve_pedal + bp.curve_n)};
  set.add("plant_brake_force_N", "N", "friction force on the whole car at a pedal position (friction_scale applied)",
      {pedal}, std::vector<double>(bp.curve_force_N, bp.curve_force_N + bp.curve_n));
  set.add_scalar("plant_brake_capacity_N", "N", "most force the friction brake gives (friction_scale applied)",
         bp.friction_capacity_N);
  set.add_scalar("plant_brake_pedal_gain_N", "N", "G_brk: friction force of a full brake pedal", brake_pedal_gain_N(c.brake));
  set.add_scalar("plant_blend_sample_time_s", "s", "regen torque command sample period (zero-order hold)",
         c.blending.sample_time_s);
  set.add_scalar("plant_blend_torque_rate_limit_Nm", "N*m", "most change of the regen torque command per sample",
         c.blending.torque_rate_limit_Nm);
  // Simulation defaults.
  set.add_scalar("plant_sim_dt_s", "s", "fixed simulation step", c.simulation.dt_s);
  set.add_scalar("plant_sim_initial_soc_frac", "-", "battery SOC at the start of a run (fraction)", c.simulation.initial_soc);
  // Motor + inverter (SPEC A.4), the scaled model's tables.
  const Motor& mo = m.motor;
  const TableAxis w{"plant_motor_speed_rad_s", "rad/s", "motor speed", mo.drive_torque_max_Nm.axis().values()};
  const TableAxis td{"plant_motor_drive_torque_Nm", "N*m", "motoring torque", mo.drive_efficiency.y().values()};
  const TableAxis tg{"plant_motor_gen_torque_Nm", "N*m", "generating torque (magnitude)",
                     mo.gen_efficiency.y().values()};
  set.add("plant_motor_drive_torque_max_Nm", "N*m", "motoring torque limit over speed", {w},
      mo.drive_torque_max_Nm.values());
  set.add("plant_motor_drive_efficiency", "-", "motoring efficiency (mechanical out / electrical in)", {w, td},
      mo.drive_efficiency.values());
  set.add("plant_motor_gen_efficiency", "-", "generating efficiency (electrical out / mechanical in)", {w, tg},
      mo.gen_efficiency.values());
  // Rint battery pack (SPEC A.5) at the configured temperature.
  const BatteryPack& b = m.pack;
  const TableAxis soc{"plant_battery_soc_frac", "-", "battery state of charge (fraction)",
                      b.voc_V.axis().values()};
  set.add("plant_battery_voc_V", "V", "pack open-circuit voltage", {soc}, b.voc_V.values());
  set.add("plant_battery_r_dis_ohm", "ohm", "pack resistance while discharging", {soc}, b.r_dis_ohm.values());
  set.add("plant_battery_r_chg_ohm", "ohm", "pack resistance while charging", {soc}, b.r_chg_ohm.values());
  set.add_scalar("plant_battery_capacity_Ah", "A*h", "pack capacity", b.capacity_Ah);
  set.add_scalar("plant_battery_coulombic_efficiency", "-", "coulombic efficiency (on charge)", b.coulombic_eff);
  set.add_scalar("plant_battery_voltage_min_V", "V", "pack terminal-voltage limit on discharge", b.voltage_min_V);
  set.add_scalar("plant_battery_discharge_current_max_A", "A", "pack discharge-current limit", b.discharge_current_max_A);
  set.add_scalar("plant_battery_connection_resistance_ohm", "ohm", "inverter <-> battery connection resistance",
         b.connection_resistance_ohm);
  mark_plant(set);
  return set;
}

}  // namespace cf
