#include "core/cycle.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/paths.hpp"
#include "plant_cycle.h"

namespace cf {
namespace fs = std::filesystem;

namespace {

constexpr double kKmhPerMps = 3.6;
constexpr std::size_t kMaxListedProblems = 20;
// Guards resampled()/repeated() against requests that would exhaust memory
// (1e8 samples ≈ 2.4 GB of vectors); real uses stay far below.
constexpr double kMaxSamples = PLANT_CYCLE_MAX_SAMPLES;
constexpr std::string_view kHeaderRule = "expected time_s,speed_kmh[,grade_pct]";
constexpr std::array<std::string_view, 3> kColumns = {"time_s", "speed_kmh", "grade_pct"};

std::string fmt(double v) {
  std::array<char, 32> buf{};
  auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

bool blank_line(std::string_view s) { return trim(s).empty(); }

struct Cell {
  std::string_view text;  // trimmed
  long column = 1;        // 1-based column of the text (of the cell if empty)
};

std::vector<Cell> split_cells(std::string_view line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    std::string_view raw = line.substr(start, end - start);
    std::size_t lead = 0;
    while (lead < raw.size() && is_blank(raw[lead])) ++lead;
    if (lead == raw.size()) lead = 0;
    cells.push_back({trim(raw), static_cast<long>(start + lead + 1)});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

struct Number {
  std::optional<double> value;
  std::string error;  // set when value is empty
};

// Full-consumption parse; a leading '+' is accepted, hex and trailing text are not.
Number parse_number(std::string_view column, std::string_view text) {
  if (text.empty()) return {std::nullopt, std::string(column) + " is empty: expected a number"};
  std::string_view digits = text;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-' && digits[1] != '+') {
    digits.remove_prefix(1);
  }
  double v = 0.0;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (r.ec == std::errc::result_out_of_range && r.ptr == digits.data() + digits.size()) {
    return {std::nullopt,
            std::string(column) + " = " + std::string(text) + ": out of the range of a double"};
  }
  if (r.ec != std::errc() || r.ptr != digits.data() + digits.size()) {
    return {std::nullopt, std::string(column) + ": \"" + std::string(text) + "\" is not a number"};
  }
  if (!std::isfinite(v)) {
    return {std::nullopt, std::string(column) + " = " + std::string(text) + ": must be finite"};
  }
  return {v + 0.0, {}};  // + 0.0 turns -0 into +0
}

// Checks line 1; returns the column count (2 or 3), or 0 after adding a problem.
std::size_t check_header(const fs::path& file, std::string_view line, Problems& problems) {
  const auto cells = split_cells(line);
  const std::size_t n = cells.size();
  std::size_t matching = 0;
  while (matching < std::min(n, kColumns.size()) && cells[matching].text == kColumns[matching]) {
    ++matching;
  }
  if ((n == 2 || n == 3) && matching == n) return n;

  const bool looks_like_data = parse_number("", cells.front().text).value.has_value();
  if (looks_like_data || blank_line(line)) {
    problems.add(location(file, 1, 1), "missing header: " + std::string(kHeaderRule));
  } else if (matching >= 2 && n > 3) {
    problems.add(location(file, 1, cells[3].column),
                 "header has " + std::to_string(n) + " columns: " + std::string(kHeaderRule));
  } else if (n == 2 || n == 3) {
    for (std::size_t i = matching; i < n; ++i) {
      if (cells[i].text == kColumns[i]) continue;
      problems.add(location(file, 1, cells[i].column),
                   "header column " + std::to_string(i + 1) + " is \"" + std::string(cells[i].text) +
                       "\": expected \"" + std::string(kColumns[i]) + "\" (" +
                       std::string(kHeaderRule) + ")");
    }
  } else {
    problems.add(location(file, 1, 1), "header \"" + std::string(trim(line)) +
                                           "\" is not a cycle header: " + std::string(kHeaderRule));
  }
  return 0;
}

std::string column_list(std::size_t ncols) {
  std::string s;
  for (std::size_t i = 0; i < ncols; ++i) s += (i ? "," : "") + std::string(kColumns[i]);
  return s;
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
  std::string_view text = content;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM

  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(start, nl - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = nl + 1;
  }
  while (!lines.empty() && blank_line(lines.back())) lines.pop_back();

  Problems problems;
  if (lines.empty()) {
    problems.add(location(file, 1, 1), "empty file: " + std::string(kHeaderRule) +
                                           " and at least 2 rows");
    throw_problems(file, problems);
  }
  const std::size_t ncols = check_header(file, lines.front(), problems);
  if (ncols == 0) throw_problems(file, problems);

  Cycle c;
  c.name = name.empty() ? file.stem().string() : std::move(name);
  // The previous row's time as read (text for messages), when that row was good.
  std::optional<double> prev_time;
  std::string_view prev_time_text;
  std::size_t rows = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const long line_no = static_cast<long>(i + 1);
    const std::string_view line = lines[i];
    if (blank_line(line)) {
      problems.add(location(file, line_no, 1),
                   "blank line: expected a row " + column_list(ncols) + " (blank lines are "
                   "allowed only at the end of the file)");
      continue;
    }
    ++rows;
    const auto cells = split_cells(line);
    if (cells.size() != ncols) {
      const long col = cells.size() > ncols ? cells[ncols].column : static_cast<long>(line.size() + 1);
      problems.add(location(file, line_no, col),
                   std::to_string(cells.size()) + (cells.size() == 1 ? " value" : " values") +
                       ": expected " + std::to_string(ncols) +
                       " (" + column_list(ncols) + ")");
      prev_time.reset();
      continue;
    }
    // Checked cell by cell so that a row's problems come in column order.
    std::array<std::optional<double>, 3> v;
    for (std::size_t k = 0; k < ncols; ++k) {
      const Cell& cell = cells[k];
      const std::string where = location(file, line_no, cell.column);
      Number num = parse_number(kColumns[k], cell.text);
      v[k] = num.value;
      if (!num.value) {
        problems.add(where, num.error);
      } else if (k == 0 && prev_time && !(*v[0] > *prev_time)) {
        problems.add(where, "time_s = " + std::string(cell.text) +
                                " is not greater than the previous time " +
                                std::string(prev_time_text) + ": time must be strictly increasing");
      } else if (k == 1 && *v[1] < 0.0) {
        problems.add(where, "speed_kmh = " + std::string(cell.text) + ": must be >= 0");
      }
    }
    prev_time = v[0];
    prev_time_text = cells[0].text;
    if (problems.empty()) {
      c.time_s.push_back(*v[0]);
      c.speed_mps.push_back(*v[1] / kKmhPerMps);
      c.grade_rad.push_back(ncols == 3 ? std::atan(*v[2] / 100.0) : 0.0);
    }
  }
  if (rows < 2) {
    problems.add(location(file, static_cast<long>(lines.size() + 1), 1),
                 "end of file after " + std::to_string(rows) +
                     (rows == 1 ? " row" : " rows") + ": a cycle needs at least 2 rows");
  }
  if (!problems.empty()) throw_problems(file, problems);
  return c;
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

Cycle resampled(const Cycle& cycle, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) {
    throw UserError("", "resample step dt_s = " + fmt(dt_s) + ": must be finite and > 0");
  }
  const std::size_t n = cycle.size();
  if (n < 2) return cycle;
  // The one resampler of calforge and calforge-rt (plant_cycle.h).
  const plant_cycle pc{cycle.time_s.data(), cycle.speed_mps.data(), cycle.grade_rad.data(), n};
  plant_resampler r;
  double count = 0;
  if (plant_resampler_init(&r, &pc, 1, dt_s, &count) != 0)
    check_sample_count(count, "resample step dt_s = " + fmt(dt_s) + " over " +
                                  fmt(cycle.time_s.back() - cycle.time_s.front()) + " s");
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
  out.grade_rad.assign(cycle.size(), std::atan(grade_pct / 100.0));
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
