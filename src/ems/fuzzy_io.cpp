#include "ems/fuzzy_io.hpp"

#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/format.hpp"
#include "core/hdf5_io.hpp"

namespace cf {

std::string exact_number(double v) {
  char buf[40];
  for (int d = 15; d <= 17; ++d) {
    std::snprintf(buf, sizeof buf, "%.*g", d, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

namespace {
const char* const kPmNames[kFuzzyPmSets] = {"P0", "P1", "P2", "P3", "P4", "P5"};

// Triangle feet of set i of a strong partition (ends degenerate).
void feet(const double* c, std::size_t n, std::size_t i, double& a, double& b, double& d) {
  a = i == 0 ? c[0] : c[i - 1];
  b = c[i];
  d = i + 1 == n ? c[n - 1] : c[i + 1];
}
}  // namespace

namespace {

// The FLL text of the memoryless system `f` or, with `on`, of the stateful
// one (SPEC C.2): a third input G, the generator's state (off = 0, on = 1,
// triangles that are exactly 1 / 0 at those values), and 84 rules: f's
// table while off, on's while running (one set of membership functions).
// `extra`: a sentence added to the engine's description.
std::string fll_text(const FuzzySystem& f, const FuzzySystem* on, const std::string& name, const std::string& extra) {
  std::ostringstream o;
  auto input = [&](const char* var, const char* desc, const double* c, std::size_t n, const char* const* names) {
    o << "InputVariable: " << var << "\n"
      << "  description: " << desc << "\n"
      << "  enabled: true\n"
      << "  range: " << exact_number(c[0]) << " " << exact_number(c[n - 1]) << "\n"
      << "  lock-range: true\n";
    for (std::size_t i = 0; i < n; ++i) {
      double a, b, d;
      feet(c, n, i, a, b, d);
      o << "  term: " << names[i] << " Triangle " << exact_number(a) << " " << exact_number(b) << " " << exact_number(d)
        << "\n";
    }
  };
  o << "Engine: " << name << "\n"
    << "  description: calforge scooter energy manager, P_ba(SOC, P_m" << (on ? ", G" : "")
    << "); generator P_re = P_m - P_ba" << extra << "\n";
  input("SOC", "state of charge, %", f.soc_peaks_pct.data(), kFuzzySocSets, kFuzzySocSetNames.data());
  input("Pm", "traction drive electrical power, kW", f.pm_peaks_kW.data(), kFuzzyPmSets, kPmNames);
  if (on) {
    o << "InputVariable: G\n"
      << "  description: generator state, 0 off, 1 running\n"
      << "  enabled: true\n"
      << "  range: 0 1\n"
      << "  lock-range: true\n"
      << "  term: off Triangle -1 0 1\n"
      << "  term: on Triangle 0 1 2\n";
  }
  o << "OutputVariable: Pba\n"
    << "  description: battery power, kW (> 0 discharge)\n"
    << "  enabled: true\n"
    << "  range: " << exact_number(f.singletons_kW.front()) << " " << exact_number(f.singletons_kW.back()) << "\n"
    << "  lock-range: false\n"
    << "  aggregation: none\n"
    << "  defuzzifier: WeightedAverage TakagiSugeno\n"
    << "  default: nan\n"
    << "  lock-previous: false\n";
  for (std::size_t j = 0; j < kFuzzyOutputs; ++j)
    o << "  term: " << kFuzzyOutputNames[j] << " Constant " << exact_number(f.singletons_kW[j]) << "\n";
  o << "RuleBlock: rules\n"
    << "  enabled: true\n"
    << "  conjunction: AlgebraicProduct\n"
    << "  disjunction: none\n"
    << "  implication: none\n"
    << "  activation: General\n";
  for (const FuzzySystem* e : {&f, on}) {
    if (e == nullptr) continue;
    for (std::size_t s = 0; s < kFuzzySocSets; ++s)
      for (std::size_t p = 0; p < kFuzzyPmSets; ++p) {
        o << "  rule: if SOC is " << kFuzzySocSetNames[s] << " and Pm is " << kPmNames[p];
        if (on) o << " and G is " << (e == on ? "on" : "off");
        o << " then Pba is " << kFuzzyOutputNames[static_cast<std::size_t>(e->rules[s * kFuzzyPmSets + p])] << "\n";
      }
  }
  return o.str();
}

// The FIS text, likewise (G: trimf [-1 0 1] off, [0 1 2] on).
std::string fis_text(const FuzzySystem& f, const FuzzySystem* on, const std::string& name) {
  std::ostringstream o;
  const std::size_t rules = on ? 2 * kFuzzyRules : kFuzzyRules;
  o << "[System]\nName='" << name << "'\nType='sugeno'\nVersion=2.0\nNumInputs=" << (on ? 3 : 2)
    << "\nNumOutputs=1\nNumRules=" << rules
    << "\nAndMethod='prod'\nOrMethod='probor'\nImpMethod='prod'\nAggMethod='sum'\nDefuzzMethod='wtaver'\n";
  auto input = [&](int k, const char* var, const double* c, std::size_t n, const char* const* names) {
    o << "\n[Input" << k << "]\nName='" << var << "'\nRange=[" << exact_number(c[0]) << " " << exact_number(c[n - 1])
      << "]\nNumMFs=" << n << "\n";
    for (std::size_t i = 0; i < n; ++i) {
      double a, b, d;
      feet(c, n, i, a, b, d);
      o << "MF" << i + 1 << "='" << names[i] << "':'trimf',[" << exact_number(a) << " " << exact_number(b) << " "
        << exact_number(d) << "]\n";
    }
  };
  input(1, "SOC", f.soc_peaks_pct.data(), kFuzzySocSets, kFuzzySocSetNames.data());
  input(2, "Pm", f.pm_peaks_kW.data(), kFuzzyPmSets, kPmNames);
  if (on) o << "\n[Input3]\nName='G'\nRange=[0 1]\nNumMFs=2\nMF1='off':'trimf',[-1 0 1]\nMF2='on':'trimf',[0 1 2]\n";
  o << "\n[Output1]\nName='Pba'\nRange=[" << exact_number(f.singletons_kW.front()) << " "
    << exact_number(f.singletons_kW.back()) << "]\nNumMFs=" << kFuzzyOutputs << "\n";
  for (std::size_t j = 0; j < kFuzzyOutputs; ++j)
    o << "MF" << j + 1 << "='" << kFuzzyOutputNames[j] << "':'constant',[" << exact_number(f.singletons_kW[j]) << "]\n";
  o << "\n[Rules]\n";
  for (const FuzzySystem* e : {&f, on}) {
    if (e == nullptr) continue;
    for (std::size_t s = 0; s < kFuzzySocSets; ++s)
      for (std::size_t p = 0; p < kFuzzyPmSets; ++p) {
        o << s + 1 << " " << p + 1;
        if (on) o << " " << (e == on ? 2 : 1);
        o << ", " << e->rules[s * kFuzzyPmSets + p] + 1 << " (1) : 1\n";
      }
  }
  return o.str();
}

}  // namespace

std::string fuzzy_to_fll(const FuzzySystem& f, const std::string& name) { return fll_text(f, nullptr, name, ""); }

std::string fuzzy_to_fis(const FuzzySystem& f, const std::string& name) { return fis_text(f, nullptr, name); }

std::string fuzzy_state_to_fll(const FuzzyStateSystem& z, const std::string& name) {
  const FuzzySystem off = z.engine(false), on = z.engine(true);
  return fll_text(off, &on, name,
                  "; state machine (not in the rules): start when off and P_re >= " + exact_number(z.p_start_kW) +
                      " kW, stop when on and P_re < " + exact_number(z.p_stop_kW) + " kW after at least " +
                      exact_number(z.min_on_time_s) + " s on");
}

std::string fuzzy_state_to_fis(const FuzzyStateSystem& z, const std::string& name) {
  const FuzzySystem off = z.engine(false), on = z.engine(true);
  return fis_text(off, &on, name);
}

namespace {
std::vector<std::string> words(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> w;
  std::string x;
  while (is >> x) w.push_back(x);
  return w;
}
bool parse_real(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}
template <std::size_t N>
int index_of(const std::array<const char*, N>& names, const std::string& s) {
  for (std::size_t i = 0; i < N; ++i)
    if (s == names[i]) return static_cast<int>(i);
  return -1;
}
}  // namespace

namespace {

// What an FLL of calforge's structure holds: the memoryless system (`f`), or
// with `stateful` the stateful one (f: the off table, on: the on table, and
// the state machine's numbers from the engine's description).
struct FllParsed {
  FuzzySystem f, on;
  double p_start_kW = NAN, p_stop_kW = NAN, min_on_time_s = NAN;
};

// The number after `key` in `text` up to `unit` (e.g. " kW"), or NaN.
double number_after(const std::string& text, const std::string& key, const std::string& unit) {
  const std::size_t i = text.find(key);
  if (i == std::string::npos) return NAN;
  const std::size_t from = i + key.size(), to = text.find(unit, from);
  double v = NAN;
  if (to == std::string::npos || !parse_real(text.substr(from, to - from), v)) return NAN;
  return v;
}

FllParsed parse_fll(const std::string& text, const std::string& where, bool stateful) {
  Problems pr;
  FllParsed out;
  FuzzySystem& f = out.f;
  f.rules.fill(-1);
  out.on.rules.fill(-1);
  std::array<const char*, kFuzzyPmSets> pm_names{};
  for (std::size_t i = 0; i < kFuzzyPmSets; ++i) pm_names[i] = kPmNames[i];
  std::array<double, kFuzzySocSets * 3> soc_tri{};
  std::array<double, kFuzzyPmSets * 3> pm_tri{};
  std::array<bool, kFuzzySocSets> soc_seen{};
  std::array<bool, kFuzzyPmSets> pm_seen{};
  std::array<bool, kFuzzyOutputs> out_seen{};
  std::string section;
  std::istringstream is(text);
  std::string line;
  int ln = 0;
  auto at = [&] { return where + ":" + std::to_string(ln); };
  while (std::getline(is, line)) {
    ++ln;
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0] == "Engine:" || w[0] == "RuleBlock:") {
      section = w[0];
      continue;
    }
    if (section == "Engine:" && w[0] == "description:" && stateful) {
      out.p_start_kW = number_after(line, "start when off and P_re >= ", " kW");
      out.p_stop_kW = number_after(line, "stop when on and P_re < ", " kW");
      out.min_on_time_s = number_after(line, "after at least ", " s on");
      continue;
    }
    if (w[0] == "InputVariable:" || w[0] == "OutputVariable:") {
      section = w.size() > 1 ? w[0] + w[1] : w[0];
      if (section != "InputVariable:SOC" && section != "InputVariable:Pm" && section != "OutputVariable:Pba" &&
          !(stateful && section == "InputVariable:G"))
        pr.add(at(), "\"" + line + "\": calforge's FLL has inputs SOC, Pm" + (stateful ? ", G" : "") +
                         " and output Pba only");
      continue;
    }
    if (section == "InputVariable:G") continue;  // its two terms are fixed by the structure
    if (w[0] == "term:") {
      if (w.size() < 4) {
        pr.add(at(), "\"" + line + "\": a term needs a name, a type and its parameters");
        continue;
      }
      if (section == "OutputVariable:Pba") {
        const int j = index_of(kFuzzyOutputNames, w[1]);
        double v = 0;
        if (j < 0 || w[2] != "Constant" || w.size() != 4 || !parse_real(w[3], v)) {
          pr.add(at(), "\"" + line + "\": expected term: NLS .. PLS Constant <number>");
          continue;
        }
        f.singletons_kW[static_cast<std::size_t>(j)] = v;
        out_seen[static_cast<std::size_t>(j)] = true;
        continue;
      }
      const bool soc = section == "InputVariable:SOC";
      const int i = soc ? index_of(kFuzzySocSetNames, w[1]) : index_of(pm_names, w[1]);
      double a = 0, b = 0, c = 0;
      if (i < 0 || w[2] != "Triangle" || w.size() != 6 || !parse_real(w[3], a) || !parse_real(w[4], b) ||
          !parse_real(w[5], c)) {
        pr.add(at(), "\"" + line + "\": expected term: <set> Triangle <a> <b> <c> (sets " +
                         std::string(soc ? "ON .. SE" : "P0 .. P5") + ")");
        continue;
      }
      double* tri = soc ? soc_tri.data() : pm_tri.data();
      tri[3 * i] = a;
      tri[3 * i + 1] = b;
      tri[3 * i + 2] = c;
      (soc ? soc_seen[static_cast<std::size_t>(i)] : pm_seen[static_cast<std::size_t>(i)]) = true;
      continue;
    }
    if (w[0] == "rule:") {
      // rule: if SOC is X and Pm is Y [and G is off|on] then Pba is Z
      int s = -1, p = -1, z = -1, g = 0;
      const std::size_t k = stateful ? 4 : 0;  // the words "and G is <state>"
      if (w.size() == 13 + k && w[1] == "if" && w[2] == "SOC" && w[3] == "is" && w[5] == "and" && w[6] == "Pm" &&
          w[7] == "is" && w[9 + k] == "then" && w[10 + k] == "Pba" && w[11 + k] == "is" &&
          (!stateful || (w[9] == "and" && w[10] == "G" && w[11] == "is"))) {
        s = index_of(kFuzzySocSetNames, w[4]);
        p = index_of(pm_names, w[8]);
        z = index_of(kFuzzyOutputNames, w[12 + k]);
        if (stateful) g = w[12] == "off" ? 0 : (w[12] == "on" ? 1 : -1);
      }
      if (s < 0 || p < 0 || z < 0 || g < 0) {
        pr.add(at(), "\"" + line + "\": expected rule: if SOC is <ON..SE> and Pm is <P0..P5>" +
                         (stateful ? " and G is <off|on>" : "") + " then Pba is <NLS..PLS>");
        continue;
      }
      int& r = (g == 1 ? out.on : f).rules[static_cast<std::size_t>(s) * kFuzzyPmSets + static_cast<std::size_t>(p)];
      if (r >= 0) pr.add(at(), "rule for (" + w[4] + ", " + w[8] + (stateful ? ", " + w[12] : "") + "): given twice");
      r = z;
      continue;
    }
    // Other keys (description, enabled, range, lock-range, ...) are fixed by the structure.
  }
  for (std::size_t i = 0; i < kFuzzySocSets; ++i)
    if (!soc_seen[i]) pr.add(where, std::string("SOC term ") + kFuzzySocSetNames[i] + ": missing");
  for (std::size_t i = 0; i < kFuzzyPmSets; ++i)
    if (!pm_seen[i]) pr.add(where, std::string("Pm term ") + kPmNames[i] + ": missing");
  for (std::size_t j = 0; j < kFuzzyOutputs; ++j)
    if (!out_seen[j]) pr.add(where, std::string("Pba term ") + kFuzzyOutputNames[j] + ": missing");
  for (const FuzzySystem* e : {&f, &out.on}) {
    if (e == &out.on && !stateful) break;
    for (std::size_t k = 0; k < kFuzzyRules; ++k)
      if (e->rules[k] < 0)
        pr.add(where, std::string("rule for (") + kFuzzySocSetNames[k / kFuzzyPmSets] + ", " + kPmNames[k % kFuzzyPmSets] +
                          (stateful ? (e == &f ? ", off" : ", on") : "") + "): missing");
  }
  if (stateful && !(std::isfinite(out.p_start_kW) && std::isfinite(out.p_stop_kW) && std::isfinite(out.min_on_time_s)))
    pr.add(where, "the engine's description does not state the state machine (\"start when off and P_re >= X kW, "
                  "stop when on and P_re < Y kW after at least Z s on\")");
  pr.throw_if_any();
  for (std::size_t i = 0; i < kFuzzySocSets; ++i) f.soc_peaks_pct[i] = soc_tri[3 * i + 1];
  for (std::size_t i = 0; i < kFuzzyPmSets; ++i) f.pm_peaks_kW[i] = pm_tri[3 * i + 1];
  // A strong partition: each triangle's feet are its neighbours' peaks (ends degenerate).
  auto check_partition = [&](const double* tri, const double* c, std::size_t n, const char* var) {
    for (std::size_t i = 0; i < n; ++i) {
      double a, b, d;
      feet(c, n, i, a, b, d);
      if (tri[3 * i] != a || tri[3 * i + 2] != d)
        pr.add(where, std::string(var) + " term " + std::to_string(i) + ": Triangle " + exact_number(tri[3 * i]) + " " +
                          exact_number(tri[3 * i + 1]) + " " + exact_number(tri[3 * i + 2]) +
                          ": the feet must be the neighbouring peaks (a strong partition)");
    }
  };
  check_partition(soc_tri.data(), f.soc_peaks_pct.data(), kFuzzySocSets, "SOC");
  check_partition(pm_tri.data(), f.pm_peaks_kW.data(), kFuzzyPmSets, "Pm");
  for (const auto& p : f.check(where)) pr.add(p);
  pr.throw_if_any();
  out.on.soc_peaks_pct = f.soc_peaks_pct;
  out.on.pm_peaks_kW = f.pm_peaks_kW;
  out.on.singletons_kW = f.singletons_kW;
  return out;
}

std::string file_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw UserError(file.generic_string(), "cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

FuzzySystem fuzzy_from_fll(const std::string& text, const std::string& where) {
  return parse_fll(text, where, false).f;
}

FuzzyStateSystem fuzzy_state_from_fll(const std::string& text, const std::string& where) {
  const FllParsed p = parse_fll(text, where, true);
  FuzzyStateSystem z;
  z.soc_peaks_pct = p.f.soc_peaks_pct;
  z.pm_peaks_kW = p.f.pm_peaks_kW;
  z.singletons_kW = p.f.singletons_kW;
  z.rules_off = p.f.rules;
  z.rules_on = p.on.rules;
  z.p_start_kW = p.p_start_kW;
  z.p_stop_kW = p.p_stop_kW;
  z.min_on_time_s = p.min_on_time_s;
  if (auto pr = z.check(where); !pr.empty()) throw UserError(pr);
  return z;
}

bool fll_is_stateful(const std::string& text) { return text.find("\nInputVariable: G\n") != std::string::npos; }

FuzzySystem read_fll_file(const std::filesystem::path& file) {
  return fuzzy_from_fll(file_text(file), file.generic_string());
}

const FuzzyIndexAxes& fuzzy_index_axes() {
  static const FuzzyIndexAxes a = [] {
    auto idx_axis = [](const char* n, const char* desc, std::size_t count) {
      std::vector<double> v;
      for (std::size_t i = 0; i < count; ++i) v.push_back(static_cast<double>(i));
      return TableAxis{n, "-", desc, v};
    };
    return FuzzyIndexAxes{idx_axis("fuzzy_soc_set", "SOC set index (0 ON .. 6 SE)", kFuzzySocSets),
                          idx_axis("fuzzy_pm_set", "motor-power set index (0 .. 5)", kFuzzyPmSets),
                          idx_axis("fuzzy_output_set", "output singleton index (0 NLS .. 6 ZE .. 12 PLS)",
                                   kFuzzyOutputs)};
  }();
  return a;
}

TableSet fuzzy_table_set(const FuzzySystem& f, const std::string& name, const std::string& description,
                         const Provenance& provenance) {
  TableSet s;
  s.name = name;
  s.description = description;
  s.provenance = provenance;
  const TableAxis& s_idx = fuzzy_index_axes().soc;
  const TableAxis& p_idx = fuzzy_index_axes().pm;
  const TableAxis& o_idx = fuzzy_index_axes().output;
  auto add = [&](const char* n, const char* unit, const char* desc, std::vector<TableAxis> axes, std::vector<double> v,
                 bool ecu) {
    Table& t = s.add(n, unit, desc, std::move(axes), std::move(v));
    if (ecu) mark_ecu(t);
  };
  add("fuzzy_soc_peaks_pct", "%", "SOC set peaks ON .. SE", {s_idx}, {f.soc_peaks_pct.begin(), f.soc_peaks_pct.end()}, true);
  add("fuzzy_pm_peaks_kW", "kW", "motor-power set peaks", {p_idx}, {f.pm_peaks_kW.begin(), f.pm_peaks_kW.end()}, true);
  add("fuzzy_singletons_kW", "kW", "output singletons NLS .. PLS (battery power)", {o_idx},
      {f.singletons_kW.begin(), f.singletons_kW.end()}, false);
  const std::array<double, kFuzzyRules> z = f.map_kW();
  std::vector<double> rules(f.rules.begin(), f.rules.end()), map(z.begin(), z.end());
  add("fuzzy_rule_consequent", "-", "rule table: output singleton index of rule (SOC set, P_m set)", {s_idx, p_idx},
      rules, false);
  const TableAxis soc_ax{"fuzzy_soc_pct", "%", "SOC set peaks (ON .. SE)",
                         std::vector<double>(f.soc_peaks_pct.begin(), f.soc_peaks_pct.end())};
  const TableAxis pm_ax{"fuzzy_motor_power_kW", "kW", "motor electrical power set peaks",
                        std::vector<double>(f.pm_peaks_kW.begin(), f.pm_peaks_kW.end())};
  add("fuzzy_battery_power_kW", "kW", "battery power P_ba(SOC, P_m): the 42-rule system as its exact bilinear map",
      {soc_ax, pm_ax}, map, true);
  s.tables.back().attributes["interpolation"] = "bilinear, clamped at the edges (identical to the rule form)";
  std::vector<double> ds, dp, dense;
  for (int i = 0; i <= 100; ++i) ds.push_back(static_cast<double>(i));
  for (int j = 0; j <= 60; ++j) dp.push_back(0.1 * j);
  const FuzzyMap fm(f);
  for (double x : ds)
    for (double y : dp) dense.push_back(fm.evaluate(x, y));
  add("fuzzy_battery_power_dense_kW", "kW", "the same map sampled on a dense grid (bilinear on it is an approximation)",
      {TableAxis{"soc_pct", "%", "SOC, 0 .. 100 % step 1 %", ds},
       TableAxis{"motor_power_kW", "kW", "motor electrical power, 0 .. 6 kW step 0.1 kW", dp}},
      dense, false);
  return s;
}

namespace {
// A stored rule consequent back to its output index; -1 (which the system's
// check names) when it is not an integer in 0 .. 12.
int consequent_of(double v) {
  return (v >= 0 && v <= static_cast<double>(kFuzzyOutputs - 1) && v == std::floor(v)) ? static_cast<int>(v) : -1;
}
}  // namespace

FuzzySystem read_fuzzy_tables(const std::filesystem::path& file) {
  if (file.extension() == ".fll") return read_fll_file(file);
  const TableSet s = read_h5_single(file);
  const std::string where = file.generic_string();
  auto get = [&](const char* n, std::size_t size) -> const std::vector<double>& {
    const Table* t = s.find(n);
    if (t == nullptr || t->values.size() != size)
      throw UserError(where, std::string("table ") + n + ": missing or not of " + std::to_string(size) +
                                 " values (not a tuned fuzzy system's table set)");
    return t->values;
  };
  FuzzySystem f;
  const auto& a = get("fuzzy_soc_peaks_pct", kFuzzySocSets);
  const auto& b = get("fuzzy_pm_peaks_kW", kFuzzyPmSets);
  const auto& c = get("fuzzy_singletons_kW", kFuzzyOutputs);
  const auto& r = get("fuzzy_rule_consequent", kFuzzyRules);
  std::copy(a.begin(), a.end(), f.soc_peaks_pct.begin());
  std::copy(b.begin(), b.end(), f.pm_peaks_kW.begin());
  std::copy(c.begin(), c.end(), f.singletons_kW.begin());
  for (std::size_t k = 0; k < kFuzzyRules; ++k) f.rules[k] = consequent_of(r[k]);
  if (auto p = f.check(where); !p.empty()) throw UserError(p);
  return f;
}

FuzzyStateSystem read_fuzzy_state_tables(const std::filesystem::path& file) {
  const std::string where = file.generic_string();
  if (file.extension() == ".fll") return fuzzy_state_from_fll(file_text(file), where);
  const TableSet s = read_h5_single(file);
  auto get = [&](const std::string& n, std::size_t size) -> const Table& {
    const Table* t = s.find(n);
    if (t == nullptr || t->values.size() != size)
      throw UserError(where, "table " + n + ": missing or not of " + std::to_string(size) +
                                 " values (not a table set with the stateful manager's tables)");
    return *t;
  };
  FuzzyStateSystem z;
  const Table& off = get("fuzzy_state_off_battery_power_kW", kFuzzyRules);
  if (off.axes.size() != 2 || off.axes[0].breakpoints.size() != kFuzzySocSets || off.axes[1].breakpoints.size() != kFuzzyPmSets)
    throw UserError(where, "table fuzzy_state_off_battery_power_kW: not a 7 x 6 map on the set centres");
  std::copy(off.axes[0].breakpoints.begin(), off.axes[0].breakpoints.end(), z.soc_peaks_pct.begin());
  std::copy(off.axes[1].breakpoints.begin(), off.axes[1].breakpoints.end(), z.pm_peaks_kW.begin());
  const auto& y = get("fuzzy_state_singletons_kW", kFuzzyOutputs).values;
  std::copy(y.begin(), y.end(), z.singletons_kW.begin());
  for (const bool running : {false, true}) {
    const auto& r = get(std::string("fuzzy_state_") + (running ? "on" : "off") + "_rule_consequent", kFuzzyRules).values;
    auto& dst = running ? z.rules_on : z.rules_off;
    for (std::size_t k = 0; k < kFuzzyRules; ++k) dst[k] = consequent_of(r[k]);
  }
  z.p_start_kW = get("fuzzy_state_p_start_kW", 1).values[0];
  z.p_stop_kW = get("fuzzy_state_p_stop_kW", 1).values[0];
  z.min_on_time_s = get("fuzzy_state_min_on_time_s", 1).values[0];
  if (auto p = z.check(where); !p.empty()) throw UserError(p);
  return z;
}

}  // namespace cf
