// Config overrides (batch studies): set through dotted keys, integers kept,
// bad paths reported, and the overridden table read by the same strict schema.
#include "core/config_override.hpp"

#include <gtest/gtest.h>

#include "ev/ev_config.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

TEST(ConfigOverride, SetsDottedKeysAndCreatesTables) {
  toml::table t = toml::parse("[vehicle]\nmass_kg = 1400.0\n[battery]\ncells_series = 96\n");
  Problems pr;
  config::apply_overrides(t,
                          {{"vehicle.mass_kg", 1600.0},
                           {"battery.cells_series", 100.0},  // integral double onto an integer: stays an integer
                           {"regen.method", std::string("grid")},
                           {"new.sub.flag", true}},
                          "here", pr);
  EXPECT_TRUE(pr.empty());
  EXPECT_EQ(t["vehicle"]["mass_kg"].value<double>(), 1600.0);
  ASSERT_TRUE(t["battery"]["cells_series"].is_integer());
  EXPECT_EQ(t["battery"]["cells_series"].value<long long>(), 100);
  EXPECT_EQ(t["regen"]["method"].value<std::string>(), "grid");
  EXPECT_EQ(t["new"]["sub"]["flag"].value<bool>(), true);
}

TEST(ConfigOverride, PathThroughAValueOrEmptySegmentIsAProblem) {
  toml::table t = toml::parse("[vehicle]\nmass_kg = 1400.0\n");
  Problems pr;
  config::apply_overrides(t, {{"vehicle.mass_kg.x", 1.0}, {"vehicle..mass_kg", 1.0}}, "spec.toml", pr);
  ASSERT_EQ(pr.size(), 2u);
  EXPECT_EQ(pr.list()[0].str(), "spec.toml: vehicle.mass_kg.x = 1: vehicle.mass_kg is a value in the config, not a table");
  EXPECT_EQ(pr.list()[1].str(), "spec.toml: vehicle..mass_kg = 1: not a dotted config key");
}

TEST(ConfigOverride, OverriddenConfigIsReadByTheSameSchemaAndRecorded) {
  const auto file = test::calib_dir() / "ev_thesis.toml";
  const EvModel base = load_ev_config(file);
  const EvModel m = load_ev_config(file, {{"vehicle.mass_kg", 1600.0}});
  EXPECT_EQ(m.config.vehicle.mass_kg, 1600.0);
  EXPECT_EQ(m.provenance.settings.at("override.vehicle.mass_kg"), "1600");
  EXPECT_NE(m.provenance.inputs_sha256, base.provenance.inputs_sha256);
  // The same override twice gives the same hash (deterministic).
  EXPECT_EQ(load_ev_config(file, {{"vehicle.mass_kg", 1600.0}}).provenance.inputs_sha256, m.provenance.inputs_sha256);
  try {
    load_ev_config(file, {{"vehicle.mass_kg", -5.0}, {"vehicle.mass_kgg", 1.0}});
    ADD_FAILURE() << "no error";
  } catch (const UserError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("vehicle.mass_kg = -5"), std::string::npos) << w;
    EXPECT_NE(w.find("mass_kgg"), std::string::npos) << w;  // unknown key, like a typo in the file
  }
}

}  // namespace
}  // namespace cf
