// Lookup tables on strictly increasing axes: Lut1 y(x) linear, Lut2 z(x, y)
// bilinear. Both CLAMP outside the axes (the edge value is returned, never an
// extrapolation), the same rule as the C runtime in runtime/cf_lut.h, so the
// toolchain evaluates a table exactly the way the ECU will.
//
// Lookups are in the header so they inline into the solver loops. Uniform axes
// find the interval by arithmetic, others by binary search; both then use the
// same fraction formula on the stored breakpoints, so they give identical
// results. Default-constructed objects are empty placeholders: assign before
// looking anything up.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plant_interp.h"  // the search and the lerp (src/plant/), shared with calforge-rt

namespace cf {

class Axis {
 public:
  Axis() = default;
  // Throws cf::UserError (where = `what`) if empty, any breakpoint non-finite,
  // or not strictly increasing; every bad breakpoint is reported in one error.
  explicit Axis(std::vector<double> breakpoints, std::string what = "axis");
  // first, first + step, ..., count points; step > 0, count >= 1.
  static Axis uniform(double first, double step, std::size_t count, std::string what = "axis");
  // first:step:last inclusive (MATLAB colon): count = floor((last-first)/step + 1e-9) + 1,
  // breakpoint i = first + i*step. A last breakpoint within 1e-9 step of `last`
  // is set to `last` exactly, so 0:0.1:0.3 ends at 0.3, not 0.30000000000000004.
  static Axis range(double first, double last, double step, std::string what = "axis");

  // Largest axis uniform() and range() will build; a smaller step is a typo.
  static constexpr std::size_t kMaxGeneratedSize = 10'000'000;

  std::size_t size() const { return v_.size(); }
  double operator[](std::size_t i) const { return v_[i]; }
  double front() const { return v_.front(); }
  double back() const { return v_.back(); }
  const std::vector<double>& values() const { return v_; }
  // The axis as the C kernels read it (plant_interp.h), pointing into this.
  ::plant_axis view() const { return ::plant_axis{v_.data(), v_.size(), nullptr}; }
  const std::string& what() const { return what_; }

  // All steps equal to within 1e-12 of the span (true for 1 or 2 breakpoints).
  bool is_uniform() const { return uniform_; }
  // Whether locate_clamped() indexes by arithmetic (is_uniform(), unless disabled).
  bool uses_fast_path() const { return fast_; }
  // A copy that always binary-searches; for checking that both paths agree.
  Axis with_binary_search() const {
    Axis a = *this;
    a.fast_ = false;
    return a;
  }

  // {i, t}: interval [x_i, x_{i+1}] and the fraction of the way along it, in [0, 1].
  using Cell = plant_cell;
  // Below front (or NaN) -> {0, 0}; at or above back -> {n-2, 1}; size 1 -> {0, 0}.
  // Inside, x_i <= x < x_{i+1}, so a breakpoint x_k gives {k, 0}.
  Cell locate_clamped(double x) const {
    const double* v = v_.data();
    Cell c;
    if (plant_locate_edge(v, n_, x, &c)) return c;  // size 1 always ends here: front == back
    const std::size_t i = fast_ ? plant_guess_inside(v, n_, x, inv_step_) : plant_search_inside(v, n_, x);
    return {i, plant_fraction(v, i, x)};
  }
  // locate_clamped(x) bit for bit, searching from `hint` (the interval of a
  // previous query; any value is safe) and leaving x's interval there. A
  // simulator's queries move little between steps: the hinted interval
  // usually holds x, and the lookup costs two comparisons and no search.
  // The hit is small enough to inline at every call site; the miss is
  // out of line.
  Cell locate_near(double x, std::size_t& hint) const {
    const std::size_t i = hint;
    if (plant_interval_holds(v_.data(), n_, i, x)) [[likely]] return {i, plant_fraction(v_.data(), i, x)};
    return locate_moved(x, hint);
  }

 private:
  // locate_near's miss: the interval moved; search, and leave it in `hint`.
  [[gnu::noinline]] Cell locate_moved(double x, std::size_t& hint) const {
    const Cell c = locate_clamped(x);
    hint = c.i;
    return c;
  }
  std::vector<double> v_;
  std::string what_;
  double inv_step_ = 0.0;    // (n-1) / span on uniform axes
  std::size_t n_ = 0;        // v_.size(), kept for the hinted test that runs every step
  bool uniform_ = false;
  bool fast_ = false;
};

class Lut1 {  // y(x), linear, CLAMPED at the ends (never extrapolates)
 public:
  Lut1() = default;
  // Throws cf::UserError (where = `what`) if y.size() != x.size() or any y non-finite.
  Lut1(Axis x, std::vector<double> y, std::string what = "table");

  double clamped(double x) const { return value(x_.locate_clamped(x)); }
  // clamped(x) bit for bit, with an interval hint (Axis::locate_near).
  double clamped_near(double x, std::size_t& hint) const { return value(x_.locate_near(x, hint)); }
  // The linear value in cell c of axis().
  double value(const Axis::Cell& c) const {
    // Two-weight form: exact at t = 0 and t = 1, so the ends clamp to the stored values.
    return plant_curve_value(y_.data(), next_, c);
  }

  const Axis& axis() const { return x_; }
  const std::vector<double>& values() const { return y_; }
  // The curve as the C kernels read it (plant_interp.h), pointing into this.
  plant_curve view() const { return plant_curve{x_.view(), y_.data()}; }

 private:
  Axis x_;
  std::vector<double> y_;
  std::size_t next_ = 0;  // 1, or 0 on a single-breakpoint axis
};

class Lut2 {  // z(x, y), bilinear, CLAMPED at the edges; z[i*ny + j] = z(x_i, y_j)
 public:
  Lut2() = default;
  // Throws cf::UserError (where = `what`) if z.size() != nx*ny or any z non-finite.
  Lut2(Axis x, Axis y, std::vector<double> z, std::string what = "table");

  double clamped(double x, double y) const { return value(x_.locate_clamped(x), y_.locate_clamped(y)); }
  // The intervals of a previous lookup, one per axis (Axis::locate_near).
  struct Hint {
    std::size_t x = 0, y = 0;
  };
  // clamped(x, y) bit for bit, searching from the hinted intervals.
  double clamped_near(double x, double y, Hint& hint) const {
    return value(x_.locate_near(x, hint.x), y_.locate_near(y, hint.y));
  }
  // The bilinear value in cells cx (of x()) and cy (of y()).
  double value(const Axis::Cell& cx, const Axis::Cell& cy) const {
    return plant_map_value(z_.data(), ny_, next_x_, next_y_, cx, cy);
  }
  double at(std::size_t i, std::size_t j) const { return z_[i * ny_ + j]; }

  const Axis& x() const { return x_; }
  const Axis& y() const { return y_; }
  const std::vector<double>& values() const { return z_; }
  // The map as the C kernels read it (plant_interp.h), pointing into this.
  plant_map view() const { return plant_map{x_.view(), y_.view(), z_.data()}; }

 private:
  Axis x_, y_;
  std::vector<double> z_;
  std::size_t ny_ = 0;
  std::size_t next_x_ = 0;  // offset to the next x row: ny, or 0 if nx == 1
  std::size_t next_y_ = 0;  // offset to the next y column: 1, or 0 if ny == 1
};

}  // namespace cf
