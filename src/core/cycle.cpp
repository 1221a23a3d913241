#include "core/cycle.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <new>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/paths.hpp"
#include "cycle_csv.h"
#include "plant_cycle.h"
#include "plant_road.h"

namespace cf {
namespace fs = std::filesystem;

namespace {

// As calforge-rt lists them (formats/cycle_csv.h).
constexpr std::size_t kMaxListedProblems = CF_CYCLE_CSV_LISTED_PROBLEMS;
// Guards resampled()/repeated() against requests that would exhaust memory
// (1e8 samples ≈ 2.4 GB of vectors); real uses stay far below.
constexpr double kMaxSamples = PLANT_CYCLE_MAX_SAMPLES;

std::string fmt(double v) {
  std::array<char, 32> buf{};
  auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

[[noreturn]] void throw_problems(const fs::path& file, const Problems& problems) {
  std::vector<Problem> list = problems.list();
  if (list.size() > kMaxListedProblems + 1) {
    const std::size_t more = list.size() - kMaxListedProblems;
    list.resize(kMaxListedProblems);
    list.push_back({location(file), "... and " + std::to_string(more) + " more problems"});
  }
  throw UserError(std::move(list));
}

void check_sample_count(double count, const std::string& what) {
  if (!(count <= kMaxSamples)) {
    throw UserError("", what + " gives " + fmt(count) + " samples: more than the limit of " +
                            fmt(kMaxSamples));
  }
}

}  // namespace

const std::vector<std::string>& known_cycle_names() {
  static const std::vector<std::string> names = {"ftp75", "udds",  "ece15", "ece_r40",
                                                 "nedc",  "hwfet", "us06",  "wltc3",
                                                 "wmtc",  "eudc",  "wltc3a"};
  return names;
}

Cycle load_cycle_csv(const fs::path& file, std::string name) {
  const std::string content = read_file(file);
  struct Sink {
    const fs::path& file;
    Problems problems;
    Cycle c;
  } sink{file, {}, {}};
  cf_cycle_csv_sink s;
  s.ctx = &sink;
  s.problem = [](void* ctx, long line, long column, const char* message) {
    Sink& k = *static_cast<Sink*>(ctx);
    k.problems.add(location(k.file, line, column), message);
  };
  s.sample = [](void* ctx, double t, double v, double g) {
    Cycle& c = static_cast<Sink*>(ctx)->c;
    c.time_s.push_back(t);
    c.speed_mps.push_back(v);
    c.grade_rad.push_back(g);
    return 0;
  };
  const long n = cf_cycle_csv_parse(content.data(), content.size(), &s);
  if (n < 0) throw std::bad_alloc();
  if (n > 0) throw_problems(file, sink.problems);
  sink.c.name = name.empty() ? file.stem().string() : std::move(name);
  return std::move(sink.c);
}

fs::path resolve_cycle(const std::string& name_or_path) {
  const auto& names = known_cycle_names();
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  if (name_or_path.empty()) {
    throw UserError("", "empty cycle name: give a file or one of " + known);
  }
  if (std::find(names.begin(), names.end(), name_or_path) != names.end()) {
    fs::path p = calib_dir() / "cycles" / (name_or_path + ".csv");
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      throw UserError(location(p), "the file of the shipped cycle \"" + name_or_path +
                                       "\" does not exist (check CALFORGE_CALIB_DIR)");
    }
    return p;
  }
  fs::path p(name_or_path);
  std::error_code ec;
  const auto st = fs::status(p, ec);
  if (ec.value() == ELOOP) {
    throw UserError(name_or_path, "symbolic link loop (too many levels of symbolic links)");
  }
  if (!fs::exists(st)) {
    throw UserError(name_or_path,
                    "no such cycle file, and not a known cycle name (known: " + known + ")");
  }
  if (fs::is_directory(st)) throw UserError(name_or_path, "is a folder, not a cycle CSV file");
  return p;
}

Cycle load_cycle(const std::string& name_or_path) {
  const auto& names = known_cycle_names();
  const bool is_name = std::find(names.begin(), names.end(), name_or_path) != names.end();
  return load_cycle_csv(resolve_cycle(name_or_path), is_name ? name_or_path : "");
}

void init_resampler(plant_resampler& r, const plant_cycle& view, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) {
    throw UserError("", "resample step dt_s = " + fmt(dt_s) + ": must be finite and > 0");
  }
  double count = 0;
  if (plant_resampler_init(&r, &view, 1, dt_s, &count) != 0)
    check_sample_count(count, "resample step dt_s = " + fmt(dt_s) + " over " +
                                  fmt(view.time_s[view.n - 1] - view.time_s[0]) + " s");
}

Cycle resampled(const Cycle& cycle, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) {
    throw UserError("", "resample step dt_s = " + fmt(dt_s) + ": must be finite and > 0");
  }
  const std::size_t n = cycle.size();
  if (n < 2) return cycle;
  // The one resampler of calforge and calforge-rt (plant_cycle.h).
  const plant_cycle pc{cycle.time_s.data(), cycle.speed_mps.data(), cycle.grade_rad.data(), n};
  plant_resampler r;
  init_resampler(r, pc, dt_s);
  Cycle out;
  out.name = cycle.name;
  out.time_s.resize(r.k_max + 1);
  out.speed_mps.resize(r.k_max + 1);
  out.grade_rad.resize(r.k_max + 1);
  for (std::size_t k = 0; k <= r.k_max; ++k)
    plant_resampler_at(&r, k, &out.time_s[k], &out.speed_mps[k], &out.grade_rad[k]);
  return out;
}

void check_step_count(const Cycle& cycle, double dt_s, bool dt_given, const std::string& cycle_where,
                      const std::string& dt_source) {
  if (cycle.size() < 2 || !(dt_s > 0)) return;  // the simulation's own checks report these
  const double span = cycle.time_s.back() - cycle.time_s.front();
  const double steps = std::floor(span / dt_s + 1e-9);
  if (steps <= kMaxSamples) return;
  const std::string what = std::to_string(cycle.size()) + " rows over " + fmt(span) + " s at dt = " + fmt(dt_s) +
                           " s (" + (dt_given ? std::string("--dt") : dt_source) + ") give " +
                           std::to_string(static_cast<long long>(steps)) + " steps: more than the limit of " +
                           fmt(kMaxSamples);
  if (dt_given) throw UserError("--dt", what + " (a larger --dt or a shorter cycle)");
  throw UserError(cycle_where, what + " (a shorter cycle, or a larger --dt)");
}

Cycle repeated(const Cycle& cycle, int n) {
  if (n < 1) throw UserError("", "repeat count = " + std::to_string(n) + ": must be >= 1");
  const std::size_t size = cycle.size();
  if (n == 1 || size < 2) return cycle;
  const double total = static_cast<double>(size) + static_cast<double>(n - 1) * static_cast<double>(size - 1);
  check_sample_count(total, "repeating " + std::to_string(size) + " samples " + std::to_string(n) + " times");
  const double duration = cycle.time_s.back() - cycle.time_s.front();

  Cycle out = cycle;
  out.name = cycle.name + " x" + std::to_string(n);
  const auto count = static_cast<std::size_t>(total);
  out.time_s.reserve(count);
  out.speed_mps.reserve(count);
  out.grade_rad.reserve(count);
  for (int copy = 1; copy < n; ++copy) {
    const double shift = static_cast<double>(copy) * duration;
    for (std::size_t i = 1; i < size; ++i) {
      out.time_s.push_back(cycle.time_s[i] + shift);
      out.speed_mps.push_back(cycle.speed_mps[i]);
      out.grade_rad.push_back(cycle.grade_rad[i]);
    }
  }
  return out;
}

Cycle with_grade(const Cycle& cycle, double grade_pct) {
  if (!std::isfinite(grade_pct)) {
    throw UserError("", "grade_pct = " + fmt(grade_pct) + ": must be finite");
  }
  Cycle out = cycle;
  out.grade_rad.assign(cycle.size(), plant_grade_rad(grade_pct));
  return out;
}

CycleStats cycle_stats(const Cycle& cycle) {
  CycleStats s;
  const auto& t = cycle.time_s;
  const auto& v = cycle.speed_mps;
  s.samples = t.size();
  if (t.empty()) return s;
  s.max_speed_mps = *std::max_element(v.begin(), v.end());
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double dt = t[i + 1] - t[i];
    s.distance_m += 0.5 * (v[i] + v[i + 1]) * dt;
    if (v[i] == 0.0 && v[i + 1] == 0.0) s.idle_time_s += dt;
    if (v[i] > 0.0 && v[i + 1] == 0.0) ++s.stops;
    const double a = (v[i + 1] - v[i]) / dt;
    s.max_accel_mps2 = std::max(s.max_accel_mps2, a);
    s.max_decel_mps2 = std::max(s.max_decel_mps2, -a);
  }
  s.duration_s = t.back() - t.front();
  if (s.duration_s > 0.0) s.mean_speed_mps = s.distance_m / s.duration_s;
  const double moving_s = s.duration_s - s.idle_time_s;
  if (moving_s > 0.0) s.mean_moving_speed_mps = s.distance_m / moving_s;
  return s;
}

}  // namespace cf
