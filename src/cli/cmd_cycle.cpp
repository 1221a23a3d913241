// calforge cycle info NAME|FILE [--json]
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/commands.hpp"
#include "core/cycle.hpp"

namespace cf::cli {
namespace {

struct InfoOptions {
  std::string cycle;
  bool json = false;
};

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void run_info(const InfoOptions& opt) {
  const auto file = resolve_cycle(opt.cycle);
  const auto& names = known_cycle_names();
  const bool is_name = std::find(names.begin(), names.end(), opt.cycle) != names.end();
  const Cycle c = load_cycle_csv(file, is_name ? opt.cycle : "");
  const CycleStats s = cycle_stats(c);
  constexpr double kmh = 3.6;

  if (opt.json) {
    nlohmann::ordered_json j;  // keys in the documented order
    j["cycle"] = c.name;
    j["file"] = file.generic_string();
    j["duration_s"] = s.duration_s;
    j["distance_km"] = s.distance_m / 1000.0;
    j["max_speed_kmh"] = s.max_speed_mps * kmh;
    j["mean_speed_kmh"] = s.mean_speed_mps * kmh;
    j["mean_moving_speed_kmh"] = s.mean_moving_speed_mps * kmh;
    j["idle_time_s"] = s.idle_time_s;
    j["stops"] = s.stops;
    j["max_accel_mps2"] = s.max_accel_mps2;
    j["max_decel_mps2"] = s.max_decel_mps2;
    j["samples"] = s.samples;
    std::cout << j.dump(2) << '\n';
    return;
  }

  struct Row {
    const char* label;
    std::string value;
    const char* unit;
  };
  const Row rows[] = {
      {"duration", fixed(s.duration_s, 1), "s"},
      {"distance", fixed(s.distance_m / 1000.0, 4), "km"},
      {"max speed", fixed(s.max_speed_mps * kmh, 2), "km/h"},
      {"mean speed", fixed(s.mean_speed_mps * kmh, 2), "km/h"},
      {"mean moving speed", fixed(s.mean_moving_speed_mps * kmh, 2), "km/h"},
      {"idle time", fixed(s.idle_time_s, 1), "s"},
      {"stops", std::to_string(s.stops), ""},
      {"max accel", fixed(s.max_accel_mps2, 3), "m/s^2"},
      {"max decel", fixed(s.max_decel_mps2, 3), "m/s^2"},
      {"samples", std::to_string(s.samples), ""},
  };
  std::size_t value_width = 0;
  for (const auto& r : rows) value_width = std::max(value_width, r.value.size());
  std::cout << "cycle              " << c.name << '\n' << "file               " << file.generic_string() << '\n';
  for (const auto& r : rows) {
    std::string label = r.label;
    label.resize(19, ' ');
    std::string value(value_width - r.value.size(), ' ');
    value += r.value;
    std::cout << label << value << (*r.unit ? " " : "") << r.unit << '\n';
  }
}

}  // namespace

void add_cycle_command(CLI::App& app) {
  auto* cycle = app.add_subcommand("cycle", "Drive cycles: inspect a shipped or user cycle");
  cycle->require_subcommand(1);

  auto opt = std::make_shared<InfoOptions>();
  auto* info = cycle->add_subcommand(
      "info", "Duration, distance, max/mean speed, stops, idle time and accelerations of a cycle");
  std::string names;
  for (const auto& n : known_cycle_names()) names += (names.empty() ? "" : ", ") + n;
  info->add_option("cycle", opt->cycle,
                   "A cycle name (" + names + ") or a CSV file: time_s,speed_kmh[,grade_pct]")
      ->required();
  info->add_flag("--json", opt->json, "Print one JSON object on stdout instead of the table");
  info->callback([opt] { run_info(*opt); });
}

}  // namespace cf::cli
