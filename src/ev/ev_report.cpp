#include "ev/ev_report.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace cf {

namespace {
constexpr double kKmh = PLANT_KMH_PER_MPS;

std::string num_sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

nlohmann::ordered_json sim_result_json(const SimResult& r) {
  const plant_ev_ledger* L = &r.ledger;
  nlohmann::ordered_json j;
  j["cycle"] = r.cycle;
  j["braking"] = braking_name(r.braking);
  nlohmann::ordered_json* into = &j;  // the object the fields go to
#define CF_JSON_FIELD(key, kind, value) (*into)[key] = plant_report_##kind(value);
  PLANT_EV_REPORT_FIELDS(CF_JSON_FIELD, r, L, r.stops.size())
  if (r.thermal.enabled) {  // issue 21: only with the thermal model, so a fixed-temperature run reads as before
    nlohmann::ordered_json t;
    into = &t;
    PLANT_EV_THERMAL_REPORT_FIELDS(CF_JSON_FIELD, r.thermal)
    j["battery_thermal"] = t;
  }
#undef CF_JSON_FIELD
  return j;
}

std::string sim_result_text(const SimResult& r, const std::string& config_name) {
  const EnergyLedger& L = r.ledger;
  std::ostringstream o;
  auto kj = [](double J) { return fixed(J / 1000.0, 1) + " kJ"; };
  o << "ev simulate: " << config_name << ", cycle " << r.cycle << ", " << braking_name(r.braking) << " braking, dt "
    << fixed(r.dt_s, 4) << " s (" << r.steps << " steps)\n";
  o << "duration " << fixed(r.duration_s, 1) << " s, distance " << fixed(r.distance_m / 1000.0, 3) << " km, "
    << r.stops.size() << " stops\n";
  o << "E_dis " << kj(L.e_dis_J) << ", E_reg " << kj(L.e_reg_J) << ", ERR " << fixed(L.err_pct(), 2) << " %\n";
  o << "at the wheels: traction " << kj(L.e_traction_J) << ", aero " << kj(L.e_aero_J) << ", rolling "
    << kj(L.e_roll_J) << ", grade " << kj(L.e_grade_J) << ", friction brake " << kj(L.e_brake_friction_J)
    << ", regen brake " << kj(L.e_brake_regen_wheel_J) << ", dE_kin " << kj(L.delta_kinetic_J()) << "\n";
  o << "kinetic energy at the start of the stops: " << kj(r.e_kin_stops_J) << "\n";
  o << "losses: drivetrain " << kj(L.e_drivetrain_loss_J) << ", motor+inverter " << kj(L.e_motor_loss_J)
    << ", battery I^2R " << kj(L.e_i2r_loss_J) << ", connection " << kj(L.e_connection_loss_J) << "\n";
  o << "battery terminals: out " << kj(L.e_battery_out_J) << ", in " << kj(L.e_battery_in_J) << "; SOC "
    << fixed(r.soc_start * 100.0, 3) << " -> " << fixed(r.soc_end * 100.0, 3) << " %\n";
  o << "speed error: RMS " << fixed(r.speed_error_rms_mps * kKmh, 3) << " km/h, max "
    << fixed(r.speed_error_max_mps * kKmh, 3) << " km/h\n";
  o << "energy balance: wheel " << num_sci(L.wheel_balance().rel_error) << ", powertrain "
    << num_sci(L.powertrain_balance().rel_error) << " of the largest term; flagged steps " << L.flagged_steps << "\n";
  const BatteryThermalResult& th = r.thermal;
  if (th.enabled) {
    o << "battery temperature: " << fixed(th.temperature_start_C, 3) << " -> " << fixed(th.temperature_end_C, 3)
      << " C (max " << fixed(th.temperature_max_C, 3) << " C), ambient " << fixed(th.ambient_C, 1) << " C, fan on "
      << fixed(th.fan_on_s, 1) << " s\n";
    o << "battery heat: I^2R " << kj(th.heat_joule_J) << " = stored " << kj(th.heat_stored_J) << " + to the air "
      << kj(th.heat_out_J) << " (balance " << num_sci(thermal_balance_rel_error(th)) << ")\n";
    if (th.outside_data_s > 0.0)
      o << "WARNING: the pack spent " << fixed(th.outside_data_s, 1)
        << " s outside the cell data's temperatures; its parameters were held at the nearest column\n";
  }
  if (r.speed_error_rms_mps * kKmh > kTrackingRmsLimit_kmh)
    o << "WARNING: speed-tracking RMS error above " << fixed(kTrackingRmsLimit_kmh, 1)
      << " km/h: the driver does not follow the cycle and these energies are not to be trusted\n";
  if (L.flagged_steps > 0)
    o << "WARNING: " << L.flagged_steps << " steps asked more power than the battery can give (delivered P_max)\n";
  return o.str();
}

TableSet trace_table_set(const SimResult& r, const Provenance& provenance) {
  const SimTrace& t = r.trace;
  if (t.time_s.size() != r.steps) throw std::logic_error("trace_table_set: the run recorded no trace");
  TableSet set;
  set.name = "ev_trace";
  set.description = "EV run: cycle " + r.cycle + ", " + braking_name(r.braking) + " braking, dt " +
                    fixed(r.dt_s, 6) + " s; values at the start of each step (forces, torques and battery "
                    "quantities are the step's)";
  set.provenance = provenance;
  const TableAxis time{"time_s", "s", "time at the start of the step", t.time_s};
  auto add = [&](const char* name, const char* unit, const char* desc, const std::vector<double>& v) {
    set.add(name, unit, desc, {time}, v);
  };
  add("speed_ref_kmh", "km/h", "reference (cycle) speed", t.speed_ref_kmh);
  add("speed_kmh", "km/h", "actual vehicle speed", t.speed_kmh);
  add("motor_torque_Nm", "N*m", "motor torque (> 0 driving, < 0 regenerating)", t.motor_torque_Nm);
  add("motor_speed_rpm", "rpm", "motor speed", t.motor_speed_rpm);
  add("regen_force_N", "N", "regenerative braking force at the wheels", t.regen_force_N);
  add("friction_force_N", "N", "friction braking force at the wheels", t.friction_force_N);
  add("regen_limit_Nm", "N*m", "regen torque limit tau*(SOC, speed) looked up (0 when not braking)",
      t.regen_limit_Nm);
  add("battery_power_W", "W", "battery terminal power (> 0 discharging)", t.battery_power_W);
  add("battery_current_A", "A", "battery current (> 0 discharging)", t.battery_current_A);
  add("battery_voltage_V", "V", "battery terminal voltage", t.battery_voltage_V);
  add("soc_pct", "%", "battery state of charge", t.soc_pct);
  add("battery_temperature_C", "C", "battery pack temperature (fixed without the thermal model)",
      t.battery_temperature_C);
  return set;
}

}  // namespace cf
