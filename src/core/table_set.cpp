#include "core/table_set.hpp"

#include <cmath>
#include <set>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/sha256.hpp"
#include "table_hash_form.h"

namespace cf {

namespace {

bool is_c_identifier(std::string_view s) {
  if (s.empty()) return false;
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (!alpha(s[0])) return false;
  for (char c : s) {
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  }
  return true;
}

// Axis names become parameter names of the generated C/C++ lookup functions.
bool is_c_keyword(std::string_view s) {
  static const std::set<std::string_view> kw = {
      "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
      "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
      "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
      "union", "unsigned", "void", "volatile", "while", "_Bool", "_Complex", "_Imaginary",
      // C++ keywords a C++ translation unit including a generated header would reject
      "bool", "catch", "class", "delete", "false", "friend", "namespace", "new", "operator",
      "private", "protected", "public", "template", "this", "throw", "true", "try", "typename",
      "using", "virtual", "nullptr", "constexpr", "decltype", "noexcept", "static_assert"};
  return kw.count(s) != 0;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

void check_name(Problems& out, const std::string& where, const char* what,
                const std::string& name) {
  if (!is_c_identifier(name)) {
    out.add(where, std::string(what) + " name " + quoted(name) +
                       " is not a C identifier ([A-Za-z_][A-Za-z0-9_]*)");
  } else if (is_c_keyword(name)) {
    out.add(where, std::string(what) + " name " + quoted(name) + " is a C/C++ keyword");
  }
}

void check_axis(Problems& out, const std::string& where, const TableAxis& a) {
  check_name(out, where, "axis", a.name);
  if (a.breakpoints.empty()) {
    out.add(where, "axis has no breakpoints");
    return;
  }
  for (std::size_t i = 0; i < a.breakpoints.size(); ++i) {
    if (!std::isfinite(a.breakpoints[i])) {
      out.add(where, "breakpoints[" + std::to_string(i) + "] = " + g17(a.breakpoints[i]) +
                         ": must be finite");
      return;
    }
  }
  for (std::size_t i = 1; i < a.breakpoints.size(); ++i) {
    if (!(a.breakpoints[i] > a.breakpoints[i - 1])) {
      out.add(where, "breakpoints[" + std::to_string(i) + "] = " + g17(a.breakpoints[i]) +
                         " <= breakpoints[" + std::to_string(i - 1) + "] = " +
                         g17(a.breakpoints[i - 1]) + ": must be strictly increasing");
      return;
    }
  }
}

std::string index_text(const Table& t, std::size_t k) {
  if (t.axes.size() == 3 && !t.axes[1].breakpoints.empty() && !t.axes[2].breakpoints.empty()) {
    const std::size_t n1 = t.axes[1].breakpoints.size(), n2 = t.axes[2].breakpoints.size();
    return "(" + std::to_string(k / (n1 * n2)) + ", " + std::to_string(k / n2 % n1) + ", " + std::to_string(k % n2) + ")";
  }
  if (t.axes.size() == 2 && !t.axes[1].breakpoints.empty()) {
    const std::size_t n1 = t.axes[1].breakpoints.size();
    return "(" + std::to_string(k / n1) + ", " + std::to_string(k % n1) + ")";
  }
  return "[" + std::to_string(k) + "]";
}

}  // namespace

std::size_t Table::size() const {
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.breakpoints.size();
  return n;
}

void TableSet::validate() const {
  Problems out;
  const std::string set_where = "table set " + name;
  check_name(out, set_where, "table set", name);

  std::map<std::string, std::size_t> table_index;   // name -> first table with it
  std::map<std::string, const TableAxis*> axis_def;  // name -> first definition
  std::map<std::string, std::string> axis_owner;     // name -> table defining it first
  for (std::size_t ti = 0; ti < tables.size(); ++ti) {
    const Table& t = tables[ti];
    const std::string where = set_where + ": table " + (t.name.empty() ? "#" + std::to_string(ti) : t.name);
    check_name(out, where, "table", t.name);
    if (auto [it, fresh] = table_index.emplace(t.name, ti); !fresh) {
      out.add(where, "table name " + quoted(t.name) + " used twice (tables #" +
                         std::to_string(it->second) + " and #" + std::to_string(ti) + ")");
    }
    if (t.axes.size() > 3) {
      out.add(where, "has " + std::to_string(t.axes.size()) +
                         " axes: at most 3 are supported (scalar, curve, map, 3-D table)");
    }
    bool axes_ok = true;
    for (std::size_t ai = 0; ai < t.axes.size(); ++ai) {
      const TableAxis& a = t.axes[ai];
      const std::string awhere = where + ": axis " + (a.name.empty() ? "#" + std::to_string(ai) : a.name);
      const std::size_t before = out.size();
      check_axis(out, awhere, a);
      if (out.size() != before) axes_ok = false;
      for (std::size_t aj = 0; aj < ai; ++aj) {
        if (t.axes[aj].name == a.name) {
          out.add(awhere, "axis used twice in the same table (dimensions " + std::to_string(aj) +
                              " and " + std::to_string(ai) + ")");
        }
      }
      auto [it, fresh] = axis_def.emplace(a.name, &a);
      if (fresh) {
        axis_owner[a.name] = t.name;
        continue;
      }
      const TableAxis& d = *it->second;
      const std::string other = "axis " + a.name + " of table " + axis_owner[a.name];
      if (d.unit != a.unit) {
        out.add(awhere, "unit " + quoted(a.unit) + " differs from unit " + quoted(d.unit) + " of " +
                            other + " (axes are shared by name)");
      }
      if (d.breakpoints != a.breakpoints) {
        out.add(awhere, "breakpoints differ from those of " + other + " (axes are shared by name)");
      }
      if (d.description != a.description) {
        out.add(awhere, "description differs from that of " + other + " (axes are shared by name)");
      }
    }
    if (axes_ok && t.values.size() != t.size()) {
      std::string dims;
      for (const auto& a : t.axes) {
        dims += (dims.empty() ? "" : " x ") + std::to_string(a.breakpoints.size());
      }
      out.add(where, "has " + std::to_string(t.values.size()) + " values but its axes (" +
                         (dims.empty() ? std::string("scalar") : dims) + ") need " +
                         std::to_string(t.size()));
    }
    std::size_t bad = 0, first_bad = 0;
    for (std::size_t k = 0; k < t.values.size(); ++k) {
      if (!std::isfinite(t.values[k])) {
        if (bad++ == 0) first_bad = k;
      }
    }
    if (bad > 0) {
      out.add(where, "value" + index_text(t, first_bad) + " = " + g17(t.values[first_bad]) +
                         ": must be finite" +
                         (bad > 1 ? " (" + std::to_string(bad) + " non-finite values in all)" : ""));
    }
  }
  for (const auto& [axis_name, def] : axis_def) {
    if (auto it = table_index.find(axis_name); it != table_index.end()) {
      out.add(set_where + ": table " + axis_owner[axis_name] + ": axis " + axis_name,
              "axis has the same name as table #" + std::to_string(it->second) +
                  " (tables and axes share one namespace)");
    }
  }
  out.throw_if_any();
}

Table& TableSet::add(std::string table_name, std::string unit, std::string table_description,
                    std::vector<TableAxis> axes, std::vector<double> values) {
  Table t;
  t.name = std::move(table_name);
  t.unit = std::move(unit);
  t.description = std::move(table_description);
  t.axes = std::move(axes);
  t.values = std::move(values);
  tables.push_back(std::move(t));
  return tables.back();
}

const Table& TableSet::table(const std::string& table_name) const {
  if (const Table* t = find(table_name)) return *t;
  throw std::out_of_range("table set " + name + " has no table " + table_name);
}

Table* TableSet::find(const std::string& table_name) {
  for (auto& t : tables) {
    if (t.name == table_name) return &t;
  }
  return nullptr;
}

const Table* TableSet::find(const std::string& table_name) const {
  return const_cast<TableSet*>(this)->find(table_name);
}

// Canonical form, version 1. Provenance is left out on purpose: the hash
// identifies the tables, not how or where they were built.
// The canonical form is formats/table_hash_form.h's, the one calforge-rt
// checks the files against.
std::string TableSet::content_sha256() const {
  std::string s;
  const cf_hash_feed feed = [](void* ctx, const char* bytes, std::size_t n) {
    static_cast<std::string*>(ctx)->append(bytes, n);
  };
  cf_hash_form_set(feed, &s, name.c_str(), description.c_str(), tables.size());
  std::vector<cf_hash_axis> axes;
  std::vector<cf_hash_attribute> attributes;
  for (const Table& t : tables) {
    axes.clear();
    for (const TableAxis& a : t.axes) {
      axes.push_back({a.name.c_str(), a.unit.c_str(), a.description.c_str(), a.breakpoints.data(), a.breakpoints.size()});
    }
    attributes.clear();
    for (const auto& [k, v] : t.attributes) attributes.push_back({k.c_str(), v.c_str()});  // std::map: key order
    const cf_hash_table view{t.name.c_str(), t.unit.c_str(), t.description.c_str(), axes.data(), axes.size(),
                             t.values.data(), t.values.size(), attributes.data(), attributes.size()};
    cf_hash_form_table(feed, &s, &view);
  }
  return sha256_hex(s);
}

namespace {
constexpr const char* kEcu = "ecu";
constexpr const char* kPlant = "plant";
bool marked(const Table& t, const char* attribute) {
  const auto it = t.attributes.find(attribute);
  return it != t.attributes.end() && it->second == "yes";
}
template <class Keep>
TableSet subset(const TableSet& set, Keep keep) {
  TableSet out = set;
  out.tables.clear();
  for (const Table& t : set.tables) {
    if (keep(t)) out.tables.push_back(t);
  }
  return out;
}
}  // namespace

void mark_ecu(Table& t) { t.attributes[kEcu] = "yes"; }

void mark_plant(TableSet& set) {
  for (Table& t : set.tables) t.attributes[kPlant] = "yes";
}

TableSet ecu_subset(const TableSet& set) {
  return subset(set, [](const Table& t) { return marked(t, kEcu); });
}

TableSet without_plant(const TableSet& set) {
  return subset(set, [](const Table& t) { return !marked(t, kPlant); });
}

TableSet with_plant(const TableSet& set, const TableSet& plant) {
  TableSet out = set;
  out.tables.insert(out.tables.end(), plant.tables.begin(), plant.tables.end());
  return out;
}

}  // namespace cf
