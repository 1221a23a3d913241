#include "study/study_runner.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>

#include "calforge/version.hpp"
#include "core/atomic_file.hpp"
#include "core/format.hpp"
#include "core/hdf5_io.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "core/provenance.hpp"
#include "core/sha256.hpp"
#include "study/study_pipeline.hpp"

namespace cf {
namespace fs = std::filesystem;
using nlohmann::json;

fs::path study_journal_dir(const fs::path& out) {
  fs::path p = out;
  p.replace_extension(".cases");
  return p;
}

namespace {

std::string case_file_stem(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "case_%06zu", index);
  return buf;
}

// The running program's own bytes: any rebuild (a model change not yet
// committed included) makes earlier journal entries stale.
const std::string& build_identity() {
  static const std::string id = [] {
    std::string v = std::string(kVersion) + "|" + kGitCommit;
    try {
      v += "|" + sha256_hex(read_file("/proc/self/exe"));
    } catch (const std::exception&) {
      // No /proc (not Linux): version and commit only.
    }
    return v;
  }();
  return id;
}

// What makes a finished case reusable: the calforge build, the case's inputs
// (config + components + overrides) and the pipeline's options.
std::string case_key(const StudySpec& s, const std::string& inputs_sha256) {
  std::string k = build_identity() + "|" + inputs_sha256 + "|" + s.pipeline + "|" +
                  s.ev.regen_method + "|" + (s.keep_tables ? "tables" : "no-tables");
  for (const auto& c : s.ev.cycles) k += "|cycle:" + c;
  for (const auto& b : s.ev.braking) k += "|braking:" + b;
  return sha256_hex(k);
}

json to_json(const StudyCase& c, const std::string& key, const CaseResult& r) {
  json j;
  j["case"] = c.index;
  j["label"] = c.label();
  j["key"] = key;
  json m = json::array();
  for (const auto& x : r.metrics) m.push_back({{"name", x.name}, {"unit", x.unit}, {"description", x.description}, {"value", x.value}});
  j["metrics"] = m;
  return j;
}

// A journal entry if it exists, parses, and matches `key`; else nothing (the
// case runs again).
std::optional<CaseResult> read_entry(const fs::path& file, const std::string& key) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    const json j = json::parse(read_file(file));
    if (j.at("key").get<std::string>() != key) return std::nullopt;
    CaseResult r;
    for (const auto& m : j.at("metrics"))
      r.metrics.push_back({m.at("name").get<std::string>(), m.at("unit").get<std::string>(),
                           m.at("description").get<std::string>(), m.at("value").get<double>()});
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable (should not happen: entries are written atomically)
  }
}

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

TableSet cases_table(const StudySpec& spec, const std::vector<StudyCase>& cases, const std::vector<CaseResult>& results) {
  TableSet t;
  t.name = "cases";
  t.description = "study " + spec.file.filename().generic_string() + (spec.description.empty() ? "" : ": " + spec.description) +
                  "; one row per case, varied parameters then metrics";
  t.provenance = make_provenance(spec.file, {{"base", spec.base}});
  t.provenance.settings["study.pipeline"] = spec.pipeline;
  t.provenance.settings["study.combine"] = spec.combine;
  t.provenance.settings["study.ev.regen_method"] = spec.ev.regen_method;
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

}  // namespace

StudyOutcome run_study(const StudySpec& spec, const StudyRunOptions& o) {
  StudyOutcome out;
  const StudyInputs in = load_study_inputs(spec);
  const std::vector<StudyCase> cases = expand_cases(spec);
  out.total = cases.size();
  out.h5 = o.out;
  out.csv = fs::path(o.out).replace_extension(".csv");
  out.journal = study_journal_dir(o.out);

  // 1. Every case is checked before anything runs.
  std::vector<std::string> keys(cases.size());
  {
    std::vector<std::vector<Problem>> problems(cases.size());  // per case: the report is in case order
    parallel_for(cases.size(), std::max(1u, o.jobs), [&](std::size_t i) {
      try {
        keys[i] = case_key(spec, check_case(in, cases[i]));
      } catch (const UserError& e) {
        for (const auto& p : e.problems()) problems[i].push_back({location(spec.file), cases[i].label() + ": " + p.str()});
      }
    });
    std::vector<Problem> list;
    for (const auto& v : problems) list.insert(list.end(), v.begin(), v.end());
    if (!list.empty()) throw UserError(list);
  }

  // 2. Resume: finished cases with a matching journal entry are kept.
  ensure_writable_dir(out.journal);
  std::vector<std::optional<CaseResult>> results(cases.size());
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    results[i] = read_entry(out.journal / (case_file_stem(i) + ".json"), keys[i]);
    if (results[i] && spec.keep_tables && !fs::exists(out.journal / (case_file_stem(i) + ".h5"))) results[i].reset();
    if (!results[i]) pending.push_back(i);
  }
  out.resumed = cases.size() - pending.size();

  // 3. Run the rest; each finished case is journaled at once.
  {
    Progress bar("study " + spec.file.filename().string(), cases.size(), progress_mode(o.progress_lines));
    bar.skip(out.resumed);
    std::atomic<std::size_t> ran{0};
    parallel_for(pending.size(), std::max(1u, o.jobs), [&](std::size_t k) {
      if (o.stop != nullptr && o.stop->load()) return;
      const std::size_t i = pending[k];
      CaseResult r = run_case(in, cases[i]);
      const fs::path stem = out.journal / case_file_stem(i);
      if (r.tables) {
        r.tables->name = case_file_stem(i);
        write_h5(fs::path(stem).replace_extension(".h5"), *r.tables);
        r.tables.reset();
      }
      write_file_atomic(fs::path(stem).replace_extension(".json"), to_json(cases[i], keys[i], r).dump(1) + "\n");
      results[i] = std::move(r);
      ++ran;
      bar.tick();
    });
    out.ran = ran.load();
  }
  if (o.stop != nullptr && o.stop->load()) {
    out.interrupted = true;
    return out;
  }

  // 4. The cases table (+ each case's tables), from the journal's results.
  std::vector<CaseResult> done;
  for (auto& r : results) done.push_back(std::move(*r));
  for (std::size_t i = 1; i < done.size(); ++i) {
    bool same = done[i].metrics.size() == done[0].metrics.size();
    for (std::size_t m = 0; same && m < done[i].metrics.size(); ++m) same = done[i].metrics[m].name == done[0].metrics[m].name;
    if (!same) throw std::runtime_error("study: case " + std::to_string(i) + " has different metrics than case 0");
  }
  const TableSet table = cases_table(spec, cases, done);
  table.validate();
  std::vector<TableSet> sets{table};
  if (spec.keep_tables)
    for (std::size_t i = 0; i < cases.size(); ++i)
      sets.push_back(read_h5_single(out.journal / (case_file_stem(i) + ".h5")));
  write_h5(out.h5, sets);
  write_file_atomic(out.csv, cases_csv(table));
  if (o.remove_journal) fs::remove_all(out.journal);
  return out;
}

}  // namespace cf
