#include "core/lut.hpp"

#include <charconv>
#include <cmath>
#include <utility>

#include "core/error.hpp"

namespace cf {
namespace {

// Shortest text that reads back to the same double: "2.5", "1e-07", "nan", "inf".
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Keeps the first kShown problems of one input and counts the rest, so a
// 10 000-point axis full of NaN gives a readable error.
class CappedProblems {
 public:
  static constexpr std::size_t kShown = 10;
  explicit CappedProblems(const std::string& where) : where_(where) {}
  void add(std::string message) {
    if (problems_.size() < kShown) problems_.add(where_, std::move(message));
    else ++hidden_;
  }
  void throw_if_any(const char* noun) {
    if (hidden_ > 0)
      problems_.add(where_, "... and " + std::to_string(hidden_) + " more " + noun);
    problems_.throw_if_any();
  }

 private:
  std::string where_;
  Problems problems_;
  std::size_t hidden_ = 0;
};

void check_values(const std::vector<double>& z, std::size_t ny, const std::string& what,
                  CappedProblems& problems) {
  for (std::size_t k = 0; k < z.size(); ++k) {
    if (std::isfinite(z[k])) continue;
    // Appended piece by piece: "[" + std::to_string(..) trips GCC 12's -Wrestrict false positive.
    std::string m = "value [";
    if (ny == 0) {
      m += std::to_string(k);
    } else {
      m += std::to_string(k / ny);
      m += "][";
      m += std::to_string(k % ny);
    }
    m += "] = ";
    m += num(z[k]);
    m += " is not finite: ";
    m += what;
    m += " values must be finite";
    problems.add(std::move(m));
  }
}

void check_generated(double first, double step, double count, const std::string& what) {
  Problems p;
  if (!std::isfinite(first)) p.add(what, "first breakpoint = " + num(first) + " is not finite");
  if (!std::isfinite(step) || !(step > 0.0))
    p.add(what, "step = " + num(step) + ": must be finite and > 0");
  if (p.empty() && !(count <= static_cast<double>(Axis::kMaxGeneratedSize)))
    p.add(what, "step = " + num(step) + " gives " + num(count) + " breakpoints: more than " +
                    std::to_string(Axis::kMaxGeneratedSize) + " is not a calibration axis");
  p.throw_if_any();
}

}  // namespace

Axis::Axis(std::vector<double> breakpoints, std::string what)
    : v_(std::move(breakpoints)), what_(std::move(what)) {
  if (v_.empty()) throw UserError(what_, "has no breakpoints: an axis needs at least one");
  CappedProblems problems(what_);
  for (std::size_t i = 0; i < v_.size(); ++i) {
    if (!std::isfinite(v_[i])) {
      problems.add("breakpoint [" + std::to_string(i) + "] = " + num(v_[i]) +
                   " is not finite: breakpoints must be finite");
    } else if (i > 0 && std::isfinite(v_[i - 1]) && !(v_[i] > v_[i - 1])) {
      problems.add("breakpoint [" + std::to_string(i) + "] = " + num(v_[i]) +
                   " is not greater than [" + std::to_string(i - 1) + "] = " + num(v_[i - 1]) +
                   ": breakpoints must be strictly increasing");
    }
  }
  problems.throw_if_any("bad breakpoints");

  const std::size_t n = v_.size();
  n_ = n;
  uniform_ = true;
  if (n >= 2) {
    const double span = v_.back() - v_.front();
    uniform_ = std::isfinite(span);
    const double step = span / static_cast<double>(n - 1);
    const double tol = 1e-12 * span;
    for (std::size_t i = 1; i < n && uniform_; ++i)
      uniform_ = std::fabs((v_[i] - v_[i - 1]) - step) <= tol;
    inv_step_ = static_cast<double>(n - 1) / span;
  }
  // A span overflowing to inf (e.g. -1e308 .. 1e308) is never uniform; a span
  // so small that 1/step overflows cannot be indexed by arithmetic.
  fast_ = uniform_ && n >= 2 && std::isfinite(inv_step_);
}

Axis Axis::uniform(double first, double step, std::size_t count, std::string what) {
  if (count == 0) throw UserError(what, "count = 0: an axis needs at least one breakpoint");
  check_generated(first, step, static_cast<double>(count), what);
  std::vector<double> v(count);
  for (std::size_t i = 0; i < count; ++i) v[i] = first + static_cast<double>(i) * step;
  return Axis(std::move(v), std::move(what));
}

Axis Axis::range(double first, double last, double step, std::string what) {
  if (!std::isfinite(last)) throw UserError(what, "last breakpoint = " + num(last) + " is not finite");
  check_generated(first, step, 1.0, what);
  if (last < first)
    throw UserError(what, "range " + num(first) + ":" + num(step) + ":" + num(last) +
                              ": last must be >= first");
  const double intervals = std::floor((last - first) / step + 1e-9);
  check_generated(first, step, intervals + 1.0, what);
  const auto count = static_cast<std::size_t>(intervals) + 1;
  std::vector<double> v(count);
  for (std::size_t i = 0; i < count; ++i) v[i] = first + static_cast<double>(i) * step;
  if (count >= 2 && std::fabs(v.back() - last) <= 1e-9 * step) v.back() = last;
  return Axis(std::move(v), std::move(what));
}

Lut1::Lut1(Axis x, std::vector<double> y, std::string what) : x_(std::move(x)), y_(std::move(y)) {
  if (x_.size() == 0) throw UserError(what, "the axis has no breakpoints");
  if (y_.size() != x_.size())
    throw UserError(what, std::to_string(y_.size()) + " values for " + std::to_string(x_.size()) +
                              " breakpoints of " + x_.what() + ": sizes must match");
  CappedProblems problems(what);
  check_values(y_, 0, what, problems);
  problems.throw_if_any("non-finite values");
  next_ = x_.size() >= 2 ? 1 : 0;
}

Lut2::Lut2(Axis x, Axis y, std::vector<double> z, std::string what)
    : x_(std::move(x)), y_(std::move(y)), z_(std::move(z)) {
  const std::size_t nx = x_.size(), ny = y_.size();
  if (nx == 0 || ny == 0) throw UserError(what, "an axis has no breakpoints");
  if (z_.size() != nx * ny)
    throw UserError(what, std::to_string(z_.size()) + " values for " + std::to_string(nx) + " x " +
                              std::to_string(ny) + " breakpoints of " + x_.what() + " x " +
                              y_.what() + ": need " + std::to_string(nx * ny) +
                              " (row-major, y fastest)");
  CappedProblems problems(what);
  check_values(z_, ny, what, problems);
  problems.throw_if_any("non-finite values");
  ny_ = ny;
  next_x_ = nx >= 2 ? ny : 0;
  next_y_ = ny >= 2 ? 1 : 0;
}

}  // namespace cf
