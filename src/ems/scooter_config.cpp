#include "ems/scooter_config.hpp"

#include "components/engine_map.hpp"
#include "components/motor_map.hpp"
#include "components/ocv_curve.hpp"
#include <algorithm>

#include "core/cycle.hpp"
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

const config::Schema<FuzzyStateParams>& fuzzy_state_schema() {
  static const config::Schema<FuzzyStateParams> s = [] {
    const FuzzyStateSystem def = FuzzyStateSystem::hand_default();
    auto vec = [](const auto& a) { return std::vector<double>(a.begin(), a.end()); };
    config::Schema<FuzzyStateParams> d;
    d.reals("soc_peaks_pct", &FuzzyStateParams::soc_peaks_pct,
            {.default_value = vec(def.soc_peaks_pct), .strictly_increasing = true, .doc = "7 SOC set centres, %"})
        .reals("pm_peaks_kW", &FuzzyStateParams::pm_peaks_kW,
               {.default_value = vec(def.pm_peaks_kW), .strictly_increasing = true, .doc = "6 motor-power set centres, kW"})
        .reals("singletons_kW", &FuzzyStateParams::singletons_kW,
               {.default_value = vec(def.singletons_kW), .strictly_increasing = true,
                .doc = "13 output singletons (battery power), kW"})
        .real("p_start_kW", &FuzzyStateParams::p_start_kW,
              {.default_value = def.p_start_kW, .min = -100.0, .max = 100.0,
               .doc = "start when the off-table asks for P_re >= this, kW"})
        .real("p_stop_kW", &FuzzyStateParams::p_stop_kW,
              {.default_value = def.p_stop_kW, .min = -100.0, .max = 100.0,
               .doc = "stop when the on-table asks for P_re < this, kW"})
        .real("min_on_time_s", &FuzzyStateParams::min_on_time_s,
              {.default_value = def.min_on_time_s, .min = 0.0, .max = 1e6, .doc = "minimum on-time once started, s"})
        .ignore("rules_off")  // 7 rows of 6 integers: read by read_rules below
        .ignore("rules_on");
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

const config::Schema<DpParams>& dp_schema() {
  static const config::Schema<DpParams> s = [] {
    config::Schema<DpParams> d;
    d.real("soc_step_pct", &DpParams::soc_step,
           {.scale = config::kPctToFraction, .default_value = 0.1, .min = 0.0, .max = 10.0, .min_exclusive = true,
            .doc = "SOC grid step of the DP, %"})
        .real("power_step_kW", &DpParams::power_step_W,
              {.scale = config::kKwToW, .default_value = 0.1, .min = 0.0, .max = 10.0, .min_exclusive = true,
               .doc = "generator power step of the DP, kW"});
    return d;
  }();
  return s;
}

const config::Schema<EcmsParams>& ecms_schema() {
  static const config::Schema<EcmsParams> s = [] {
    config::Schema<EcmsParams> d;
    d.real("power_step_kW", &EcmsParams::power_step_W,
           {.scale = config::kKwToW, .default_value = 0.1, .min = 0.0, .max = 10.0, .min_exclusive = true,
            .doc = "candidate generator power step, kW"})
        .real("soc_tolerance_pct", &EcmsParams::soc_tolerance,
              {.scale = config::kPctToFraction, .default_value = 0.01, .min = 0.0, .max = 10.0, .min_exclusive = true,
               .doc = "charge-sustaining tolerance of the equivalence-factor search, %"})
        .integer("iterations_max", &EcmsParams::iterations_max, {.default_value = 60, .min = 2, .max = 1000})
        .real("switch_horizon_s", &EcmsParams::switch_horizon_s,
              {.default_value = 30.0, .min = 0.0, .max = 1e6, .doc = "start fuel spread over this time, s"})
        .real("soc_gain", &EcmsParams::soc_gain, {.default_value = 1.0, .min = 0.0, .max = 100.0});
    return d;
  }();
  return s;
}

const config::Schema<TuneRunParams>& tune_run_schema() {
  static const config::Schema<TuneRunParams> s = [] {
    config::Schema<TuneRunParams> d;
    d.text("cycle", &TuneRunParams::cycle, {.doc = "cycle name or CSV path (relative to the config)"})
        .integer("repeat", &TuneRunParams::repeat, {.default_value = 1, .min = 1, .max = 100000})
        .real("grade_pct", &TuneRunParams::grade_pct, {.default_value = 0.0, .min = -30.0, .max = 30.0})
        .real("soc0_pct", &TuneRunParams::soc0, {.scale = config::kPctToFraction, .default_value = 65.0, .min = 0.0, .max = 100.0})
        .boolean("cap_motor_envelope", &TuneRunParams::cap_envelope, {.default_value = false});
    return d;
  }();
  return s;
}

const config::Schema<TuneStateWeightParams>& tune_state_schema() {
  static const config::Schema<TuneStateWeightParams> s = [] {
    config::Schema<TuneStateWeightParams> d;
    d.optional_real("weight_soc_variance", &TuneStateWeightParams::weight_soc_variance, {.min = 0.0, .max = 1e6})
        .optional_real("weight_window", &TuneStateWeightParams::weight_window, {.min = 0.0, .max = 1e6})
        .optional_real("weight_soc_end", &TuneStateWeightParams::weight_soc_end, {.min = 0.0, .max = 1e6})
        .optional_real("soc_end_tolerance_pct", &TuneStateWeightParams::soc_end_tolerance,
                       {.scale = config::kPctToFraction, .min = 0.0, .max = 100.0, .min_exclusive = true})
        .optional_real("weight_current", &TuneStateWeightParams::weight_current, {.min = 0.0, .max = 1e6});
    return d;
  }();
  return s;
}

const config::Schema<TuneParams>& tune_schema() {
  static const config::Schema<TuneParams> s = [] {
    config::Schema<TuneParams> d;
    d.optional_real("fuel_ref_g", &TuneParams::fuel_ref_g, {.min = 0.0, .min_exclusive = true, .doc = "fuel reference, g"})
        .optional_real("soc_variance_ref_pct2", &TuneParams::soc_var_ref_pct2,
                       {.min = 0.0, .min_exclusive = true, .doc = "SOC variance reference, %^2"})
        .real("weight_soc_variance", &TuneParams::weight_soc_variance, {.default_value = 0.1, .min = 0.0, .max = 1e6})
        .real("weight_window", &TuneParams::weight_window, {.default_value = 10.0, .min = 0.0, .max = 1e6})
        .real("weight_soc_end", &TuneParams::weight_soc_end, {.default_value = 1.0, .min = 0.0, .max = 1e6})
        .real("soc_end_tolerance_pct", &TuneParams::soc_end_tolerance,
              {.scale = config::kPctToFraction, .default_value = 1.0, .min = 0.0, .max = 100.0, .min_exclusive = true})
        .real("weight_current", &TuneParams::weight_current, {.default_value = 10.0, .min = 0.0, .max = 1e6})
        .text("global_algorithm", &TuneParams::global_algorithm,
              {.default_value = "GN_CRS2_LM", .choices = {"GN_CRS2_LM", "GN_ISRES", "GN_ESCH"}})
        .text("local_algorithm", &TuneParams::local_algorithm,
              {.default_value = "LN_BOBYQA", .choices = {"LN_BOBYQA", "LN_SBPLX"}})
        .integer("starts", &TuneParams::starts, {.default_value = 4, .min = 1, .max = 256})
        .integer("global_evaluations", &TuneParams::global_evaluations, {.default_value = 3000, .min = 0, .max = 100000000})
        .integer("local_evaluations", &TuneParams::local_evaluations, {.default_value = 1500, .min = 0, .max = 100000000})
        .integer("rule_sweeps", &TuneParams::rule_sweeps, {.default_value = 1, .min = 0, .max = 1000})
        .real("pm_peak_min_kW", &TuneParams::pm_peak_min_W,
              {.scale = config::kKwToW, .default_value = -4.0, .min = -100.0, .max = 0.0,
               .doc = "lowest P_m set peak the tuner may use, kW (< 0: regeneration)"})
        .real("pm_peak_max_kW", &TuneParams::pm_peak_max_W,
              {.scale = config::kKwToW, .default_value = 6.0, .min = 0.0, .max = 100.0, .min_exclusive = true,
               .doc = "highest P_m set peak the tuner may use, kW"})
        .real("min_on_time_max_s", &TuneParams::min_on_time_max_s,
              {.default_value = 600.0, .min = 0.0, .max = 1e6, .min_exclusive = true,
               .doc = "longest minimum on-time the stateful tuner may give the generator, s"})
        .real("time_cap_s", &TuneParams::time_cap_s, {.default_value = 300.0, .min = 0.0, .max = 1e7, .min_exclusive = true})
        .integer("seed", &TuneParams::seed, {.default_value = 1, .min = 0, .max = 2147483647})
        .table("state", &TuneParams::state, tune_state_schema(), false)
        .ignore("training")
        .ignore("validation");
    return d;
  }();
  return s;
}

// [[tune.training]] / [[tune.validation]]: arrays of run tables; defaults (issue 6)
// when absent. A cycle that is not a known name resolves against the config's folder.
void read_tune_runs(const toml::table& root, config::Context& ctx, const char* key, std::vector<TuneRunParams>& out,
                    std::vector<TuneRunParams> defaults) {
  const toml::node* n = root.at_path(std::string("tune.") + key).node();
  if (n == nullptr) {
    out = std::move(defaults);
    return;
  }
  const toml::array* a = n->as_array();
  const std::string dk = std::string("tune.") + key;
  if (a == nullptr || a->empty()) {
    ctx.error(n->source(), dk + ": must be a non-empty array of tables ([[" + dk + "]] with cycle, repeat, grade_pct, soc0_pct)");
    return;
  }
  out.clear();
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = (*a)[i].as_table();
    const std::string k = dk + "[" + std::to_string(i) + "]";
    if (t == nullptr) {
      ctx.error((*a)[i].source(), k + ": must be a table (cycle, repeat, grade_pct, soc0_pct)");
      continue;
    }
    TuneRunParams r;
    tune_run_schema().read(t, k, t->source(), r, ctx);
    const auto& names = known_cycle_names();
    if (!r.cycle.empty() && std::find(names.begin(), names.end(), r.cycle) == names.end()) {
      const std::filesystem::path p = ctx.dir / r.cycle;
      if (!std::filesystem::exists(p)) ctx.error(t->source(), k + ".cycle = \"" + r.cycle + "\": neither a known cycle nor a file (" + p.generic_string() + ")");
      else ctx.named_files.push_back({k + ".cycle", p});
      r.cycle = p.generic_string();
    }
    out.push_back(r);
  }
}

// A rule table (`key`: fuzzy.rules, fuzzy_state.rules_off / rules_on): 7 rows
// (SOC sets ON..SE) of 6 integers (P_m sets), each an output index 0 .. 12.
// Absent: `def` (for [fuzzy] the SPEC B.5 default).
void read_rules(const toml::table& root, config::Context& ctx, std::array<int, kFuzzyRules>& out,
                const std::string& key = "fuzzy.rules",
                const std::array<int, kFuzzyRules>& def = FuzzySystem::paper_default().rules) {
  out = def;
  const toml::node* n = root.at_path(key).node();
  if (n == nullptr) return;
  const toml::array* rows = n->as_array();
  if (rows == nullptr || rows->size() != kFuzzySocSets) {
    ctx.error(n->source(), key + ": must be an array of 7 rows (one per SOC set), has " +
                               (rows ? std::to_string(rows->size()) + " rows" : config::render(*n)));
    return;
  }
  for (std::size_t s = 0; s < kFuzzySocSets; ++s) {
    const toml::node& rn = *rows->get(s);
    const toml::array* r = rn.as_array();
    const std::string rk = key + "[" + std::to_string(s) + "]";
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

// Exact sizes of the fuzzy lists of `section` ("fuzzy", "fuzzy_state"; the
// Schema checks order, not count).
template <class Params>
void check_fuzzy_sizes(const toml::table& root, const Params& f, config::Context& ctx, const std::string& section = "fuzzy") {
  auto size_rule = [&](const char* key, const std::vector<double>& v, std::size_t want) {
    if (v.size() == want || v.empty()) return;  // empty: the list itself was rejected (already reported)
    const toml::node* n = root.at_path(section + "." + key).node();
    const std::string msg = section + "." + key + ": has " + std::to_string(v.size()) + " values, must have " +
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
        .table("fuzzy_state", &ScooterConfig::fuzzy_state, fuzzy_state_schema(), false)
        .table("experiments", &ScooterConfig::experiments, experiments_schema(), false)
        .table("dp", &ScooterConfig::dp, dp_schema(), false)
        .table("ecms", &ScooterConfig::ecms, ecms_schema(), false)
        .table("tune", &ScooterConfig::tune, tune_schema(), false);
    return d;
  }();
  return s;
}

ScooterModel load_scooter_config(const std::filesystem::path& file) { return load_scooter_config(file, {}); }

ScooterModel load_scooter_config(const std::filesystem::path& file, const std::vector<config::Override>& overrides) {
  toml::table root = config::parse_file(file);
  if (!overrides.empty()) {  // as load_ev_config: set on the parsed file, then read by the same schema
    Problems pr;
    config::apply_overrides(root, overrides, location(file), pr);
    pr.throw_if_any();
  }
  config::Context ctx;
  ctx.file = file;
  ctx.dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  ScooterModel m;
  scooter_config_schema().read(&root, "", root.source(), m.config, ctx);
  read_rules(root, ctx, m.config.fuzzy.rules);
  check_fuzzy_sizes(root, m.config.fuzzy, ctx);
  {
    const FuzzyStateSystem def = FuzzyStateSystem::hand_default();
    read_rules(root, ctx, m.config.fuzzy_state.rules_off, "fuzzy_state.rules_off", def.rules_off);
    read_rules(root, ctx, m.config.fuzzy_state.rules_on, "fuzzy_state.rules_on", def.rules_on);
    check_fuzzy_sizes(root, m.config.fuzzy_state, ctx, "fuzzy_state");
  }
  read_tune_runs(root, ctx, "training", m.config.tune.training, {{"ece15", 300, 5.0, 0.65}});
  read_tune_runs(root, ctx, "validation", m.config.tune.validation,
                 {{"ece15", 300, 0.0, 0.65}, {"ece15", 150, 2.0, 0.60}});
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
  {
    const FuzzyStateParams& q = c.fuzzy_state;
    FuzzyStateSystem& z = m.fuzzy_state;
    std::copy(q.soc_peaks_pct.begin(), q.soc_peaks_pct.end(), z.soc_peaks_pct.begin());
    std::copy(q.pm_peaks_kW.begin(), q.pm_peaks_kW.end(), z.pm_peaks_kW.begin());
    std::copy(q.singletons_kW.begin(), q.singletons_kW.end(), z.singletons_kW.begin());
    z.rules_off = q.rules_off;
    z.rules_on = q.rules_on;
    z.p_start_kW = q.p_start_kW;
    z.p_stop_kW = q.p_stop_kW;
    z.min_on_time_s = q.min_on_time_s;
    if (auto problems = z.check(where); !problems.empty()) throw UserError(problems);
  }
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
  record_overrides(m.provenance, overrides);
  return m;
}

double scooter_top_speed_mps(const ScooterModel& m) { return road_speed_mps(m.drivetrain, m.motor.speed_max_rad_s); }

}  // namespace cf
