#include "core/config_override.hpp"

#include "core/format.hpp"

namespace cf::config {

std::string render_override(const OverrideValue& v) {
  struct {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long long i) const { return std::to_string(i); }
    std::string operator()(double d) const { return num(d); }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
  } r;
  return std::visit(r, v);
}

namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

void set_value(toml::table& t, const std::string& name, const OverrideValue& v) {
  // An integer in the file stays an integer when the override is integral
  // (sweeps written as ranges produce doubles: 96.0 cells in series).
  const toml::node* old = t.get(name);
  if (const double* d = std::get_if<double>(&v);
      d != nullptr && old != nullptr && old->is_integer() && *d == static_cast<double>(static_cast<long long>(*d))) {
    t.insert_or_assign(name, static_cast<long long>(*d));
    return;
  }
  std::visit([&](const auto& x) { t.insert_or_assign(name, x); }, v);
}

}  // namespace

void apply_overrides(toml::table& root, const std::vector<Override>& overrides, const std::string& where,
                     Problems& problems) {
  for (const Override& o : overrides) {
    const std::vector<std::string> parts = split_key(o.key);
    bool ok = true;
    for (const auto& p : parts) ok = ok && !p.empty();
    if (!ok) {
      problems.add(where, o.key + " = " + render_override(o.value) + ": not a dotted config key");
      continue;
    }
    toml::table* t = &root;
    std::string path;
    for (std::size_t i = 0; i + 1 < parts.size() && t != nullptr; ++i) {
      path += (i ? "." : "") + parts[i];
      toml::node* n = t->get(parts[i]);
      if (n == nullptr) {
        t->insert(parts[i], toml::table{});
        n = t->get(parts[i]);
      }
      if (!n->is_table()) {
        problems.add(where, o.key + " = " + render_override(o.value) + ": " + path + " is a value in the config, not a table");
        t = nullptr;
        break;
      }
      t = n->as_table();
    }
    if (t != nullptr) set_value(*t, parts.back(), o.value);
  }
}

}  // namespace cf::config
