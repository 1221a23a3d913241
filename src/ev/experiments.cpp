#include "ev/experiments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/format.hpp"

namespace cf {

namespace {
constexpr double kKmh = 3.6;
constexpr double kStopFromKmh[] = {30.0, 60.0, 90.0};
constexpr double kStopDurationS[] = {10.0, 15.0, 20.0};  // SPEC A.9.4
const char* const kCycles[] = {"ftp75", "ece15", "ece_r40"};
constexpr double kTableValueStopS[] = {10.0, 15.0, 20.0};  // item 4: the 90 km/h stops

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
// v rounded to 1/per: dividing by the power of ten (not multiplying by its
// inverse) gives the double nearest the decimal, which prints short.
double round_to(double v, double per) { return std::round(v * per) / per; }
double r_J(double v) { return round_to(v, 1e3); }
double r_pct(double v) { return round_to(v, 1e6); }

// A row's battery extremes (SPEC A.11 item 4), each with its limit beside it
// when `e` is given.
void put_battery(nlohmann::ordered_json& row, const BatteryExtremes& b, const EvExperiments* e) {
  row["charge_current_max_A"] = round_to(b.charge_current_max_A, 1e6);
  if (e) row["charge_current_limit_A"] = e->charge_current_limit_A;
  row["terminal_voltage_max_V"] = round_to(b.terminal_voltage_max_V, 1e6);
  if (e) row["voltage_limit_V"] = e->voltage_limit_V;
  row["over_charge_current_s"] = round_to(b.over_charge_current_s, 1e6);
  row["over_voltage_s"] = round_to(b.over_voltage_s, 1e6);
}

// Right-aligned cell of width w.
std::string cell(const std::string& s, std::size_t w) { return s.size() >= w ? s : std::string(w - s.size(), ' ') + s; }
std::string kj(double J) { return fixed(J / 1000.0, 2) + " kJ"; }
}  // namespace

Cycle constant_slope_stop(double v0, double stop_s, double run_s) {
  Cycle c;
  c.name = "stop_" + fixed(v0 * kKmh, 0) + "kmh_" + fixed(stop_s, 0) + "s";
  c.time_s = {0.0, run_s - stop_s, run_s};
  c.speed_mps = {v0, v0, 0.0};
  c.grade_rad = {0.0, 0.0, 0.0};
  return c;
}

Cycle capped_cycle(const Cycle& cycle, double v_max) {
  Cycle c = cycle;
  c.name = cycle.name + "_capped_" + fixed(v_max * kKmh, 0) + "kmh";
  for (double& v : c.speed_mps) v = std::min(v, v_max);
  return c;
}

bool EvStopExperiment::followed() const { return speed_error_max_kmh <= kStopFollowedKmh; }

std::optional<double> EvCycleExperiment::e_reg_ratio() const {
  if (!(passive.ledger.e_reg_J > 0.0)) return std::nullopt;
  return active.ledger.e_reg_J / passive.ledger.e_reg_J;
}

EvExperiments run_ev_experiments(const EvModel& model, const RegenLimit& limit) {
  EvExperiments e;
  e.config = model.name;
  for (double v0_kmh : kStopFromKmh) {
    for (double T : kStopDurationS) {
      const Cycle c = constant_slope_stop(v0_kmh / kKmh, T);
      for (Braking b : {Braking::kPassive, Braking::kActive}) {
        SimOptions o;
        o.braking = b;
        const SimResult r = simulate_ev(model, limit, c, o);
        EvStopExperiment s;
        s.v0_kmh = v0_kmh;
        s.stop_s = T;
        s.braking = b;
        const StopRecord& st = r.stops.at(0);
        s.e_kin_J = st.e_kin_start_J;
        s.e_aero_J = st.e_aero_J;
        s.e_roll_J = st.e_roll_J;
        s.e_recoverable_J = st.recoverable_J();
        s.e_reg_stop_J = st.e_reg_J;
        s.e_reg_J = r.ledger.e_reg_J;
        s.e_dis_J = r.ledger.e_dis_J;
        s.err_pct = r.ledger.err_pct();
        s.speed_error_max_kmh = r.speed_error_max_mps * kKmh;
        e.stops.push_back(s);
      }
      EvStopExperiment& p = e.stops[e.stops.size() - 2];
      EvStopExperiment& a = e.stops.back();
      if (p.e_reg_stop_J > 0.0) p.e_reg_ratio = a.e_reg_ratio = a.e_reg_stop_J / p.e_reg_stop_J;
    }
  }
  for (const char* name : kCycles) {
    const Cycle c = load_cycle(name);
    check_cycle_reachable(model, c, name);
    EvCycleExperiment ce;
    ce.cycle = name;
    SimOptions o;
    o.braking = Braking::kPassive;
    ce.passive = simulate_ev(model, limit, c, o);
    o.braking = Braking::kActive;
    ce.active = simulate_ev(model, limit, c, o);
    e.cycles.push_back(std::move(ce));
  }
  const Cycle udds = load_cycle("udds");
  check_cycle_reachable(model, udds, "udds");
  SimOptions o;
  o.braking = Braking::kPassive;
  const SimResult r = simulate_ev(model, limit, udds, o);
  e.udds.e_brake_friction_J = r.ledger.e_brake_friction_J;
  e.udds.e_brake_regen_wheel_J = r.ledger.e_brake_regen_wheel_J;
  e.udds.e_brake_total_wheel_J = r.ledger.e_brake_friction_J + r.ledger.e_brake_regen_wheel_J;
  e.udds.e_kin_stops_J = r.e_kin_stops_J;
  e.udds.stops = r.stops.size();
  e.udds.distance_km = r.distance_m / 1000.0;
  e.udds.speed_error_rms_kmh = r.speed_error_rms_mps * kKmh;

  // 4. What the optimal table buys: the same active runs under the
  // generating-torque curve alone. US06 (129 km/h) is capped at the car's
  // top speed, whole km/h, so that the shipped gear can run it.
  const RegenLimit curve = regen_limit_generating_curve(model.motor);
  e.charge_current_limit_A = model.pack.charge_current_max_A;
  e.voltage_limit_V = model.pack.voltage_max_V;
  std::vector<Cycle> runs{load_cycle("ftp75")};
  const Cycle us06 = load_cycle("us06");
  runs.push_back(capped_cycle(us06, std::floor(top_speed_mps(model) * kKmh) / kKmh));
  for (double T : kTableValueStopS) runs.push_back(constant_slope_stop(90.0 / kKmh, T));
  for (const Cycle& c : runs) {
    check_cycle_reachable(model, c, c.name);
    SimOptions active;
    active.braking = Braking::kActive;
    e.table_value.push_back({c.name, simulate_ev(model, limit, c, active), simulate_ev(model, curve, c, active)});
  }

  // 5. Over battery temperature: FTP-75 and the capped US06 of item 4.
  e.table_temperatures_C = limit.temperature_C;
  e.table_temperature_C = model.config.battery.temperature_C;
  if (model.thermal) {
    for (const Cycle* c : {&runs[0], &runs[1]})
      for (double ambient : kExperimentAmbientsC)
        for (bool thermal : {false, true}) {
          SimOptions at;
          at.braking = Braking::kActive;
          at.ambient_C = ambient;
          at.thermal = thermal;
          e.battery_temperature.push_back({c->name, ambient, thermal, simulate_ev(model, limit, *c, at)});
        }
    // 6. What the temperature axis buys: a high SOC, where the voltage limit
    // binds and a cold pack takes far less torque.
    if (limit.has_temperature_axis()) {
      const RegenLimit plane = limit.plane_at(e.table_temperature_C);
      for (const Cycle* c : {&runs[0], &runs[1]})
        for (double ambient : kTemperatureAxisAmbientsC) {
          SimOptions at;
          at.braking = Braking::kActive;
          at.ambient_C = ambient;
          at.thermal = true;
          at.initial_soc = kTemperatureAxisSoc;
          e.temperature_axis_value.push_back(
              {c->name, ambient, simulate_ev(model, limit, *c, at), simulate_ev(model, plane, *c, at)});
        }
    }
  }
  return e;
}

nlohmann::ordered_json ev_experiments_json(const EvExperiments& e) {
  nlohmann::ordered_json j;
  j["config"] = e.config;
  j["stops"] = nlohmann::ordered_json::array();
  for (const auto& s : e.stops) {
    nlohmann::ordered_json row;
    row["from_speed_kmh"] = s.v0_kmh;
    row["stop_duration_s"] = s.stop_s;
    row["braking"] = braking_name(s.braking);
    row["e_kin_J"] = r_J(s.e_kin_J);
    row["e_aero_J"] = r_J(s.e_aero_J);
    row["e_roll_J"] = r_J(s.e_roll_J);
    row["e_recoverable_J"] = r_J(s.e_recoverable_J);
    row["e_reg_stop_J"] = r_J(s.e_reg_stop_J);
    row["e_reg_J"] = r_J(s.e_reg_J);
    row["e_dis_J"] = r_J(s.e_dis_J);
    row["err_pct"] = r_pct(s.err_pct);
    row["speed_error_max_kmh"] = r_pct(s.speed_error_max_kmh);
    row["followed"] = s.followed();
    if (s.e_reg_ratio) row["e_reg_active_over_passive"] = round_to(*s.e_reg_ratio, 1e9);
    else row["e_reg_active_over_passive"] = nullptr;  // passive recovers nothing
    j["stops"].push_back(row);
  }
  j["cycles"] = nlohmann::ordered_json::array();
  for (const auto& c : e.cycles) {
    for (const SimResult* r : {&c.passive, &c.active}) {
      nlohmann::ordered_json row;
      row["cycle"] = c.cycle;
      row["braking"] = braking_name(r->braking);
      row["e_reg_J"] = r_J(r->ledger.e_reg_J);
      row["e_dis_J"] = r_J(r->ledger.e_dis_J);
      row["err_pct"] = r_pct(r->ledger.err_pct());
      const auto ratio = c.e_reg_ratio();
      if (ratio) row["e_reg_active_over_passive"] = round_to(*ratio, 1e9);
      else row["e_reg_active_over_passive"] = nullptr;  // passive recovers nothing
      row["speed_error_rms_kmh"] = r_pct(r->speed_error_rms_mps * kKmh);
      j["cycles"].push_back(row);
    }
  }
  nlohmann::ordered_json u;
  u["cycle"] = "udds";
  u["braking"] = "passive";
  u["e_brake_total_wheel_J"] = r_J(e.udds.e_brake_total_wheel_J);
  u["e_brake_friction_J"] = r_J(e.udds.e_brake_friction_J);
  u["e_brake_regen_wheel_J"] = r_J(e.udds.e_brake_regen_wheel_J);
  u["e_kin_stops_J"] = r_J(e.udds.e_kin_stops_J);
  u["stops"] = e.udds.stops;
  u["distance_km"] = round_to(e.udds.distance_km, 1e9);
  u["speed_error_rms_kmh"] = r_pct(e.udds.speed_error_rms_kmh);
  j["udds_braking"] = nlohmann::ordered_json::array({u});  // one row, like stops and cycles
  j["table_value"] = nlohmann::ordered_json::array();
  for (const auto& tv : e.table_value) {
    for (const SimResult* r : {&tv.table, &tv.curve}) {
      nlohmann::ordered_json row;
      row["run"] = tv.run;
      row["braking"] = "active";
      row["limit"] = r == &tv.table ? "regen_table" : "generating_curve";
      row["e_reg_J"] = r_J(r->ledger.e_reg_J);
      row["err_pct"] = r_pct(r->ledger.err_pct());
      put_battery(row, r->battery, &e);
      row["speed_error_max_kmh"] = r_pct(r->speed_error_max_mps * kKmh);
      j["table_value"].push_back(row);
    }
  }
  j["battery_temperature"] = nlohmann::ordered_json::array();
  for (const auto& t : e.battery_temperature) {
    const SimResult& r = t.result;
    nlohmann::ordered_json row;
    row["run"] = t.run;
    row["braking"] = "active";
    row["ambient_C"] = t.ambient_C;
    row["thermal_model"] = t.thermal ? "on" : "off";
    if (e.table_temperatures_C.empty()) row["regen_table_temperature_C"] = e.table_temperature_C;
    else row["regen_table_temperature_C"] = "3-D";
    row["e_reg_J"] = r_J(r.ledger.e_reg_J);
    row["e_dis_J"] = r_J(r.ledger.e_dis_J);
    row["err_pct"] = r_pct(r.ledger.err_pct());
    row["e_battery_in_J"] = r_J(r.ledger.e_battery_in_J);
    row["e_battery_i2r_loss_J"] = r_J(r.ledger.e_i2r_loss_J);
    row["soc_end_pct"] = round_to(r.soc_end * 100.0, 1e9);
    put_battery(row, r.battery, nullptr);
    row["battery_temperature_start_C"] = round_to(r.thermal.temperature_start_C, 1e9);
    row["battery_temperature_end_C"] = round_to(r.thermal.temperature_end_C, 1e9);
    row["battery_temperature_max_C"] = round_to(r.thermal.temperature_max_C, 1e9);
    row["battery_temperature_rise_K"] = round_to(r.thermal.temperature_end_C - r.thermal.temperature_start_C, 1e9);
    row["heat_stored_J"] = r_J(r.thermal.heat_stored_J);
    row["heat_to_air_J"] = r_J(r.thermal.heat_out_J);
    row["fan_on_s"] = round_to(r.thermal.fan_on_s, 1e6);
    row["outside_cell_data_s"] = round_to(r.thermal.outside_data_s, 1e6);
    row["speed_error_max_kmh"] = r_pct(r.speed_error_max_mps * kKmh);
    j["battery_temperature"].push_back(row);
  }
  j["temperature_axis_value"] = nlohmann::ordered_json::array();
  for (const auto& tv : e.temperature_axis_value) {
    for (const SimResult* r : {&tv.table, &tv.plane}) {
      nlohmann::ordered_json row;
      row["run"] = tv.run;
      row["braking"] = "active";
      row["ambient_C"] = tv.ambient_C;
      row["soc_start_pct"] = round_to(r->soc_start * 100.0, 1e9);
      row["limit"] = r == &tv.table ? "3-D table" : "plane at " + num(e.table_temperature_C) + " C";
      row["e_reg_J"] = r_J(r->ledger.e_reg_J);
      row["e_battery_in_J"] = r_J(r->ledger.e_battery_in_J);
      put_battery(row, r->battery, &e);
      row["battery_temperature_end_C"] = round_to(r->thermal.temperature_end_C, 1e9);
      j["temperature_axis_value"].push_back(row);
    }
  }
  return j;
}

std::string ev_experiments_text(const EvExperiments& e) {
  std::ostringstream o;
  o << e.config << ": the thesis's experiments (SPEC A.11)\n\n";
  o << "1. constant-slope stops ending at t = 100 s of a 100 s run (energies over the stop; ERR = E_reg/E_dis "
       "over the run)\n";
  const std::size_t w = 12;
  o << cell("from", 10) << cell("stop", 7) << cell("braking", 9) << cell("E_kin", w) << cell("E_aero", w)
    << cell("E_roll", w) << cell("recoverable", w) << cell("E_reg(stop)", w) << cell("E_reg", w) << cell("E_dis", w)
    << cell("ERR", 9) << cell("max err", 12) << cell("act/pas", 9) << "\n";
  std::size_t not_followed = 0;
  for (const auto& s : e.stops) {
    o << cell(fixed(s.v0_kmh, 0) + " km/h", 10) << cell(fixed(s.stop_s, 0) + " s", 7)
      << cell(braking_name(s.braking), 9) << cell(kj(s.e_kin_J), w) << cell(kj(s.e_aero_J), w)
      << cell(kj(s.e_roll_J), w) << cell(kj(s.e_recoverable_J), w) << cell(kj(s.e_reg_stop_J), w)
      << cell(kj(s.e_reg_J), w) << cell(kj(s.e_dis_J), w) << cell(fixed(s.err_pct, 2) + " %", 9)
      << cell(fixed(s.speed_error_max_kmh, 2) + " km/h", 12);
    if (s.braking == Braking::kActive) o << cell(s.e_reg_ratio ? fixed(*s.e_reg_ratio, 2) + " x" : "n/a", 9);
    else o << cell("", 9);
    if (!s.followed()) {
      o << "  NOT FOLLOWED (max error > " << fixed(kStopFollowedKmh, 1) << " km/h)";
      ++not_followed;
    }
    o << "\n";
  }
  o << (not_followed == 0 ? "   every stop is followed within " + fixed(kStopFollowedKmh, 1) + " km/h\n"
                          : "   " + std::to_string(not_followed) + " stop run(s) not followed within " +
                                fixed(kStopFollowedKmh, 1) + " km/h: their energies are not those of the stop\n");
  o << "\n2. drive cycles\n";
  o << cell("cycle", 7) << cell("braking", 9) << cell("E_reg", w) << cell("E_dis", w) << cell("ERR", 9)
    << cell("active/passive E_reg", 22) << cell("RMS speed err", 15) << "\n";
  for (const auto& c : e.cycles) {
    for (const SimResult* r : {&c.passive, &c.active}) {
      const auto ratio = c.e_reg_ratio();
      std::string rs = r == &c.passive ? "" : (ratio ? fixed(*ratio, 3) + " x" : "n/a (passive <= 0 J)");
      o << cell(c.cycle, 7) << cell(braking_name(r->braking), 9) << cell(kj(r->ledger.e_reg_J), w)
        << cell(kj(r->ledger.e_dis_J), w) << cell(fixed(r->ledger.err_pct(), 2) + " %", 9) << cell(rs, 22)
        << cell(fixed(r->speed_error_rms_mps * kKmh, 3) + " km/h", 15) << "\n";
    }
  }
  o << "\n3. UDDS, passive braking: braking energy at the wheels " << kj(e.udds.e_brake_total_wheel_J)
    << " (friction " << kj(e.udds.e_brake_friction_J) << ", regen " << kj(e.udds.e_brake_regen_wheel_J) << "); "
    << "kinetic energy at the start of its " << e.udds.stops << " stops " << kj(e.udds.e_kin_stops_J) << "; "
    << fixed(e.udds.distance_km, 3) << " km, RMS speed error " << fixed(e.udds.speed_error_rms_kmh, 3)
    << " km/h\n";

  o << "\n4. what the optimal table buys: active braking limited by the regen table or by the motor's "
       "generating-torque curve alone\n   (battery limits: charge current "
    << fixed(e.charge_current_limit_A, 1) << " A, terminal voltage " << fixed(e.voltage_limit_V, 1)
    << " V; time over = above a limit by more than " << fixed(kBatteryLimitTolerance * 100, 1) << " %)\n";
  o << cell("run", 20) << cell("limit", 18) << cell("E_reg", w) << cell("ERR", 9) << cell("max I_chg", 11)
    << cell("max V_b", 10) << cell("t over I", 10) << cell("t over V", 10) << cell("max err", 12) << "\n";
  for (const auto& tv : e.table_value) {
    for (const SimResult* r : {&tv.table, &tv.curve}) {
      o << cell(tv.run, 20) << cell(r == &tv.table ? "regen table" : "generating curve", 18)
        << cell(kj(r->ledger.e_reg_J), w) << cell(fixed(r->ledger.err_pct(), 2) + " %", 9)
        << cell(fixed(r->battery.charge_current_max_A, 1) + " A", 11)
        << cell(fixed(r->battery.terminal_voltage_max_V, 1) + " V", 10)
        << cell(fixed(r->battery.over_charge_current_s, 2) + " s", 10)
        << cell(fixed(r->battery.over_voltage_s, 2) + " s", 10)
        << cell(fixed(r->speed_error_max_mps * kKmh, 2) + " km/h", 12) << "\n";
    }
  }
  if (!e.battery_temperature.empty()) {
    o << "\n5. over battery temperature: active braking, the pack soaked at the ambient; thermal model off (the pack "
         "stays there) or on (it warms)\n   regen table: ";
    if (e.table_temperatures_C.empty()) {
      o << "2-D, built for " << fixed(e.table_temperature_C, 1) << " C: that plane limits the pack at every "
           "temperature\n";
    } else {
      o << "3-D over";
      for (double t : e.table_temperatures_C) o << " " << fixed(t, 1);
      o << " C, looked up at the pack's temperature (clamped at the ends)\n";
    }
    o << cell("run", 20) << cell("ambient", 9) << cell("thermal", 9) << cell("E_reg", w) << cell("ERR", 9)
      << cell("into pack", w) << cell("I^2R", w) << cell("max I_chg", 11) << cell("t over I", 10)
      << cell("T end", 10) << cell("rise", 9) << cell("to air", w) << "\n";
    std::size_t outside = 0;
    for (const auto& t : e.battery_temperature) {
      const SimResult& r = t.result;
      o << cell(t.run, 20) << cell(fixed(t.ambient_C, 0) + " C", 9) << cell(t.thermal ? "on" : "off", 9)
        << cell(kj(r.ledger.e_reg_J), w) << cell(fixed(r.ledger.err_pct(), 2) + " %", 9)
        << cell(kj(r.ledger.e_battery_in_J), w) << cell(kj(r.ledger.e_i2r_loss_J), w)
        << cell(fixed(r.battery.charge_current_max_A, 1) + " A", 11)
        << cell(fixed(r.battery.over_charge_current_s, 2) + " s", 10)
        << cell(fixed(r.thermal.temperature_end_C, 3) + " C", 10)
        << cell(fixed(r.thermal.temperature_end_C - r.thermal.temperature_start_C, 3) + " K", 9)
        << cell(t.thermal ? kj(r.thermal.heat_out_J) : "", w) << "\n";
      if (r.thermal.outside_data_s > 0.0) ++outside;
    }
    if (outside > 0)
      o << "   " << outside << " run(s) warmed the pack above the cell data's last column (41 C): its parameters "
           "were held there\n";
  }
  if (!e.temperature_axis_value.empty()) {
    o << "\n6. what the temperature axis buys: active braking from " << fixed(kTemperatureAxisSoc * 100.0, 0)
      << " % SOC, the pack soaked at the ambient and warming, limited by the 3-D table or by its plane at "
      << fixed(e.table_temperature_C, 1) << " C alone\n   (battery limits: charge current "
      << fixed(e.charge_current_limit_A, 1) << " A, terminal voltage " << fixed(e.voltage_limit_V, 1) << " V)\n";
    o << cell("run", 20) << cell("ambient", 9) << cell("limit", 16) << cell("E_reg", w) << cell("into pack", w)
      << cell("max I_chg", 11) << cell("max V_b", 10) << cell("t over I", 10) << cell("t over V", 10) << "\n";
    for (const auto& tv : e.temperature_axis_value)
      for (const SimResult* r : {&tv.table, &tv.plane})
        o << cell(tv.run, 20) << cell(fixed(tv.ambient_C, 0) + " C", 9)
          << cell(r == &tv.table ? "3-D table" : "plane " + fixed(e.table_temperature_C, 0) + " C", 16)
          << cell(kj(r->ledger.e_reg_J), w) << cell(kj(r->ledger.e_battery_in_J), w)
          << cell(fixed(r->battery.charge_current_max_A, 1) + " A", 11)
          << cell(fixed(r->battery.terminal_voltage_max_V, 1) + " V", 10)
          << cell(fixed(r->battery.over_charge_current_s, 2) + " s", 10)
          << cell(fixed(r->battery.over_voltage_s, 2) + " s", 10) << "\n";
  }
  return o.str();
}

}  // namespace cf
