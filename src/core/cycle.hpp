// Drive cycles (SPEC Part D): speed traces read from CSV, resampled, repeated
// and summarised. SI inside: time in s, speed in m/s, road angle in rad.
//
// CSV format: a header `time_s,speed_kmh` or `time_s,speed_kmh,grade_pct`,
// then one row per sample. Rules: strictly increasing finite time; finite
// speed >= 0 km/h; finite grade in % (rise over run × 100). At least 2 rows.
// Tolerated: a UTF-8 BOM, CRLF line endings, spaces/tabs around a cell, and
// blank lines at the end of the file. Rejected: blank lines between rows
// (they usually mean a truncated or pasted-together file), any other text.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "plant_cycle.h"

namespace cf {

struct Cycle {
  std::string name;
  std::vector<double> time_s;     // strictly increasing; need not start at 0
  std::vector<double> speed_mps;  // >= 0
  std::vector<double> grade_rad;  // road angle atan(grade_pct / 100); 0 when flat
  std::size_t size() const noexcept { return time_s.size(); }
};

// The names that resolve to <calib>/cycles/NAME.csv.
const std::vector<std::string>& known_cycle_names();

// Reads and checks a cycle CSV. Every problem of the file is collected (at most
// 20 listed, then "... and N more") and thrown as one UserError; each names
// "file:line:col", the value and the rule. `name` defaults to the file stem.
Cycle load_cycle_csv(const std::filesystem::path& file, std::string name = "");

// A known name -> calib_dir()/cycles/NAME.csv; anything else is a path.
// Throws UserError if the file does not exist (listing the known names).
std::filesystem::path resolve_cycle(const std::string& name_or_path);

// resolve_cycle + load_cycle_csv; a known name keeps its name, a path gets its stem.
Cycle load_cycle(const std::string& name_or_path);

// Linear interpolation at t0 + k·dt_s (k = 0, 1, ...) up to the last time; the
// end is included when it is a multiple of dt_s. Times within 1e-9·dt_s of an
// original sample snap to it, so a 1 Hz trace resampled at 0.5 or 0.01 s keeps
// every original sample exactly. UserError unless dt_s is finite and > 0.
Cycle resampled(const Cycle& cycle, double dt_s);
// The same samples without the copy: `view` (the arrays of a cycle of >= 2
// samples, which must outlive the resampler) resampled at dt_s through
// plant_cycle.h's resampler, after resampled()'s checks (the same UserErrors).
void init_resampler(plant_resampler& r, const plant_cycle& view, double dt_s);

// n >= 1 consecutive copies. The first row of every following copy is dropped
// (its time equals the previous copy's end, which is meant to be the same
// state: every shipped cycle starts and ends at rest); times are shifted by the
// duration. UserError if n < 1.
Cycle repeated(const Cycle& cycle, int n);

// The same trace on a constant grade (%, finite; UserError otherwise).
Cycle with_grade(const Cycle& cycle, double grade_pct);

// A fixed-step simulation of `cycle` at dt_s may take at most 1e8 steps (the
// limit of resampled()). Throws UserError otherwise, blaming what the user
// chose: `cycle_where` ("--cycle big.csv") when dt_s is the config's default
// (`dt_given` false), else "--dt"; the message names the cycle's rows and
// duration, dt_s and where dt_s came from (`dt_source`, e.g. "simulation.dt_s
// of ev_thesis.toml").
void check_step_count(const Cycle& cycle, double dt_s, bool dt_given, const std::string& cycle_where,
                      const std::string& dt_source);

struct CycleStats {
  double duration_s = 0.0;             // last time - first time
  double distance_m = 0.0;             // trapezoid rule
  double max_speed_mps = 0.0;
  double mean_speed_mps = 0.0;         // distance / duration, idle included
  double mean_moving_speed_mps = 0.0;  // distance / (duration - idle time)
  double idle_time_s = 0.0;            // time in intervals at 0 speed at both ends
  int stops = 0;                       // falls from > 0 to exactly 0, final stop included
  double max_accel_mps2 = 0.0;         // largest (v[i+1]-v[i])/dt, >= 0
  double max_decel_mps2 = 0.0;         // largest (v[i]-v[i+1])/dt, >= 0 (a magnitude)
  std::size_t samples = 0;
};

CycleStats cycle_stats(const Cycle& cycle);

}  // namespace cf
