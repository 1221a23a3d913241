// Table sets the export tests share: an asymmetric 3 x 5 map (non-uniform
// axes, every value distinct and not a short decimal), a curve on a third axis,
// a scalar; and the real regen table set of calib/ev_thesis.toml (fast `grid`
// method), built once per test program.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/table_set.hpp"
#include "pipeline/regen_build.hpp"
#include "support/test_support.hpp"

namespace cf::test {

inline TableSet asymmetric_set() {
  // First axis (rows, Y in the ECU formats): 3 points; second (columns, X): 5.
  TableAxis soc{"soc_pct", "%", "state of charge", {10, 35.5, 90}};
  TableAxis speed{"speed_rpm", "rpm", "motor speed", {-100, 0, 250.25, 1000, 7300}};
  TableAxis temp{"temp_degC", "degC", "cell temperature", {-20, 0.1, 45}};
  TableSet s;
  s.name = "demo";
  s.description = "asymmetric export test set: \"quotes\", <xml> & */ specials";
  s.provenance.tool = "calforge";
  s.provenance.tool_version = "0.1.0";
  s.provenance.config_name = "demo.toml";
  s.provenance.inputs_sha256 = std::string(64, 'b');
  s.provenance.settings["regen.method"] = "grid";
  Table map{"torque_Nm", "N*m", "regen torque \"tau\"", {soc, speed}, {}, {{"sign_convention", "magnitude"}}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 5; ++j) map.values.push_back(100.0 * i + 10.0 * j + 1.0 / 3.0 + 1e-9 * i * j);
  }
  map.values[7] = -2.5e-7;  // a small negative one among them
  Table curve{"derate_pct", "%", "power derating over temperature", {temp}, {0.1, 100, 2.0 / 3.0}, {}};
  Table scalar{"max_power_kW", "kW", "power limit", {}, {60.125}, {}};
  s.tables = {map, curve, scalar};
  return s;
}

// ev_thesis's regen tables with the grid method (a few seconds under ASan).
inline const TableSet& regen_set() {
  static const TableSet set = [] {
    RegenBuildOptions o;
    o.method = "grid";
    o.threads = 2;
    return build_regen(calib_dir() / "ev_thesis.toml", o).tables;
  }();
  return set;
}

// Bitwise-equal doubles (so -0.0 != 0.0 and nothing is "close enough").
inline ::testing::AssertionResult SameDoubles(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << "sizes " << a.size() << " vs " << b.size();
  }
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::memcmp(&a[k], &b[k], sizeof(double)) != 0) {
      return ::testing::AssertionFailure() << "element " << k << ": " << a[k] << " vs " << b[k];
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace cf::test
