#include "components/component_file.hpp"

#include <cmath>

#include "core/config.hpp"

namespace cf {

ComponentFile::ComponentFile(std::filesystem::path file)
    : file_(std::move(file)), root_(config::parse_file(file_)) {}

const toml::node* ComponentFile::find(const std::string& key) const {
  return root_.at_path(key).node();
}

std::string ComponentFile::where(const std::string& key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return location(file_);
  return location(file_, static_cast<long>(n->source().begin.line),
                  static_cast<long>(n->source().begin.column));
}

std::optional<double> ComponentFile::real(const std::string& key, bool required) {
  const toml::node* n = find(key);
  if (n == nullptr) {
    if (required) problems_.add(location(file_), key + ": missing required key");
    return std::nullopt;
  }
  double v;
  if (auto* i = n->as_integer()) v = static_cast<double>(i->get());
  else if (auto* d = n->as_floating_point()) v = d->get();
  else {
    problems_.add(where(key), key + " = " + config::render(*n) + ": must be a number");
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    problems_.add(where(key), key + " = " + config::render(*n) + ": must be finite");
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> ComponentFile::text(const std::string& key, bool required) {
  const toml::node* n = find(key);
  if (n == nullptr) {
    if (required) problems_.add(location(file_), key + ": missing required key");
    return std::nullopt;
  }
  if (!n->is_string()) {
    problems_.add(where(key), key + " = " + config::render(*n) + ": must be a string");
    return std::nullopt;
  }
  return n->as_string()->get();
}

static bool read_row(const toml::array& a, const std::string& key, const std::filesystem::path& file,
                     std::vector<double>& out, Problems& problems) {
  bool ok = true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const toml::node& e = *a.get(i);
    const auto& b = e.source().begin;
    std::string w = location(file, static_cast<long>(b.line), static_cast<long>(b.column));
    double v;
    if (auto* iv = e.as_integer()) v = static_cast<double>(iv->get());
    else if (auto* dv = e.as_floating_point()) v = dv->get();
    else {
      problems.add(w, key + "[" + std::to_string(i) + "] = " + config::render(e) + ": must be a number");
      ok = false;
      continue;
    }
    if (!std::isfinite(v)) {
      problems.add(w, key + "[" + std::to_string(i) + "] = " + config::render(e) + ": must be finite");
      ok = false;
      continue;
    }
    out.push_back(v);
  }
  return ok;
}

std::optional<std::vector<double>> ComponentFile::reals(const std::string& key, bool required) {
  const toml::node* n = find(key);
  if (n == nullptr) {
    if (required) problems_.add(location(file_), key + ": missing required key");
    return std::nullopt;
  }
  const toml::array* a = n->as_array();
  if (a == nullptr || a->empty()) {
    problems_.add(where(key), key + " = " + config::render(*n) + ": must be a non-empty array of numbers");
    return std::nullopt;
  }
  std::vector<double> out;
  if (!read_row(*a, key, file_, out, problems_)) return std::nullopt;
  return out;
}

std::optional<std::vector<double>> ComponentFile::matrix(const std::string& key, std::size_t rows,
                                                         std::size_t cols, bool required) {
  const toml::node* n = find(key);
  if (n == nullptr) {
    if (required) problems_.add(location(file_), key + ": missing required key");
    return std::nullopt;
  }
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() != rows) {
    problems_.add(where(key), key + ": must be an array of " + std::to_string(rows) +
                                  " rows (one per speed/temperature breakpoint), has " +
                                  (a ? std::to_string(a->size()) : std::string("no array")));
    return std::nullopt;
  }
  std::vector<double> out;
  out.reserve(rows * cols);
  bool ok = true;
  for (std::size_t r = 0; r < rows; ++r) {
    const toml::node& rn = *a->get(r);
    const toml::array* ra = rn.as_array();
    const auto& b = rn.source().begin;
    std::string w = location(file_, static_cast<long>(b.line), static_cast<long>(b.column));
    std::string rk = key + "[" + std::to_string(r) + "]";
    if (ra == nullptr || ra->size() != cols) {
      problems_.add(w, rk + ": must have " + std::to_string(cols) + " values (one per axis breakpoint), has " +
                           (ra ? std::to_string(ra->size()) : std::string("no array")));
      ok = false;
      continue;
    }
    ok = read_row(*ra, rk, file_, out, problems_) && ok;
  }
  if (!ok) return std::nullopt;
  return out;
}

}  // namespace cf
