// Strict configuration reader over toml++.
//
// Each parameter struct declares its fields ONCE, in a Schema: key (with the
// unit last, "mass_kg", "speed_max_rpm"), the struct member, the conversion
// to SI, the default (absent = required), the bounds and a one-line doc.
// The same declaration drives reading, validation, defaults and the error
// messages, so a field cannot be read one way and checked another.
//
// Reading is strict and reports everything in one run:
//   - unknown keys (with the nearest valid key suggested),
//   - missing required keys and tables, wrong types,
//   - NaN / inf, values outside their bounds,
//   - paths that do not exist (relative paths resolve against the folder of
//     the config file),
// each as "file:line:col: section.key = value: rule".
#pragma once

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace cf::config {

// Unit conversions used by declarations: value_SI = value_in_file * scale.
inline constexpr double kRpmToRadPerS = 0.10471975511965977;  // 2*pi/60
inline constexpr double kKmhToMps = 1.0 / 3.6;
inline constexpr double kPctToFraction = 0.01;
inline constexpr double kKwToW = 1000.0;

// Everything a read needs to know and collect.
struct Context {
  std::filesystem::path file;  // the config file, as the user named it (for messages)
  std::filesystem::path dir;   // its folder: relative paths resolve against it
  Problems problems;
  // Every file the config names (resolved), with the key that named it; they
  // are hashed into the provenance of what the config produces.
  std::vector<std::pair<std::string, std::filesystem::path>> named_files;

  // "file:line:col" of a node (or of the file when the node has no source).
  std::string where(const toml::source_region& src) const;
  void error(const toml::source_region& src, std::string message) {
    problems.add(where(src), std::move(message));
  }
};

// Bounds for a real value, in the file's units (as the user writes them).
struct Real {
  double scale = 1.0;                  // file units -> SI
  std::optional<double> default_value;  // in file units; absent -> required
  std::optional<double> min;            // inclusive unless min_exclusive
  std::optional<double> max;
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::string doc;
};

struct Integer {
  std::optional<long long> default_value;
  std::optional<long long> min;
  std::optional<long long> max;
  std::string doc;
};

struct Bool {
  std::optional<bool> default_value;
  std::string doc;
};

struct Text {
  std::optional<std::string> default_value;
  std::vector<std::string> choices;  // empty: any non-empty string
  std::string doc;
};

struct Path {
  std::optional<std::string> default_value;  // relative to the config's folder
  bool must_exist = true;
  std::string doc;
};

struct Reals {
  double scale = 1.0;
  std::optional<std::vector<double>> default_value;  // in file units
  std::size_t min_size = 1;
  std::optional<double> min;  // element bounds, inclusive
  std::optional<double> max;
  bool strictly_increasing = false;
  std::string doc;
};

// Renders a toml value for messages: 1400, -96, "abc", nan, [1, 2].
std::string render(const toml::node& node);
// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b);
// Checks a real against bounds; returns the rule it breaks ("must be > 0") or "".
std::string check_bounds(double v, const std::optional<double>& min, bool min_excl,
                         const std::optional<double>& max, bool max_excl);

template <class S>
class Schema {
 public:
  // Reads one field: `node` is null when the key is absent; `dotted` is the
  // full key ("battery.cells_series") for messages; `table_src` is where the
  // enclosing table starts (for "missing key" messages).
  using Reader = std::function<void(const toml::node* node, const std::string& dotted,
                                    const toml::source_region& table_src, S& out, Context& ctx)>;
  struct Field {
    std::string key;
    std::string doc;
    Reader read;
  };

  Schema& real(std::string key, double S::*member, Real spec);
  // A real that may be absent (then nullopt: the code derives it, e.g. from a
  // component); `spec.default_value` must be empty.
  Schema& optional_real(std::string key, std::optional<double> S::*member, Real spec);
  Schema& integer(std::string key, int S::*member, Integer spec);
  Schema& boolean(std::string key, bool S::*member, Bool spec);
  Schema& text(std::string key, std::string S::*member, Text spec);
  Schema& path(std::string key, std::filesystem::path S::*member, Path spec);
  Schema& reals(std::string key, std::vector<double> S::*member, Reals spec);
  // A sub-table read with its own schema. Optional tables take all defaults
  // when absent (every field of `sub` must then have a default).
  template <class T>
  Schema& table(std::string key, T S::*member, const Schema<T>& sub, bool required = true);
  // Top-level keys that another reader owns (accepted, not read here).
  Schema& ignore(std::string key) {
    ignored_.push_back(std::move(key));
    return *this;
  }

  const std::vector<Field>& fields() const { return fields_; }

  // Reads table `t` (null = absent table) into `out`, collecting problems.
  void read(const toml::table* t, const std::string& prefix, const toml::source_region& src, S& out,
            Context& ctx) const;

 private:
  std::vector<Field> fields_;
  std::vector<std::string> ignored_;
};

// Parses a TOML file; a syntax error becomes a UserError at file:line:col.
toml::table parse_file(const std::filesystem::path& file);

// Parses `file` and reads it with `schema`; throws UserError with every
// problem. `ctx_out` (optional) receives the context (named files).
template <class S>
S load(const std::filesystem::path& file, const Schema<S>& schema, Context* ctx_out = nullptr);

// Reads an already parsed (and possibly overridden) `root` of `file` with
// `schema`; relative paths resolve against file's folder.
template <class S>
S load_table(const toml::table& root, const std::filesystem::path& file, const Schema<S>& schema,
             Context* ctx_out = nullptr);

// ---------------------------------------------------------------------------
// Implementation (templates)

namespace detail {
std::string join_key(const std::string& prefix, const std::string& key);
void report_unknown_keys(const toml::table& t, const std::string& prefix,
                         const std::vector<std::string>& valid, Context& ctx);
void missing(const std::string& dotted, const std::string& doc, const toml::source_region& table_src,
             Context& ctx);
std::optional<double> read_real(const toml::node& n, const std::string& dotted, Context& ctx);
// read_real + the spec's bounds; returns the value converted to SI.
std::optional<double> read_bounded_real(const toml::node& n, const std::string& dotted, const Real& spec,
                                        Context& ctx);
std::optional<long long> read_integer(const toml::node& n, const std::string& dotted, Context& ctx);
std::optional<std::filesystem::path> read_path(const toml::node& n, const std::string& dotted,
                                               bool must_exist, Context& ctx);
std::optional<std::filesystem::path> resolve_default_path(const std::string& value,
                                                          const std::string& dotted,
                                                          bool must_exist,
                                                          const toml::source_region& table_src,
                                                          Context& ctx);
}  // namespace detail

template <class S>
Schema<S>& Schema<S>::real(std::string key, double S::*member, Real spec) {
  std::string doc = spec.doc;
  fields_.push_back({key, doc, [member, spec](const toml::node* n, const std::string& dotted,
                                              const toml::source_region& tsrc, S& out, Context& ctx) {
                       if (n == nullptr) {
                         if (spec.default_value) out.*member = *spec.default_value * spec.scale;
                         else detail::missing(dotted, spec.doc, tsrc, ctx);
                         return;
                       }
                       if (auto v = detail::read_bounded_real(*n, dotted, spec, ctx)) out.*member = *v;
                     }});
  return *this;
}

template <class S>
Schema<S>& Schema<S>::optional_real(std::string key, std::optional<double> S::*member, Real spec) {
  fields_.push_back({key, spec.doc, [member, spec](const toml::node* n, const std::string& dotted,
                                                   const toml::source_region&, S& out, Context& ctx) {
                       out.*member = std::nullopt;
                       if (n == nullptr) return;
                       if (auto v = detail::read_bounded_real(*n, dotted, spec, ctx)) out.*member = *v;
                     }});
  return *this;
}

template <class S>
Schema<S>& Schema<S>::integer(std::string key, int S::*member, Integer spec) {
  fields_.push_back({key, spec.doc, [member, spec](const toml::node* n, const std::string& dotted,
                                                   const toml::source_region& tsrc, S& out,
                                                   Context& ctx) {
                       if (n == nullptr) {
                         if (spec.default_value) out.*member = static_cast<int>(*spec.default_value);
                         else detail::missing(dotted, spec.doc, tsrc, ctx);
                         return;
                       }
                       auto v = detail::read_integer(*n, dotted, ctx);
                       if (!v) return;
                       if (spec.min && *v < *spec.min) {
                         ctx.error(n->source(), dotted + " = " + render(*n) + ": must be >= " +
                                                    std::to_string(*spec.min));
                         return;
                       }
                       if (spec.max && *v > *spec.max) {
                         ctx.error(n->source(), dotted + " = " + render(*n) + ": must be <= " +
                                                    std::to_string(*spec.max));
                         return;
                       }
                       out.*member = static_cast<int>(*v);
                     }});
  return *this;
}

template <class S>
Schema<S>& Schema<S>::boolean(std::string key, bool S::*member, Bool spec) {
  fields_.push_back({key, spec.doc, [member, spec](const toml::node* n, const std::string& dotted,
                                                   const toml::source_region& tsrc, S& out,
                                                   Context& ctx) {
                       if (n == nullptr) {
                         if (spec.default_value) out.*member = *spec.default_value;
                         else detail::missing(dotted, spec.doc, tsrc, ctx);
                         return;
                       }
                       if (!n->is_boolean()) {
                         ctx.error(n->source(), dotted + " = " + render(*n) + ": must be true or false");
                         return;
                       }
                       out.*member = n->as_boolean()->get();
                     }});
  return *this;
}

template <class S>
Schema<S>& Schema<S>::text(std::string key, std::string S::*member, Text spec) {
  fields_.push_back({key, spec.doc, [member, spec](const toml::node* n, const std::string& dotted,
                                                   const toml::source_region& tsrc, S& out,
                                                   Context& ctx) {
                       if (n == nullptr) {
                         if (spec.default_value) out.*member = *spec.default_value;
                         else detail::missing(dotted, spec.doc, tsrc, ctx);
                         return;
                       }
                       if (!n->is_string()) {
                         ctx.error(n->source(), dotted + " = " + render(*n) + ": must be a string");
                         return;
                       }
                       std::string v = n->as_string()->get();
                       if (!spec.choices.empty()) {
                         bool ok = false;
                         std::string list;
                         for (const auto& c : spec.choices) {
                           ok = ok || c == v;
                           list += (list.empty() ? "" : ", ") + c;
                         }
                         if (!ok) {
                           ctx.error(n->source(), dotted + " = " + render(*n) + ": must be one of " + list);
                           return;
                         }
                       } else if (v.empty()) {
                         ctx.error(n->source(), dotted + " = \"\": must not be empty");
                         return;
                       }
                       out.*member = v;
                     }});
  return *this;
}

template <class S>
Schema<S>& Schema<S>::path(std::string key, std::filesystem::path S::*member, Path spec) {
  fields_.push_back({key, spec.doc, [member, spec](const toml::node* n, const std::string& dotted,
                                                   const toml::source_region& tsrc, S& out,
                                                   Context& ctx) {
                       std::optional<std::filesystem::path> p;
                       if (n == nullptr) {
                         if (spec.default_value)
                           p = detail::resolve_default_path(*spec.default_value, dotted,
                                                            spec.must_exist, tsrc, ctx);
                         else detail::missing(dotted, spec.doc, tsrc, ctx);
                       } else {
                         p = detail::read_path(*n, dotted, spec.must_exist, ctx);
                       }
                       if (p) {
                         out.*member = *p;
                         ctx.named_files.emplace_back(dotted, *p);
                       }
                     }});
  return *this;
}

template <class S>
Schema<S>& Schema<S>::reals(std::string key, std::vector<double> S::*member, Reals spec) {
  fields_.push_back({key, spec.doc, [member, spec](const toml::node* n, const std::string& dotted,
                                                   const toml::source_region& tsrc, S& out,
                                                   Context& ctx) {
                       if (n == nullptr) {
                         if (spec.default_value) {
                           out.*member = *spec.default_value;
                           for (double& x : out.*member) x *= spec.scale;
                         } else {
                           detail::missing(dotted, spec.doc, tsrc, ctx);
                         }
                         return;
                       }
                       const toml::array* arr = n->as_array();
                       if (arr == nullptr) {
                         ctx.error(n->source(), dotted + " = " + render(*n) + ": must be an array of numbers");
                         return;
                       }
                       if (arr->size() < spec.min_size) {
                         ctx.error(n->source(), dotted + ": has " + std::to_string(arr->size()) +
                                                    " values, needs at least " + std::to_string(spec.min_size));
                         return;
                       }
                       std::vector<double> vals;
                       bool ok = true;
                       for (std::size_t i = 0; i < arr->size(); ++i) {
                         const toml::node& e = *arr->get(i);
                         std::string ek = dotted + "[" + std::to_string(i) + "]";
                         auto v = detail::read_real(e, ek, ctx);
                         if (!v) { ok = false; continue; }
                         std::string rule = check_bounds(*v, spec.min, false, spec.max, false);
                         if (!rule.empty()) {
                           ctx.error(e.source(), ek + " = " + render(e) + ": " + rule);
                           ok = false;
                           continue;
                         }
                         if (spec.strictly_increasing && !vals.empty() && !(*v > vals.back())) {
                           ctx.error(e.source(), ek + " = " + render(e) + ": must be greater than the previous value (strictly increasing)");
                           ok = false;
                         }
                         vals.push_back(*v);
                       }
                       if (!ok) return;
                       for (double& x : vals) x *= spec.scale;
                       out.*member = std::move(vals);
                     }});
  return *this;
}

template <class S>
template <class T>
Schema<S>& Schema<S>::table(std::string key, T S::*member, const Schema<T>& sub, bool required) {
  // The sub-schema is copied so that the declaration can be a temporary.
  auto sub_copy = std::make_shared<Schema<T>>(sub);
  fields_.push_back({key, "table", [member, sub_copy, required](
                                       const toml::node* n, const std::string& dotted,
                                       const toml::source_region& tsrc, S& out, Context& ctx) {
                       if (n == nullptr) {
                         if (required) {
                           ctx.error(tsrc, "[" + dotted + "]: missing required table");
                           return;
                         }
                         sub_copy->read(nullptr, dotted, tsrc, out.*member, ctx);
                         return;
                       }
                       const toml::table* t = n->as_table();
                       if (t == nullptr) {
                         ctx.error(n->source(), dotted + " = " + render(*n) + ": must be a table ([" + dotted + "])");
                         return;
                       }
                       sub_copy->read(t, dotted, t->source(), out.*member, ctx);
                     }});
  return *this;
}

template <class S>
void Schema<S>::read(const toml::table* t, const std::string& prefix, const toml::source_region& src,
                     S& out, Context& ctx) const {
  if (t != nullptr) {
    std::vector<std::string> valid;
    for (const auto& f : fields_) valid.push_back(f.key);
    for (const auto& k : ignored_) valid.push_back(k);
    detail::report_unknown_keys(*t, prefix, valid, ctx);
  }
  for (const auto& f : fields_) {
    const toml::node* n = t != nullptr ? t->get(f.key) : nullptr;
    f.read(n, detail::join_key(prefix, f.key), src, out, ctx);
  }
}

template <class S>
S load(const std::filesystem::path& file, const Schema<S>& schema, Context* ctx_out) {
  return load_table(parse_file(file), file, schema, ctx_out);
}

template <class S>
S load_table(const toml::table& root, const std::filesystem::path& file, const Schema<S>& schema, Context* ctx_out) {
  Context ctx;
  ctx.file = file;
  ctx.dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  S out{};
  schema.read(&root, "", root.source(), out, ctx);
  ctx.problems.throw_if_any();
  if (ctx_out != nullptr) *ctx_out = std::move(ctx);
  return out;
}

}  // namespace cf::config
