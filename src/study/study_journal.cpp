#include "study/study_journal.hpp"

#include <cstdio>
#include <iostream>

#include "calforge/version.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/hdf5_io.hpp"
#include "core/sha256.hpp"

namespace cf {
namespace fs = std::filesystem;
using nlohmann::json;

fs::path study_journal_dir(const fs::path& out) {
  fs::path p = out;
  p.replace_extension(".cases");
  return p;
}

namespace study {

std::string case_file_stem(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "case_%06zu", index);
  return buf;
}

fs::path journal_json(const fs::path& journal, std::size_t index) { return journal / (case_file_stem(index) + ".json"); }
fs::path journal_h5(const fs::path& journal, std::size_t index) { return journal / (case_file_stem(index) + ".h5"); }

namespace {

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

// The first line of an error's text (a UserError holds one line per problem).
std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

// Moves a damaged journal file out of the way (replacing an older
// <name>.broken) and says so in one line; the case then runs again.
void set_aside(const fs::path& file, std::size_t index, const std::string& why) {
  fs::path broken = file;
  broken += ".broken";
  std::error_code ec;
  fs::rename(file, broken, ec);
  if (ec)
    throw UserError(file.generic_string(), "damaged study journal entry (" + why + ") and it cannot be moved aside (" +
                                               ec.message() + "): delete it and run the study again");
  std::cerr << "note: study journal: " << file.generic_string() << " is damaged (" << why << "); set aside as "
            << broken.filename().generic_string() << ", case " << index << " runs again\n";
}

// The entry of case `index` if it exists, parses, and matches `key`; else
// nothing (the case runs again). An entry that does not parse is set aside
// (entries are written atomically: only damage makes one unreadable).
std::optional<CaseResult> read_entry(const fs::path& file, std::size_t index, const std::string& key) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  json j;
  try {
    j = json::parse(read_file(file));
    if (j.at("key").get<std::string>() != key) return std::nullopt;  // stale: another build or other inputs
    return case_result_from_json(j);
  } catch (const std::exception& e) {
    set_aside(file, index, first_line(e.what()));
    return std::nullopt;
  }
}

// True when the tables file of case `index` reads back (checksums
// included); a damaged one is set aside.
bool tables_readable(const fs::path& file, std::size_t index) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  try {
    (void)read_h5_single(file);
    return true;
  } catch (const std::exception& e) {
    set_aside(file, index, first_line(e.what()));
    return false;
  }
}

}  // namespace

std::string case_key(const StudySpec& s, const std::string& inputs_sha256) {
  std::string k = build_identity() + "|" + inputs_sha256 + "|" + s.pipeline + "|" +
                  s.ev.regen_method + "|" + (s.keep_tables ? "tables" : "no-tables");
  for (const auto& c : s.ev.cycles) k += "|cycle:" + c;
  for (const auto& b : s.ev.braking) k += "|braking:" + b;
  if (s.pipeline != "ev") k += "|tune_on:" + s.ems.tune_on;  // (the [set] overrides are in the inputs hash)
  return sha256_hex(k);
}

json case_entry_json(const StudyCase& c, const std::string& key, const CaseResult& r) {
  json j;
  j["case"] = c.index;
  j["label"] = c.label();
  j["key"] = key;
  json m = json::array();
  for (const auto& x : r.metrics) m.push_back({{"name", x.name}, {"unit", x.unit}, {"description", x.description}, {"value", x.value}});
  j["metrics"] = m;
  return j;
}

CaseResult case_result_from_json(const json& j) {
  CaseResult r;
  for (const auto& m : j.at("metrics"))
    r.metrics.push_back({m.at("name").get<std::string>(), m.at("unit").get<std::string>(),
                         m.at("description").get<std::string>(), m.at("value").get<double>()});
  return r;
}

std::vector<std::size_t> pending_cases(const StudySpec& spec, const std::vector<std::string>& keys, const fs::path& journal,
                                       std::vector<std::optional<CaseResult>>& results) {
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    results[i] = read_entry(journal_json(journal, i), i, keys[i]);
    if (results[i] && spec.keep_tables && !tables_readable(journal_h5(journal, i), i)) results[i].reset();
    if (!results[i]) pending.push_back(i);
  }
  return pending;
}

// Both writes atomic: a kill leaves the old state or the new one.
void journal_entry(const fs::path& journal, const StudyCase& c, const std::string& key, const CaseResult& r) {
  write_file_atomic(journal_json(journal, c.index), case_entry_json(c, key, r).dump(1) + "\n");
}

void journal_case(const fs::path& journal, const StudyCase& c, const std::string& key, CaseResult& r) {
  if (r.tables) {
    r.tables->name = case_file_stem(c.index);
    write_h5(journal_h5(journal, c.index), *r.tables);
    r.tables.reset();
  }
  journal_entry(journal, c, key, r);
}

TableSet read_case_tables(const fs::path& journal, std::size_t index) {
  const fs::path file = journal_h5(journal, index);
  try {
    return read_h5_single(file);
  } catch (const std::exception& e) {
    throw UserError(file.generic_string(), "study journal entry of case " + std::to_string(index) + " unreadable (" +
                                               first_line(e.what()) + "): delete it and run the study again");
  }
}

}  // namespace study
}  // namespace cf
