// The strict config reader: every rule, every message names file:line:col,
// the key, the value and the rule, and all problems come in one run.
#include "core/config.hpp"

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace cf {
namespace {

struct Inner {
  double speed_mps = 0;
  int count = 0;
};
struct Outer {
  std::string kind;
  double mass_kg = 0;
  std::optional<double> limit;
  bool flag = false;
  std::vector<double> breakpoints;
  std::filesystem::path data;
  Inner inner;
  Inner extra;
};

config::Schema<Inner> inner_schema() {
  config::Schema<Inner> s;
  s.real("speed_kmh", &Inner::speed_mps, {.scale = config::kKmhToMps, .default_value = 36.0, .min = 0.0})
      .integer("count", &Inner::count, {.default_value = 3, .min = 1, .max = 10});
  return s;
}

config::Schema<Outer> outer_schema() {
  config::Schema<Outer> s;
  s.text("kind", &Outer::kind, {.choices = {"ev", "scooter"}})
      .real("mass_kg", &Outer::mass_kg, {.min = 0.0, .min_exclusive = true, .doc = "vehicle mass"})
      .optional_real("limit_A", &Outer::limit, {.min = 0.0})
      .boolean("flag", &Outer::flag, {.default_value = false})
      .reals("breakpoints", &Outer::breakpoints, {.default_value = std::vector<double>{1, 2}, .strictly_increasing = true})
      .path("data", &Outer::data, {.default_value = "data.txt"})
      .table("inner", &Outer::inner, inner_schema())
      .table("extra", &Outer::extra, inner_schema(), /*required=*/false);
  return s;
}

struct ConfigTest : ::testing::Test {
  test::TempDir dir;
  std::filesystem::path write(const std::string& text) {
    test::write_text(dir / "data.txt", "x");
    auto f = dir / "c.toml";
    test::write_text(f, text);
    return f;
  }
  std::string errors(const std::string& text) {
    auto f = write(text);
    try {
      config::load(f, outer_schema());
    } catch (const UserError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(ConfigTest, ReadsValuesConvertsUnitsAndAppliesDefaults) {
  auto f = write("kind = \"ev\"\nmass_kg = 1400\n[inner]\nspeed_kmh = 72.0\n");
  config::Context ctx;
  Outer o = config::load(f, outer_schema(), &ctx);
  EXPECT_EQ(o.kind, "ev");
  EXPECT_DOUBLE_EQ(o.mass_kg, 1400.0);  // integer accepted for a real
  EXPECT_FALSE(o.limit.has_value());
  EXPECT_DOUBLE_EQ(o.inner.speed_mps, 20.0);  // km/h -> m/s
  EXPECT_EQ(o.inner.count, 3);
  EXPECT_DOUBLE_EQ(o.extra.speed_mps, 10.0);  // absent optional table: defaults
  EXPECT_EQ(o.breakpoints, (std::vector<double>{1, 2}));
  // Relative paths resolve against the config's folder, and are recorded.
  EXPECT_EQ(o.data, (dir.path() / "data.txt").lexically_normal());
  ASSERT_EQ(ctx.named_files.size(), 1u);
  EXPECT_EQ(ctx.named_files[0].first, "data");
}

TEST_F(ConfigTest, UnknownKeySuggestsNearest) {
  std::string e = errors("kind = \"ev\"\nmas_kg = 1400\n[inner]\n");
  EXPECT_NE(e.find("c.toml:2:1: mas_kg: unknown key; did you mean mass_kg?"), std::string::npos) << e;
  e = errors("kind = \"ev\"\nmass_kg = 1\n[inner]\nsped_kmh = 3\n");
  EXPECT_NE(e.find("c.toml:4:1: inner.sped_kmh: unknown key; did you mean inner.speed_kmh?"), std::string::npos) << e;
}

TEST_F(ConfigTest, MissingRequiredKeysAndTables) {
  std::string e = errors("kind = \"ev\"\n");
  EXPECT_NE(e.find("mass_kg: missing required key (vehicle mass)"), std::string::npos) << e;
  EXPECT_NE(e.find("[inner]: missing required table"), std::string::npos) << e;
}

TEST_F(ConfigTest, WrongTypesNanInfAndBounds) {
  std::string e = errors(
      "kind = \"bus\"\nmass_kg = -1400\nlimit_A = nan\nflag = 1\nbreakpoints = [1, 1]\n"
      "[inner]\nspeed_kmh = \"fast\"\ncount = 2.5\n[extra]\nspeed_kmh = inf\ncount = 11\n");
  EXPECT_NE(e.find("c.toml:1:8: kind = \"bus\": must be one of ev, scooter"), std::string::npos) << e;
  EXPECT_NE(e.find("c.toml:2:11: mass_kg = -1400: must be > 0"), std::string::npos) << e;
  EXPECT_NE(e.find("c.toml:3:11: limit_A = nan: must be finite"), std::string::npos) << e;
  EXPECT_NE(e.find("c.toml:4:8: flag = 1: must be true or false"), std::string::npos) << e;
  EXPECT_NE(e.find("breakpoints[1] = 1: must be greater than the previous value"), std::string::npos) << e;
  EXPECT_NE(e.find("c.toml:7:13: inner.speed_kmh = \"fast\": must be a number"), std::string::npos) << e;
  EXPECT_NE(e.find("c.toml:8:9: inner.count = 2.5: must be an integer"), std::string::npos) << e;
  EXPECT_NE(e.find("c.toml:10:13: extra.speed_kmh = inf: must be finite"), std::string::npos) << e;
  EXPECT_NE(e.find("c.toml:11:9: extra.count = 11: must be <= 10"), std::string::npos) << e;
  // All nine problems in one run, one line each.
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n') + 1, 9) << e;
}

TEST_F(ConfigTest, MissingFileNamedByConfig) {
  std::string e = errors("kind = \"ev\"\nmass_kg = 1\ndata = \"nope/absent.toml\"\n[inner]\n");
  EXPECT_NE(e.find("c.toml:3:8: data = \"nope/absent.toml\": file not found"), std::string::npos) << e;
}

TEST_F(ConfigTest, SyntaxErrorHasLocation) {
  std::string e = errors("kind = \"ev\"\nmass_kg = = 3\n");
  EXPECT_NE(e.find("c.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
}

TEST(ConfigHelpers, EditDistance) {
  EXPECT_EQ(config::edit_distance("mass_kg", "mass_kg"), 0u);
  EXPECT_EQ(config::edit_distance("mas_kg", "mass_kg"), 1u);
  EXPECT_EQ(config::edit_distance("", "abc"), 3u);
  EXPECT_EQ(config::edit_distance("kitten", "sitting"), 3u);
}

}  // namespace
}  // namespace cf
