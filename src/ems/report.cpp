#include "ems/report.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/format.hpp"
#include "ems/fuzzy_io.hpp"

namespace cf {

nlohmann::ordered_json ems_run_json(const EmsResult& r) {
  nlohmann::ordered_json j;
  j["strategy"] = r.strategy;
  j["cycle"] = r.cycle;
#define CF_JSON_FIELD(key, kind, value) j[key] = plant_report_##kind(value);
  PLANT_SCOOTER_REPORT_FIELDS(CF_JSON_FIELD, r)
#undef CF_JSON_FIELD
  return j;
}

namespace {
std::string fx(double v, int d) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", d, v);
  return b;
}
std::string pad(const std::string& s, std::size_t w) { return s.size() >= w ? s : std::string(w - s.size(), ' ') + s; }
}  // namespace

std::string ems_runs_table_text(const std::vector<EmsResult>& runs) {
  struct Col {
    const char* head;
    std::string (*get)(const EmsResult&);
  };
  static const Col cols[] = {
      {"fuel_g", [](const EmsResult& r) { return fx(r.fuel_g, 1); }},
      {"fuel_corr_g", [](const EmsResult& r) { return fx(r.fuel_soc_corrected_g, 1); }},
      {"soc_end_%", [](const EmsResult& r) { return fx(100 * r.soc_end, 2); }},
      {"soc_min_%", [](const EmsResult& r) { return fx(100 * r.soc_min, 2); }},
      {"soc_max_%", [](const EmsResult& r) { return fx(100 * r.soc_max, 2); }},
      {"soc_std_%", [](const EmsResult& r) { return fx(100 * r.soc_std, 2); }},
      {"I_min_A", [](const EmsResult& r) { return fx(r.battery_current_min_A, 1); }},
      {"I_max_A", [](const EmsResult& r) { return fx(r.battery_current_max_A, 1); }},
      {"I_rms_A", [](const EmsResult& r) { return fx(r.battery_current_rms_A, 1); }},
      {"gen_kWh", [](const EmsResult& r) { return fx(r.energy.genset_electrical_J / 3.6e6, 3); }},
      {"gen_std_kW", [](const EmsResult& r) { return fx(r.genset_power_std_W / 1000, 3); }},
      {"gen_rate_kW/s", [](const EmsResult& r) { return fx(r.genset_power_rate_mean_W_per_s / 1000, 3); }},
      {"starts", [](const EmsResult& r) { return std::to_string(r.genset_starts); }},
      {"on_h", [](const EmsResult& r) { return fx(r.genset_on_time_s / 3600, 2); }},
      {"bsfc_g/kWh", [](const EmsResult& r) { return fx(r.bsfc_mean_g_per_kWh, 1); }},
      {"unmet_kJ", [](const EmsResult& r) { return fx(r.energy.unmet_J / 1000, 1); }},
  };
  std::ostringstream o;
  std::vector<std::vector<std::string>> cells;
  std::vector<std::size_t> w;
  w.push_back(std::string("strategy").size());
  for (const auto& c : cols) w.push_back(std::string(c.head).size());
  for (const auto& r : runs) {
    std::vector<std::string> row{r.strategy};
    for (const auto& c : cols) row.push_back(c.get(r));
    for (std::size_t i = 0; i < row.size(); ++i) w[i] = std::max(w[i], row[i].size());
    cells.push_back(std::move(row));
  }
  std::string head = "strategy";
  head.resize(w[0], ' ');
  o << head;
  for (std::size_t i = 0; i < std::size(cols); ++i) o << "  " << pad(cols[i].head, w[i + 1]);
  o << '\n';
  for (const auto& row : cells) {
    std::string s = row[0];
    s.resize(w[0], ' ');
    o << s;
    for (std::size_t i = 1; i < row.size(); ++i) o << "  " << pad(row[i], w[i]);
    o << '\n';
  }
  return o.str();
}

TableSet ems_trace_table_set(const std::string& name, const EmsTrace& t, const Provenance& provenance) {
  TableSet s;
  s.name = name;
  s.description = "Scooter EMS time series (step ends, backward simulation)";
  s.provenance = provenance;
  const TableAxis time{"time_s", "s", "time at the end of each step", t.time_s};
  auto add = [&](const char* name, const char* unit, const char* desc, const std::vector<double>& v) {
    s.add(name, unit, desc, {time}, v);
  };
  add("speed_kmh", "km/h", "mean vehicle speed over the step", t.speed_kmh);
  add("wheel_power_W", "W", "required wheel power (> 0 traction)", t.wheel_power_W);
  add("motor_power_W", "W", "electrical power into the traction drive as supplied (< 0 regeneration)", t.motor_power_W);
  add("genset_power_W", "W", "generator electrical output (its state; see curtailed_power_W)", t.genset_power_W);
  add("curtailed_power_W", "W", "generator output the bus could not take", t.curtailed_power_W);
  add("genset_on", "-", "1 while the generator runs", t.genset_on);
  add("battery_power_W", "W", "battery terminal power (> 0 discharge)", t.battery_power_W);
  add("battery_current_A", "A", "battery current (> 0 discharge)", t.battery_current_A);
  add("battery_voltage_V", "V", "battery terminal voltage", t.battery_voltage_V);
  add("soc_pct", "%", "state of charge at the end of the step", t.soc_pct);
  add("fuel_rate_g_per_s", "g/s", "fuel rate (running; starts not included)", t.fuel_rate_g_per_s);
  add("fuel_g", "g", "cumulative fuel, starts included", t.fuel_g);
  add("unmet_power_W", "W", "demand neither battery nor generator could supply", t.unmet_power_W);
  add("brake_power_W", "W", "mechanical brake power at the motor shaft", t.brake_power_W);
  return s;
}

EmsDemandProfile make_ems_profile(const ScooterModel& m, const EmsRunSpec& spec) {
  if (spec.repeat < 1) throw UserError("--repeat", std::to_string(spec.repeat) + ": must be >= 1");
  if (!std::isfinite(spec.grade_pct)) throw UserError("--grade-pct", num(spec.grade_pct) + ": must be finite");
  Cycle c = load_cycle(spec.cycle);
  const std::string name = c.name;
  Cycle run = with_grade(repeated(c, spec.repeat), spec.grade_pct);
  run.name = name;
  return make_ems_demand_profile(m, run, spec.dt_s, spec.repeat, spec.grade_pct, "--grade-pct", spec.cap_envelope);
}

ScooterExperiments run_scooter_experiments(const ScooterModel& m, bool with_traces) {
  const ExperimentParams& x = m.config.experiments;
  ScooterExperiments e;
  e.soc_low = m.config.ems.soc_low;
  e.soc_high = m.config.ems.soc_high;
  e.electric_spec = {x.electric_cycle, x.electric_repeat, x.electric_grade_pct, x.electric_soc0, m.config.ems.dt_s};
  e.hybrid_spec = {x.hybrid_cycle, x.hybrid_repeat, x.hybrid_grade_pct, x.hybrid_soc0, m.config.ems.dt_s};
  const EmsDemandProfile pe = make_ems_profile(m, e.electric_spec);
  e.electric = simulate_ems(m, pe, StrategyKind::electric, x.electric_soc0, with_traces ? &e.electric_trace : nullptr);
  const EmsDemandProfile ph = make_ems_profile(m, e.hybrid_spec);
  for (StrategyKind k : {StrategyKind::thermostat, StrategyKind::follower, StrategyKind::fuzzy}) {
    EmsTrace t;
    e.hybrid.push_back(simulate_ems(m, ph, k, x.hybrid_soc0, with_traces ? &t : nullptr));
    if (with_traces) e.hybrid_traces.push_back(std::move(t));
  }
  return e;
}

nlohmann::ordered_json scooter_experiments_json(const ScooterExperiments& e) {
  nlohmann::ordered_json j;
  j["soc_window_pct"] = {100 * e.soc_low, 100 * e.soc_high};
  j["experiment_1_electric"] = ems_run_json(e.electric);
  nlohmann::ordered_json h = nlohmann::ordered_json::array();
  for (const auto& r : e.hybrid) {
    nlohmann::ordered_json rj = ems_run_json(r);
    rj["leaves_soc_window"] = r.time_outside_window_s > 0;
    h.push_back(std::move(rj));
  }
  j["experiment_2_hybrid"] = h;
  return j;
}

std::string soc_window_text(const EmsResult& r, double soc_low, double soc_high) {
  const bool leaves = r.time_outside_window_s > 0;
  std::string s = std::string(leaves ? "leaves" : "stays inside") + " the SOC window " + num(100 * soc_low) + " .. " +
                  num(100 * soc_high) + " % (SOC " + fx(100 * r.soc_min, 2) + " .. " + fx(100 * r.soc_max, 2) + " %";
  if (leaves) s += ", " + fx(r.time_outside_window_s / 3600, 2) + " h outside";
  return s + ")";
}

std::string scooter_experiments_text(const ScooterExperiments& e) {
  std::ostringstream o;
  const auto& a = e.electric;
  o << "experiment 1: electric, " << a.repeat << " x " << a.cycle << ", grade " << num(a.grade_pct) << " %, SOC0 "
    << num(100 * a.soc_start) << " %: " << fx(a.distance_m / 1000, 2) << " km in " << fx(a.duration_s / 3600, 2)
    << " h\n";
  o << ems_runs_table_text({a});
  o << "  pure electric: SOC end " << fx(100 * a.soc_end, 2) << " %, peak battery power "
    << fx(a.battery_power_max_W / 1000, 2) << " kW, peak current " << fx(a.battery_current_max_A, 1)
    << " A; traction energy " << fx(a.energy.motor_drive_J / 3.6e6, 3) << " kWh, regenerated "
    << fx(a.energy.motor_regen_J / 3.6e6, 3) << " kWh\n";
  if (!e.hybrid.empty()) {
    const auto& h = e.hybrid.front();
    o << "experiment 2: " << h.repeat << " x " << h.cycle << ", grade " << num(h.grade_pct) << " %, SOC0 "
      << num(100 * h.soc_start) << " %: " << fx(h.distance_m / 1000, 2) << " km in " << fx(h.duration_s / 3600, 2)
      << " h\n";
    o << ems_runs_table_text(e.hybrid);
    std::size_t w = 0;
    for (const auto& r : e.hybrid) w = std::max(w, r.strategy.size());
    for (const auto& r : e.hybrid)
      o << "  " << r.strategy << ":" << std::string(w - r.strategy.size() + 1, ' ')
        << soc_window_text(r, e.soc_low, e.soc_high) << "\n";
  }
  return o.str();
}

TableSet scooter_table_set(const ScooterModel& m) {
  TableSet s;
  s.name = m.name;
  s.description = "Range-extender scooter: generator optimal operating line, fuzzy energy manager (SPEC Part B)";
  s.provenance = m.provenance;
  const OptimalLine& L = m.genset.line;
  std::vector<double> pk;
  for (double p : L.power_elec_W) pk.push_back(p / 1000.0);
  const TableAxis pax{"genset_power_kW", "kW", "generator electrical output", pk};
  auto curve = [&](const char* n, const char* unit, const char* desc, std::vector<double> v, bool ecu) {
    Table& t = s.add(n, unit, desc, {pax}, std::move(v));
    if (ecu) mark_ecu(t);
  };
  std::vector<double> rpm, tq = L.torque_Nm;
  for (double w : L.speed_rad_s) rpm.push_back(w / config::kRpmToRadPerS);
  std::vector<double> shaft;
  for (double p : L.power_shaft_W) shaft.push_back(p / 1000.0);
  curve("genset_engine_speed_rpm", "rpm", "engine speed on the optimal operating line", rpm, true);
  curve("genset_engine_torque_Nm", "N*m", "engine torque on the optimal operating line", tq, true);
  curve("genset_shaft_power_kW", "kW", "engine shaft power (electrical / generator efficiency)", shaft, false);
  curve("genset_fuel_rate_g_per_s", "g/s", "fuel rate on the optimal operating line", L.fuel_g_per_s, false);
  curve("genset_bsfc_g_per_kWh", "g/kWh", "brake-specific fuel consumption at the shaft on the line", L.bsfc_g_per_kWh,
        false);

  const FuzzySystem& f = m.fuzzy;
  const TableAxis soc_ax{"fuzzy_soc_pct", "%", "SOC set centres (ON .. SE)",
                         std::vector<double>(f.soc_peaks_pct.begin(), f.soc_peaks_pct.end())};
  const TableAxis pm_ax{"fuzzy_motor_power_kW", "kW", "motor electrical power set centres",
                        std::vector<double>(f.pm_peaks_kW.begin(), f.pm_peaks_kW.end())};
  const std::array<double, kFuzzyRules> z = f.map_kW();
  std::vector<double> consequents(z.begin(), z.end());
  Table& map = s.add("fuzzy_battery_power_kW", "kW",
                     "battery power P_ba(SOC, P_m): the 42-rule fuzzy system as its exact bilinear map",
                     {soc_ax, pm_ax}, std::move(consequents));
  mark_ecu(map);
  map.attributes["sign_convention"] = "> 0 battery discharges; generator P_re = P_m - P_ba, off below its minimum";
  map.attributes["interpolation"] = "bilinear, clamped at the edges (identical to the rule form)";

  const TableAxis& s_idx = fuzzy_index_axes().soc;
  const TableAxis& p_idx = fuzzy_index_axes().pm;
  const TableAxis& o_idx = fuzzy_index_axes().output;
  std::vector<double> rules;
  for (int r : f.rules) rules.push_back(static_cast<double>(r));
  s.add("fuzzy_rule_consequent", "-", "rule table: output singleton index of rule (SOC set, P_m set)", {s_idx, p_idx},
        std::move(rules));
  s.add("fuzzy_singletons_kW", "kW", "output singletons NLS .. PLS (battery power)", {o_idx},
        {f.singletons_kW.begin(), f.singletons_kW.end()});

  auto scalar = [&](const char* n, const char* unit, const char* desc, double v, bool ecu) {
    Table& t = s.add_scalar(n, unit, desc, v);
    if (ecu) mark_ecu(t);
  };

  add_fuzzy_state_tables(s, m.fuzzy_state);

  scalar("genset_power_min_kW", "kW", "generator minimum electrical output when on", m.genset.power_min_W / 1000, true);
  scalar("genset_power_max_kW", "kW", "generator effective maximum electrical output", m.genset.power_max_W / 1000, true);
  scalar("genset_best_shaft_power_kW", "kW", "least-BSFC point of the line, shaft power", L.best_power_shaft_W / 1000,
         false);
  scalar("genset_best_bsfc_g_per_kWh", "g/kWh", "least BSFC on the line", L.best_bsfc_g_per_kWh, false);
  scalar("thermostat_power_kW", "kW", "thermostat generator power", m.thermostat_power_W / 1000, true);
  scalar("soc_low_pct", "%", "SOC window low", 100 * m.config.ems.soc_low, true);
  scalar("soc_high_pct", "%", "SOC window high", 100 * m.config.ems.soc_high, true);
  return s;
}

std::string scooter_plant_text(const ScooterModel& m) {
  const Genset& g = m.genset;
  std::string s = "plant " + m.name + ": motor " +
                  (m.motor.ideal ? "ideal (lossless: P_m = P_wheel / " + fx(m.drivetrain.efficiency, 3) + ")"
                                 : std::string("map (") + m.config.motor.map.filename().string() + ")") +
                  ", regeneration " + (m.motor.regen ? "on" : "off") + ", generator efficiency " + num(g.efficiency) +
                  ", start " + num(g.start_fuel_g) + " g, lag " + num(g.time_constant_s) + " s, rate limit " +
                  (g.rate_limit_W_per_s > 0 ? num(g.rate_limit_W_per_s / 1000) + " kW/s" : std::string("none")) +
                  ", thermostat " + fx(m.thermostat_power_W / 1000, 3) + " kW\n";
  return s;
}

std::string scooter_summary(const ScooterModel& m, const ScooterExperiments& e) {
  std::ostringstream o;
  o << scooter_plant_text(m);
  const auto& d = m.drivetrain;
  o << "scooter: m0 " << num(m.config.vehicle.mass_kg) << " kg, A " << num(road_load_A_N(m.config.vehicle), 4)
    << " N, B " << num(road_load_B_N_per_kmh2(m.config.vehicle), 4) << " N/(km/h)^2; drivetrain ratio "
    << fx(d.ratio, 4) << ", efficiency " << fx(d.efficiency, 3) << ", wheel radius " << num(d.wheel_radius_m, 4)
    << " m\n";
  o << "top speed at " << num(m.motor.speed_max_rad_s / config::kRpmToRadPerS) << " rpm: "
    << fx(scooter_top_speed_mps(m) * 3.6, 1) << " km/h (the paper prints 71 km/h)\n";
  o << "motor envelope: " << num(m.motor.torque_max_Nm) << " N*m to " << fx(m.motor.corner_speed_rad_s / config::kRpmToRadPerS, 0)
    << " rpm, then " << num(m.motor.power_max_W / 1000) << " kW to " << num(m.motor.speed_max_rad_s / config::kRpmToRadPerS)
    << " rpm; regeneration " << (m.motor.regen ? "on" : "off") << "\n";
  o << "battery: V_oc " << (m.battery.voc_constant ? num(m.battery.voc_const_V) + " V" : std::string("curve")) << ", R "
    << num(m.battery.r_ohm) << " ohm, " << num(m.battery.capacity_As / 3600) << " Ah, P_max "
    << fx(m.battery.voc(0.5) * m.battery.voc(0.5) / (4 * m.battery.r_ohm) / 1000, 2) << " kW\n";
  const OptimalLine& L = m.genset.line;
  o << "genset optimal operating line (" << m.genset.line.power_elec_W.size() << " levels, "
    << num(m.genset.power_min_W / 1000) << " .. " << fx(m.genset.power_max_W / 1000, 3)
    << " kW electrical; engine peak " << fx(L.engine_power_max_W / 1000, 3) << " kW at the shaft, generator efficiency "
    << num(m.genset.efficiency) << "):\n";
  o << "  best point: " << fx(L.best_power_shaft_W / 1000, 3) << " kW at the shaft ("
    << fx(L.best_power_shaft_W * m.genset.efficiency / 1000, 3) << " kW electrical), "
    << fx(L.best_speed_rad_s / config::kRpmToRadPerS, 0) << " rpm, " << fx(L.best_torque_Nm, 2) << " N*m, BSFC "
    << fx(L.best_bsfc_g_per_kWh, 1) << " g/kWh (paper: 3 kW, 3000-3200 rpm, ~250 g/kWh)\n";
  o << "  P_elec_kW  P_shaft_kW  speed_rpm  torque_Nm  fuel_g/s  bsfc_g/kWh\n";
  for (std::size_t k = 0; k < L.power_elec_W.size(); ++k) {
    const double pe = L.power_elec_W[k];
    const bool last = k + 1 == L.power_elec_W.size();
    if (!last && k % 10 != 0) continue;  // every 10th level and the end
    o << "  " << pad(fx(pe / 1000, 3), 9) << "  " << pad(fx(L.power_shaft_W[k] / 1000, 3), 10) << "  "
      << pad(fx(L.speed_rad_s[k] / config::kRpmToRadPerS, 0), 9) << "  " << pad(fx(L.torque_Nm[k], 3), 9) << "  "
      << pad(fx(L.fuel_g_per_s[k], 4), 8) << "  " << pad(fx(L.bsfc_g_per_kWh[k], 1), 10) << "\n";
  }
  o << "thermostat power " << fx(m.thermostat_power_W / 1000, 3) << " kW; SOC window "
    << num(100 * m.config.ems.soc_low) << " .. " << num(100 * m.config.ems.soc_high) << " %\n";
  o << scooter_experiments_text(e);
  return o.str();
}

}  // namespace cf
