#include "study/study_cases_table.hpp"

#include <map>

#include "core/format.hpp"
#include "core/provenance.hpp"

namespace cf::study {

namespace {

// Unit of a config key, from calforge's naming convention (unit last).
std::string unit_of_key(const std::string& key) {
  static const std::map<std::string, std::string> units{
      {"kg", "kg"}, {"A", "A"}, {"V", "V"}, {"pct", "%"}, {"rpm", "rpm"}, {"Nm", "N*m"}, {"kW", "kW"}, {"W", "W"},
      {"m", "m"}, {"s", "s"}, {"mps", "m/s"}, {"kmh", "km/h"}, {"ohm", "ohm"}, {"Ah", "A*h"}, {"C", "degC"},
      {"m2", "m^2"}, {"Nm2", "N*m^2"}, {"rad", "rad"}, {"deg", "deg"}, {"g", "g"}};
  const auto us = key.rfind('_');
  if (us == std::string::npos) return "-";
  const auto it = units.find(key.substr(us + 1));
  return it == units.end() ? "-" : it->second;
}

std::string column_name(const std::string& key) {
  std::string r;
  for (char ch : key) r += (ch == '.') ? '_' : ch;
  return r;
}

double as_number(const config::OverrideValue& v, const StudyParameter& p) {
  if (const auto* b = std::get_if<bool>(&v)) return *b ? 1.0 : 0.0;
  if (const auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  // Strings: the index of the level.
  for (std::size_t k = 0; k < p.values.size(); ++k)
    if (p.values[k] == v) return static_cast<double>(k);
  return 0.0;
}

}  // namespace

TableSet cases_table(const StudySpec& spec, const std::vector<StudyCase>& cases, const std::vector<CaseResult>& results) {
  TableSet t;
  t.name = "cases";
  t.description = "study " + spec.file.filename().generic_string() + (spec.description.empty() ? "" : ": " + spec.description) +
                  "; one row per case, varied parameters then metrics";
  t.provenance = make_provenance(spec.file, {{"base", spec.base}});
  t.provenance.settings["study.pipeline"] = spec.pipeline;
  t.provenance.settings["study.combine"] = spec.combine;
  if (spec.pipeline == "ev") t.provenance.settings["study.ev.regen_method"] = spec.ev.regen_method;
  if (spec.pipeline == "ems_tune") t.provenance.settings["study.ems.tune_on"] = spec.ems.tune_on;
  for (const auto& f : spec.fixed) t.provenance.settings["study.set." + f.key] = config::render_override(f.value);
  TableAxis axis{"case_id", "-", "case index in expansion order (product: last parameter fastest)", {}};
  for (const auto& c : cases) axis.breakpoints.push_back(static_cast<double>(c.index));
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const StudyParameter& p = spec.parameters[k];
    Table col{column_name(p.key), unit_of_key(p.key), "varied config key " + p.key, {axis}, {}, {}};
    col.attributes["role"] = "parameter";
    col.attributes["key"] = p.key;
    if (std::holds_alternative<std::string>(p.values.front())) {
      std::string levels;
      for (const auto& v : p.values) levels += (levels.empty() ? "" : ", ") + config::render_override(v);
      col.attributes["levels"] = levels;
      col.description += " (index into levels)";
    }
    for (const auto& c : cases) col.values.push_back(as_number(c.overrides[k].value, p));
    t.tables.push_back(std::move(col));
  }
  const auto& first = results.front().metrics;
  for (std::size_t m = 0; m < first.size(); ++m) {
    Table col{first[m].name, first[m].unit, first[m].description, {axis}, {}, {}};
    col.attributes["role"] = "metric";
    for (const auto& r : results) col.values.push_back(r.metrics.at(m).value);
    t.tables.push_back(std::move(col));
  }
  return t;
}

std::string cases_csv(const TableSet& t) {
  std::string s = "# " + t.description + "\n# units:";
  s += " case_id [-]";
  for (const auto& col : t.tables) s += ", " + col.name + " [" + col.unit + "]";
  s += "\ncase_id";
  for (const auto& col : t.tables) s += "," + col.name;
  s += "\n";
  const auto& ids = t.tables.front().axes.front().breakpoints;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    s += num(ids[i], 17);
    for (const auto& col : t.tables) s += "," + num(col.values[i], 17);
    s += "\n";
  }
  return s;
}

}  // namespace cf::study
