#include "core/config.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/paths.hpp"

namespace cf::config {
namespace fs = std::filesystem;

std::string Context::where(const toml::source_region& src) const {
  return location(file, static_cast<long>(src.begin.line), static_cast<long>(src.begin.column));
}

static std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

std::string render(const toml::node& node) {
  if (auto* s = node.as_string()) return "\"" + s->get() + "\"";
  if (auto* i = node.as_integer()) return std::to_string(i->get());
  if (auto* d = node.as_floating_point()) return format_double(d->get());
  if (auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (node.is_table()) return "{...}";
  if (auto* a = node.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size() && i < 4; ++i) s += (i ? ", " : "") + render(*a->get(i));
    if (a->size() > 4) s += ", ...";
    return s + "]";
  }
  if (node.is_date() || node.is_time() || node.is_date_time()) return "(a date/time)";
  return "(value)";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string check_bounds(double v, const std::optional<double>& min, bool min_excl,
                         const std::optional<double>& max, bool max_excl) {
  if (min && (min_excl ? !(v > *min) : !(v >= *min)))
    return std::string("must be ") + (min_excl ? "> " : ">= ") + format_double(*min);
  if (max && (max_excl ? !(v < *max) : !(v <= *max)))
    return std::string("must be ") + (max_excl ? "< " : "<= ") + format_double(*max);
  return "";
}

toml::table parse_file(const fs::path& file) {
  check_input_file(file, "a config file");
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw UserError(location(file, static_cast<long>(b.line), static_cast<long>(b.column)),
                    "TOML syntax error: " + std::string(e.description()));
  }
}

namespace detail {

std::string join_key(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

void report_unknown_keys(const toml::table& t, const std::string& prefix,
                         const std::vector<std::string>& valid, Context& ctx) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (std::find(valid.begin(), valid.end(), key) != valid.end()) continue;
    std::string best;
    std::size_t best_d = std::string::npos;
    for (const auto& cand : valid) {
      std::size_t d = edit_distance(key, cand);
      if (d < best_d) {
        best_d = d;
        best = cand;
      }
    }
    std::string msg = join_key(prefix, key) + ": unknown key";
    // Suggest only plausible neighbours (a third of the length, at least 2 edits).
    if (!best.empty() && best_d <= std::max<std::size_t>(2, key.size() / 3))
      msg += "; did you mean " + join_key(prefix, best) + "?";
    else if (!valid.empty()) {
      msg += "; valid keys here:";
      for (const auto& cand : valid) msg += " " + cand;
    }
    ctx.error(k.source(), msg);
  }
}

void missing(const std::string& dotted, const std::string& doc, const toml::source_region& table_src,
             Context& ctx) {
  std::string msg = dotted + ": missing required key";
  if (!doc.empty()) msg += " (" + doc + ")";
  ctx.error(table_src, msg);
}

std::optional<double> read_real(const toml::node& n, const std::string& dotted, Context& ctx) {
  double v;
  if (auto* i = n.as_integer()) v = static_cast<double>(i->get());
  else if (auto* d = n.as_floating_point()) v = d->get();
  else {
    ctx.error(n.source(), dotted + " = " + render(n) + ": must be a number");
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    ctx.error(n.source(), dotted + " = " + render(n) + ": must be finite");
    return std::nullopt;
  }
  return v;
}

std::optional<double> read_bounded_real(const toml::node& n, const std::string& dotted, const Real& spec,
                                        Context& ctx) {
  auto v = read_real(n, dotted, ctx);
  if (!v) return std::nullopt;
  const std::string rule = check_bounds(*v, spec.min, spec.min_exclusive, spec.max, spec.max_exclusive);
  if (!rule.empty()) {
    ctx.error(n.source(), dotted + " = " + render(n) + ": " + rule);
    return std::nullopt;
  }
  return *v * spec.scale;
}

std::optional<long long> read_integer(const toml::node& n, const std::string& dotted, Context& ctx) {
  if (auto* i = n.as_integer()) return i->get();
  ctx.error(n.source(), dotted + " = " + render(n) + ": must be an integer");
  return std::nullopt;
}

static std::optional<fs::path> resolve(const std::string& value, const std::string& dotted,
                                       bool must_exist, const toml::source_region& src,
                                       const std::string& shown, Context& ctx) {
  if (value.empty()) {
    ctx.error(src, dotted + " = \"\": must name a file");
    return std::nullopt;
  }
  fs::path p(value);
  fs::path resolved = p.is_absolute() ? p : ctx.dir / p;
  std::error_code ec;
  if (must_exist && !fs::is_regular_file(resolved, ec)) {
    ctx.error(src, dotted + " = " + shown + ": file not found (relative paths resolve against the config's folder " +
                       ctx.dir.generic_string() + ")");
    return std::nullopt;
  }
  return resolved.lexically_normal();
}

std::optional<fs::path> read_path(const toml::node& n, const std::string& dotted, bool must_exist,
                                  Context& ctx) {
  if (!n.is_string()) {
    ctx.error(n.source(), dotted + " = " + render(n) + ": must be a string (a file path)");
    return std::nullopt;
  }
  return resolve(n.as_string()->get(), dotted, must_exist, n.source(), render(n), ctx);
}

std::optional<fs::path> resolve_default_path(const std::string& value, const std::string& dotted,
                                             bool must_exist, const toml::source_region& table_src,
                                             Context& ctx) {
  return resolve(value, dotted, must_exist, table_src, "\"" + value + "\" (default)", ctx);
}

}  // namespace detail
}  // namespace cf::config
