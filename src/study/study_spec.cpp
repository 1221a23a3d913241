#include "study/study_spec.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/config.hpp"
#include "core/format.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {
std::vector<StudyCase> expand_parameters(const StudySpec& spec);  // product or zip, without [set]
}  // namespace

namespace {

const config::Schema<EvCaseOptions>& ev_study_schema() {
  static const config::Schema<EvCaseOptions> s = [] {
    config::Schema<EvCaseOptions> d;
    d.text("regen_method", &EvCaseOptions::regen_method,
           {.default_value = "grid", .choices = {"grid", "refined", "smooth"}, .doc = "regen table method per case"})
        .ignore("cycles")
        .ignore("braking");
    return d;
  }();
  return s;
}

const config::Schema<EmsCaseOptions>& ems_study_schema() {
  static const config::Schema<EmsCaseOptions> s = [] {
    config::Schema<EmsCaseOptions> d;
    d.text("tune_on", &EmsCaseOptions::tune_on,
           {.default_value = "run", .choices = {"run", "training"},
            .doc = "ems_tune: tune on the case's run, or on the config's [[tune.training]] runs"});
    return d;
  }();
  return s;
}

const config::Schema<StudySpec>& study_schema() {
  static const config::Schema<StudySpec> s = [] {
    config::Schema<StudySpec> d;
    d.text("kind", &StudySpec::kind, {.choices = {"study"}, .doc = "spec kind"})
        .text("description", &StudySpec::description, {.default_value = "", .doc = "free text"})
        .path("base", &StudySpec::base, {.doc = "base config, relative to the spec"})
        .text("pipeline", &StudySpec::pipeline,
              {.choices = {"ev", "ems_compare", "ems_tune"}, .doc = "what each case runs"})
        .text("combine", &StudySpec::combine, {.default_value = "product", .choices = {"product", "zip"}, .doc = "how parameters combine"})
        .boolean("keep_tables", &StudySpec::keep_tables, {.default_value = false, .doc = "store each case's tables"})
        .table("ev", &StudySpec::ev, ev_study_schema(), /*required=*/false)
        .table("ems", &StudySpec::ems, ems_study_schema(), /*required=*/false)
        .ignore("set")
        .ignore("parameter");
    return d;
  }();
  return s;
}

// A list of non-empty strings (`key` inside table t), each from `choices` when given.
void read_strings(const toml::table* t, const std::string& dotted, const std::vector<std::string>& choices,
                  std::vector<std::string>& out, config::Context& ctx) {
  const toml::node* n = t != nullptr ? t->get(dotted.substr(dotted.rfind('.') + 1)) : nullptr;
  if (n == nullptr) return;  // keep the default
  const toml::array* a = n->as_array();
  if (a == nullptr || a->empty()) {
    ctx.error(n->source(), dotted + " = " + config::render(*n) + ": must be a non-empty array of strings");
    return;
  }
  std::vector<std::string> v;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string ek = dotted + "[" + std::to_string(i) + "]";
    if (!e.is_string() || e.as_string()->get().empty()) {
      ctx.error(e.source(), ek + " = " + config::render(e) + ": must be a non-empty string");
      continue;
    }
    const std::string s = e.as_string()->get();
    if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      ctx.error(e.source(), ek + " = " + config::render(e) + ": must be one of " + list);
      continue;
    }
    for (const auto& prev : v)
      if (prev == s) ctx.error(e.source(), ek + " = " + config::render(e) + ": listed twice");
    v.push_back(s);
  }
  out = std::move(v);
}

// A finite number (integer or float), through the config reader's own check.
std::optional<double> number(const toml::node* n, const std::string& dotted, config::Context& ctx) {
  if (n == nullptr) return std::nullopt;
  return config::detail::read_real(*n, dotted, ctx);
}

// [set]: scalars under dotted keys (nested tables flattened: [set.tune] starts = 1 is tune.starts).
void read_fixed(const toml::table& t, const std::string& prefix, std::vector<config::Override>& out, config::Context& ctx) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix + std::string(k.str());
    const std::string shown = "set." + key;
    if (const auto* sub = v.as_table()) read_fixed(*sub, key + ".", out, ctx);
    else if (const auto* i = v.as_integer()) out.push_back({key, static_cast<long long>(i->get())});
    else if (const auto* d = v.as_floating_point()) {
      if (!std::isfinite(d->get())) ctx.error(v.source(), shown + " = " + config::render(v) + ": must be finite");
      else out.push_back({key, d->get()});
    } else if (const auto* b = v.as_boolean()) out.push_back({key, b->get()});
    else if (const auto* s = v.as_string()) out.push_back({key, std::string(s->get())});
    else ctx.error(v.source(), shown + " = " + config::render(v) + ": must be a number, string or boolean");
  }
}

StudyParameter read_parameter(const toml::table& t, std::size_t k, config::Context& ctx) {
  StudyParameter p;
  const std::string pre = "parameter[" + std::to_string(k) + "]";
  p.where = ctx.where(t.source());
  for (const auto& [key, v] : t) {
    const std::string name(key.str());
    if (name != "key" && name != "values" && name != "from" && name != "to" && name != "step" && name != "count")
      ctx.error(v.source(), pre + "." + name + ": unknown key (expected key, values, or from/to with step or count)");
  }
  const toml::node* key = t.get("key");
  if (key == nullptr || !key->is_string() || key->as_string()->get().empty()) {
    ctx.error(key ? key->source() : t.source(), pre + ".key: missing or not a non-empty string (a dotted config key)");
  } else {
    p.key = key->as_string()->get();
  }
  const toml::node* values = t.get("values");
  const bool ranged = t.get("from") || t.get("to") || t.get("step") || t.get("count");
  if (values != nullptr && ranged) {
    ctx.error(values->source(), pre + ": give either values or from/to/step|count, not both");
    return p;
  }
  if (values != nullptr) {
    const toml::array* a = values->as_array();
    if (a == nullptr || a->empty()) {
      ctx.error(values->source(), pre + ".values = " + config::render(*values) + ": must be a non-empty array");
      return p;
    }
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const std::string ek = pre + ".values[" + std::to_string(i) + "]";
      if (auto* x = e.as_integer()) p.values.emplace_back(static_cast<long long>(x->get()));
      else if (auto* d = e.as_floating_point()) {
        if (!std::isfinite(d->get())) ctx.error(e.source(), ek + " = " + config::render(e) + ": must be finite");
        else p.values.emplace_back(d->get());
      } else if (auto* b = e.as_boolean()) p.values.emplace_back(b->get());
      else if (auto* s = e.as_string()) p.values.emplace_back(std::string(s->get()));
      else ctx.error(e.source(), ek + " = " + config::render(e) + ": must be a number, string or boolean");
    }
    for (std::size_t i = 0; i < p.values.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (p.values[i] == p.values[j])
          ctx.error(a->get(i)->source(), pre + ".values[" + std::to_string(i) + "] = " +
                                             config::render_override(p.values[i]) + ": listed twice");
    return p;
  }
  if (!ranged) {
    ctx.error(t.source(), pre + ": needs values = [...] or from/to with step or count");
    return p;
  }
  const auto from = number(t.get("from"), pre + ".from", ctx);
  const auto to = number(t.get("to"), pre + ".to", ctx);
  const auto step = number(t.get("step"), pre + ".step", ctx);
  const toml::node* count_n = t.get("count");
  if (!t.get("from") || !t.get("to")) {
    ctx.error(t.source(), pre + ": a range needs both from and to");
    return p;
  }
  if ((t.get("step") != nullptr) == (count_n != nullptr)) {
    ctx.error(t.source(), pre + ": a range needs exactly one of step and count");
    return p;
  }
  if (!from || !to) return p;
  if (!(*to >= *from)) {
    ctx.error(t.get("to")->source(), pre + ".to = " + num(*to) + ": must be >= from = " + num(*from));
    return p;
  }
  if (count_n != nullptr) {
    const auto* c = count_n->as_integer();
    if (c == nullptr || c->get() < 1 || static_cast<std::size_t>(c->get()) > kMaxStudyCases) {
      ctx.error(count_n->source(), pre + ".count = " + config::render(*count_n) + ": must be an integer in 1 .. " +
                                       std::to_string(kMaxStudyCases));
      return p;
    }
    const auto n = static_cast<std::size_t>(c->get());
    if (n > 1 && !(*to > *from)) {
      ctx.error(count_n->source(), pre + ".count = " + std::to_string(n) + ": more than one level needs to > from");
      return p;
    }
    for (std::size_t i = 0; i < n; ++i)  // ends exact: from, ..., to
      p.values.emplace_back(n == 1 ? *from
                                   : (i + 1 == n ? *to : *from + (*to - *from) * static_cast<double>(i) / static_cast<double>(n - 1)));
    return p;
  }
  if (!step) return p;
  if (!(*step > 0)) {
    ctx.error(t.get("step")->source(), pre + ".step = " + num(*step) + ": must be > 0");
    return p;
  }
  const double n = std::floor((*to - *from) / *step + 1e-9) + 1;
  if (n > static_cast<double>(kMaxStudyCases)) {
    ctx.error(t.get("step")->source(), pre + ".step = " + num(*step) + ": gives " + num(n) + " levels, more than " +
                                           std::to_string(kMaxStudyCases));
    return p;
  }
  // MATLAB colon semantics as Axis::range: from + i*step, last snapped onto `to`.
  const auto count = static_cast<std::size_t>(n);
  for (std::size_t i = 0; i < count; ++i) {
    double v = *from + static_cast<double>(i) * *step;
    if (i + 1 == count && std::fabs(v - *to) <= 1e-9 * *step) v = *to;
    p.values.emplace_back(v);
  }
  return p;
}

}  // namespace

StudySpec load_study_spec(const fs::path& file) {
  const toml::table root = config::parse_file(file);
  config::Context ctx;
  ctx.file = file;
  ctx.dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  StudySpec s;
  study_schema().read(&root, "", root.source(), s, ctx);
  s.file = file;
  read_strings(root["ev"].as_table(), "ev.cycles", {}, s.ev.cycles, ctx);
  read_strings(root["ev"].as_table(), "ev.braking", {"active", "passive"}, s.ev.braking, ctx);
  if (const toml::node* set = root.get("set")) {
    if (const auto* t = set->as_table()) read_fixed(*t, "", s.fixed, ctx);
    else ctx.error(set->source(), "set = " + config::render(*set) + ": must be a table of config keys and values");
  }
  if (s.pipeline != "ev" && root.get("ev") != nullptr)
    ctx.error(root.get("ev")->source(), "ev: only for pipeline = \"ev\" (this spec's is \"" + s.pipeline + "\")");
  if (s.keep_tables && s.pipeline == "ems_compare")
    ctx.error(root.get("keep_tables")->source(), "keep_tables = true: pipeline ems_compare has no tables to keep");
  if (s.pipeline == "ev" && root.get("ems") != nullptr)
    ctx.error(root.get("ems")->source(), "ems: only for the ems_compare and ems_tune pipelines");
  const toml::node* params = root.get("parameter");
  const toml::array* arr = params != nullptr ? params->as_array() : nullptr;
  if (params == nullptr) {
    ctx.error(root.source(), "parameter: missing; add [[parameter]] tables with key and values");
  } else if (arr == nullptr || arr->empty()) {
    ctx.error(params->source(), "parameter: must be an array of tables ([[parameter]])");
  } else {
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const toml::table* t = arr->get(k)->as_table();
      if (t == nullptr) {
        ctx.error(arr->get(k)->source(), "parameter[" + std::to_string(k) + "]: must be a table");
        continue;
      }
      s.parameters.push_back(read_parameter(*t, k, ctx));
    }
  }
  for (const auto& p : s.parameters)
    for (const auto& f : s.fixed)
      if (!p.key.empty() && p.key == f.key)
        ctx.problems.add(p.where, "parameter key = \"" + p.key + "\": also fixed in [set]; give it in one place");
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (!s.parameters[i].key.empty() && s.parameters[i].key == s.parameters[j].key)
        ctx.problems.add(s.parameters[i].where, "parameter[" + std::to_string(i) + "].key = \"" + s.parameters[i].key +
                                                    "\": varied twice (also parameter[" + std::to_string(j) + "])");
  if (ctx.problems.empty() && !s.parameters.empty()) {
    double total = 1;
    for (const auto& p : s.parameters) {
      if (s.combine == "zip" && p.values.size() != s.parameters.front().values.size())
        ctx.problems.add(p.where, "parameter " + p.key + ": has " + std::to_string(p.values.size()) +
                                      " levels; combine = \"zip\" needs the same number as " + s.parameters.front().key +
                                      " (" + std::to_string(s.parameters.front().values.size()) + ")");
      total *= static_cast<double>(p.values.size());
    }
    if (s.combine == "product" && total > static_cast<double>(kMaxStudyCases))
      ctx.problems.add(location(file), "combine = \"product\": " + num(total) + " cases, more than " +
                                           std::to_string(kMaxStudyCases));
  }
  ctx.problems.throw_if_any();
  return s;
}

std::string StudyCase::label() const {
  std::string s = "case " + std::to_string(index) + " (";
  for (std::size_t i = 0; i < overrides.size(); ++i)
    s += (i ? ", " : "") + overrides[i].key + " = " + config::render_override(overrides[i].value);
  return s + ")";
}

std::vector<config::Override> StudyCase::all_overrides() const {
  std::vector<config::Override> all = fixed;
  all.insert(all.end(), overrides.begin(), overrides.end());
  return all;
}

std::vector<StudyCase> expand_cases(const StudySpec& spec) {
  std::vector<StudyCase> cases = expand_parameters(spec);
  for (auto& c : cases) c.fixed = spec.fixed;
  return cases;
}

namespace {
std::vector<StudyCase> expand_parameters(const StudySpec& spec) {
  std::vector<StudyCase> cases;
  if (spec.parameters.empty()) return cases;
  if (spec.combine == "zip") {
    for (std::size_t i = 0; i < spec.parameters.front().values.size(); ++i) {
      StudyCase c;
      c.index = i;
      for (const auto& p : spec.parameters) c.overrides.push_back({p.key, p.values.at(i)});
      cases.push_back(std::move(c));
    }
    return cases;
  }
  // Product: an odometer over the levels, last parameter fastest.
  std::vector<std::size_t> at(spec.parameters.size(), 0);
  for (std::size_t index = 0;; ++index) {
    StudyCase c;
    c.index = index;
    for (std::size_t k = 0; k < at.size(); ++k) c.overrides.push_back({spec.parameters[k].key, spec.parameters[k].values[at[k]]});
    cases.push_back(std::move(c));
    std::size_t k = at.size();
    while (k > 0) {
      --k;
      if (++at[k] < spec.parameters[k].values.size()) break;
      at[k] = 0;
      if (k == 0) return cases;
    }
  }
}

}  // namespace

}  // namespace cf
