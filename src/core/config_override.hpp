// Overrides: dotted config keys set on top of a parsed config file, for batch
// studies ("vehicle.mass_kg = 1600" on top of calib/ev_thesis.toml). The
// overridden table is then read by the same strict schema as the file, so a
// bad override is reported exactly like a bad line in the file.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include <toml++/toml.h>

#include "core/error.hpp"

namespace cf::config {

using OverrideValue = std::variant<bool, long long, double, std::string>;

struct Override {
  std::string key;  // dotted path into the config: "battery.charge_current_max_A"
  OverrideValue value;
};

// The value as TOML would write it ("1600", "2.5", "true", "\"smooth\"").
std::string render_override(const OverrideValue& v);

// Sets every override in `root`, creating missing tables on the way. A key
// whose path runs through a value that is not a table, or an empty key
// segment, is a problem at `where`. An integral double set where the file
// holds an integer (or nothing, for integer-looking sweeps) stays a double:
// the schema decides whether the type is right and says so.
void apply_overrides(toml::table& root, const std::vector<Override>& overrides, const std::string& where,
                     Problems& problems);

}  // namespace cf::config
