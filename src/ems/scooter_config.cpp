#include "ems/scooter_config.hpp"

#include "components/engine_map.hpp"
#include "components/motor_map.hpp"
#include "components/ocv_curve.hpp"
#include "core/format.hpp"
#include "core/provenance.hpp"

namespace cf {

namespace {

const config::Schema<EmsParams>& ems_schema() {
  static const config::Schema<EmsParams> s = [] {
    config::Schema<EmsParams> d;
    const double f = config::kPctToFraction;
    d.real("soc_low_pct", &EmsParams::soc_low,
           {.scale = f, .default_value = 50.0, .min = 0.0, .max = 100.0, .doc = "SOC window low, %"})
        .real("soc_high_pct", &EmsParams::soc_high,
              {.scale = f, .default_value = 80.0, .min = 0.0, .max = 100.0, .doc = "SOC window high, %"})
        .real("soc0_pct", &EmsParams::soc0,
              {.scale = f, .default_value = 65.0, .min = 0.0, .max = 100.0, .doc = "initial SOC, %"})
        .real("dt_s", &EmsParams::dt_s,
              {.default_value = 1.0, .min = 0.0, .max = 60.0, .min_exclusive = true, .doc = "simulation step, s"});
    return d;
  }();
  return s;
}

const config::Schema<ThermostatParams>& thermostat_schema() {
  static const config::Schema<ThermostatParams> s = [] {
    config::Schema<ThermostatParams> d;
    d.optional_real("power_kW", &ThermostatParams::power_W,
                    {.scale = config::kKwToW, .min = 0.0, .max = 1000.0, .min_exclusive = true,
                     .doc = "generator power when on, kW (absent: the optimal line's best point)"});
    return d;
  }();
  return s;
}

const config::Schema<FollowerParams>& follower_schema() {
  static const config::Schema<FollowerParams> s = [] {
    config::Schema<FollowerParams> d;
    d.real("correction_power_max_kW", &FollowerParams::correction_power_max_W,
           {.scale = config::kKwToW, .default_value = 1.0, .min = 0.0, .max = 1000.0,
            .doc = "P_chg,max of the SOC correction, kW"});
    return d;
  }();
  return s;
}

const config::Schema<FuzzyParams>& fuzzy_schema() {
  static const config::Schema<FuzzyParams> s = [] {
    const FuzzySystem def = FuzzySystem::paper_default();
    config::Schema<FuzzyParams> d;
    d.reals("soc_peaks_pct", &FuzzyParams::soc_peaks_pct,
            {.default_value = std::vector<double>(def.soc_peaks_pct.begin(), def.soc_peaks_pct.end()),
             .strictly_increasing = true, .doc = "7 SOC set centres, %"})
        .reals("pm_peaks_kW", &FuzzyParams::pm_peaks_kW,
               {.default_value = std::vector<double>(def.pm_peaks_kW.begin(), def.pm_peaks_kW.end()),
                .strictly_increasing = true, .doc = "6 motor-power set centres, kW"})
        .reals("singletons_kW", &FuzzyParams::singletons_kW,
               {.default_value = std::vector<double>(def.singletons_kW.begin(), def.singletons_kW.end()),
                .strictly_increasing = true, .doc = "13 output singletons (battery power), kW"})
        .ignore("rules");  // 7 rows of 6 integers: read by read_rules below
    return d;
  }();
  return s;
}

const config::Schema<ExperimentParams>& experiments_schema() {
  static const config::Schema<ExperimentParams> s = [] {
    config::Schema<ExperimentParams> d;
    const double f = config::kPctToFraction;
    d.text("electric_cycle", &ExperimentParams::electric_cycle, {.default_value = "ece15", .doc = "cycle of experiment 1"})
        .integer("electric_repeat", &ExperimentParams::electric_repeat, {.default_value = 31, .min = 1, .max = 100000})
        .real("electric_grade_pct", &ExperimentParams::electric_grade_pct, {.default_value = 0.0, .min = -30.0, .max = 30.0})
        .real("electric_soc0_pct", &ExperimentParams::electric_soc0,
              {.scale = f, .default_value = 100.0, .min = 0.0, .max = 100.0})
        .text("hybrid_cycle", &ExperimentParams::hybrid_cycle, {.default_value = "ece15", .doc = "cycle of experiment 2"})
        .integer("hybrid_repeat", &ExperimentParams::hybrid_repeat, {.default_value = 300, .min = 1, .max = 100000})
        .real("hybrid_grade_pct", &ExperimentParams::hybrid_grade_pct, {.default_value = 5.0, .min = -30.0, .max = 30.0})
        .real("hybrid_soc0_pct", &ExperimentParams::hybrid_soc0,
              {.scale = f, .default_value = 65.0, .min = 0.0, .max = 100.0});
    return d;
  }();
  return s;
}

// [fuzzy] rules: 7 rows (SOC sets ON..SE) of 6 integers (P_m sets), each an
// output index 0 .. 12. Absent: the SPEC B.5 default.
void read_rules(const toml::table& root, config::Context& ctx, std::array<int, kFuzzyRules>& out) {
  const FuzzySystem def = FuzzySystem::paper_default();
  out = def.rules;
  const toml::node* n = root.at_path("fuzzy.rules").node();
  if (n == nullptr) return;
  const toml::array* rows = n->as_array();
  if (rows == nullptr || rows->size() != kFuzzySocSets) {
    ctx.error(n->source(), "fuzzy.rules: must be an array of 7 rows (one per SOC set), has " +
                               (rows ? std::to_string(rows->size()) + " rows" : config::render(*n)));
    return;
  }
  for (std::size_t s = 0; s < kFuzzySocSets; ++s) {
    const toml::node& rn = *rows->get(s);
    const toml::array* r = rn.as_array();
    const std::string rk = "fuzzy.rules[" + std::to_string(s) + "]";
    if (r == nullptr || r->size() != kFuzzyPmSets) {
      ctx.error(rn.source(), rk + ": must have 6 output indices (one per P_m set), has " +
                                 (r ? std::to_string(r->size()) : config::render(rn)));
      continue;
    }
    for (std::size_t p = 0; p < kFuzzyPmSets; ++p) {
      const toml::node& e = *r->get(p);
      const std::string ek = rk + "[" + std::to_string(p) + "]";
      const auto* iv = e.as_integer();
      if (iv == nullptr) {
        ctx.error(e.source(), ek + " = " + config::render(e) + ": must be an integer output index 0 .. 12");
        continue;
      }
      if (iv->get() < 0 || iv->get() >= static_cast<long long>(kFuzzyOutputs)) {
        ctx.error(e.source(), ek + " = " + config::render(e) + ": output index out of range 0 .. 12");
        continue;
      }
      out[s * kFuzzyPmSets + p] = static_cast<int>(iv->get());
    }
  }
}

// Exact sizes of the fuzzy lists (the Schema checks order, not count).
void check_fuzzy_sizes(const toml::table& root, const FuzzyParams& f, config::Context& ctx) {
  auto size_rule = [&](const char* key, const std::vector<double>& v, std::size_t want) {
    if (v.size() == want || v.empty()) return;  // empty: the list itself was rejected (already reported)
    const toml::node* n = root.at_path(std::string("fuzzy.") + key).node();
    const std::string msg = std::string("fuzzy.") + key + ": has " + std::to_string(v.size()) + " values, must have " +
                            std::to_string(want);
    if (n) ctx.error(n->source(), msg);
    else ctx.problems.add(location(ctx.file), msg);
  };
  size_rule("soc_peaks_pct", f.soc_peaks_pct, kFuzzySocSets);
  size_rule("pm_peaks_kW", f.pm_peaks_kW, kFuzzyPmSets);
  size_rule("singletons_kW", f.singletons_kW, kFuzzyOutputs);
}

}  // namespace

const config::Schema<ScooterConfig>& scooter_config_schema() {
  static const config::Schema<ScooterConfig> s = [] {
    config::Schema<ScooterConfig> d;
    d.text("kind", &ScooterConfig::kind, {.choices = {"scooter_rex"}, .doc = "config kind"})
        .text("description", &ScooterConfig::description, {.default_value = "", .doc = "free text"})
        .table("vehicle", &ScooterConfig::vehicle, scooter_vehicle_schema())
        .table("transmission", &ScooterConfig::transmission, scooter_transmission_schema())
        .table("motor", &ScooterConfig::motor, scooter_motor_schema())
        .table("battery", &ScooterConfig::battery, scooter_battery_schema())
        .table("genset", &ScooterConfig::genset, genset_schema())
        .table("ems", &ScooterConfig::ems, ems_schema(), /*required=*/false)
        .table("thermostat", &ScooterConfig::thermostat, thermostat_schema(), false)
        .table("follower", &ScooterConfig::follower, follower_schema(), false)
        .table("fuzzy", &ScooterConfig::fuzzy, fuzzy_schema(), false)
        .table("experiments", &ScooterConfig::experiments, experiments_schema(), false);
    return d;
  }();
  return s;
}

ScooterModel load_scooter_config(const std::filesystem::path& file) {
  toml::table root = config::parse_file(file);
  config::Context ctx;
  ctx.file = file;
  ctx.dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  ScooterModel m;
  scooter_config_schema().read(&root, "", root.source(), m.config, ctx);
  read_rules(root, ctx, m.config.fuzzy.rules);
  check_fuzzy_sizes(root, m.config.fuzzy, ctx);
  const ScooterConfig& c = m.config;
  if (!(c.ems.soc_high > c.ems.soc_low))
    ctx.problems.add(location(file), "ems.soc_high_pct = " + num(c.ems.soc_high * 100) +
                                         ": must be greater than ems.soc_low_pct = " + num(c.ems.soc_low * 100));
  ctx.problems.throw_if_any();
  m.name = file.stem().string();
  m.file = file;

  Problems pr;
  std::optional<MotorMapData> mmap;
  std::optional<EngineMapData> emap;
  std::optional<OcvCurveData> ocv;
  auto collect = [&](auto&& fn) {
    try {
      fn();
    } catch (const UserError& e) {
      for (const auto& p : e.problems()) pr.add(p);
    }
  };
  collect([&] { mmap = load_motor_map(c.motor.map); });
  collect([&] { emap = load_engine_map(c.genset.engine_map); });
  if (c.battery.voc_model == "curve") collect([&] { ocv = load_ocv_curve(c.battery.ocv_curve); });
  pr.throw_if_any();
  const std::string where = location(file);
  collect([&] { m.motor = make_scooter_motor(*mmap, c.motor, where); });
  collect([&] { m.battery = make_scooter_battery(c.battery, ocv ? &*ocv : nullptr, where); });
  collect([&] { m.genset = make_genset(*emap, c.genset, where); });
  pr.throw_if_any();
  m.drivetrain = make_drivetrain(c.transmission);
  std::copy(c.fuzzy.soc_peaks_pct.begin(), c.fuzzy.soc_peaks_pct.end(), m.fuzzy.soc_peaks_pct.begin());
  std::copy(c.fuzzy.pm_peaks_kW.begin(), c.fuzzy.pm_peaks_kW.end(), m.fuzzy.pm_peaks_kW.begin());
  std::copy(c.fuzzy.singletons_kW.begin(), c.fuzzy.singletons_kW.end(), m.fuzzy.singletons_kW.begin());
  m.fuzzy.rules = c.fuzzy.rules;
  if (auto problems = m.fuzzy.check(where); !problems.empty()) throw UserError(problems);
  if (c.thermostat.power_W) {
    const double p = *c.thermostat.power_W;
    if (p < m.genset.power_min_W || p > m.genset.power_max_W * (1 + 1e-12))
      throw UserError(where, "thermostat.power_kW = " + num(p / 1000) + ": outside the generator's range " +
                                 num(m.genset.power_min_W / 1000) + " .. " + num(m.genset.power_max_W / 1000, 4) + " kW");
    m.thermostat_power_W = p;
  } else {
    m.thermostat_power_W = m.genset.line.best_power_shaft_W * m.genset.efficiency;
  }
  m.provenance = make_provenance(file, ctx.named_files);
  return m;
}

double scooter_top_speed_mps(const ScooterModel& m) { return road_speed_mps(m.drivetrain, m.motor.speed_max_rad_s); }

}  // namespace cf
