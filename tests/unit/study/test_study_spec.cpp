// Study specs: expansion order (product: last parameter fastest; zip), range
// levels with exact ends, and every kind of bad spec reported with its place.
#include "study/study_spec.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {

struct SpecFile {
  test::TempDir dir;
  std::filesystem::path path;
  explicit SpecFile(const std::string& body) : path(dir / "s.toml") {
    test::write_text(dir / "base.toml", "kind = \"ev\"\n");  // only needs to exist here
    test::write_text(path, "kind = \"study\"\nbase = \"base.toml\"\npipeline = \"ev\"\n" + body);
  }
};

std::string errors_of(const std::string& body) {
  SpecFile f(body);
  try {
    load_study_spec(f.path);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

double as_double(const config::OverrideValue& v) {
  if (auto* d = std::get_if<double>(&v)) return *d;
  if (auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  return -1;
}

TEST(StudySpec, ProductVariesTheLastParameterFastest) {
  SpecFile f(
      "[[parameter]]\nkey = \"vehicle.mass_kg\"\nvalues = [1200, 1600]\n"
      "[[parameter]]\nkey = \"battery.charge_current_max_A\"\nvalues = [100.5, 175, 250]\n");
  const StudySpec s = load_study_spec(f.path);
  const auto cases = expand_cases(s);
  ASSERT_EQ(cases.size(), 6u);
  EXPECT_EQ(cases[0].label(), "case 0 (vehicle.mass_kg = 1200, battery.charge_current_max_A = 100.5)");
  EXPECT_EQ(cases[1].label(), "case 1 (vehicle.mass_kg = 1200, battery.charge_current_max_A = 175)");
  EXPECT_EQ(cases[3].label(), "case 3 (vehicle.mass_kg = 1600, battery.charge_current_max_A = 100.5)");
  EXPECT_EQ(cases[5].label(), "case 5 (vehicle.mass_kg = 1600, battery.charge_current_max_A = 250)");
  for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(cases[i].index, i);
}

TEST(StudySpec, ZipPairsTheLevels) {
  SpecFile f(
      "combine = \"zip\"\n[[parameter]]\nkey = \"a.x\"\nvalues = [1, 2, 3]\n"
      "[[parameter]]\nkey = \"a.y\"\nvalues = [\"p\", \"q\", \"r\"]\n");
  const auto cases = expand_cases(load_study_spec(f.path));
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_EQ(cases[2].label(), "case 2 (a.x = 3, a.y = \"r\")");
}

TEST(StudySpec, RangesByStepAndByCountEndExactly) {
  SpecFile f(
      "[[parameter]]\nkey = \"a.x\"\nfrom = 0\nto = 0.3\nstep = 0.1\n"
      "[[parameter]]\nkey = \"a.y\"\nfrom = 100\nto = 250\ncount = 4\n");
  const StudySpec s = load_study_spec(f.path);
  ASSERT_EQ(s.parameters[0].values.size(), 4u);
  EXPECT_EQ(as_double(s.parameters[0].values[3]), 0.3);  // not 0.30000000000000004
  ASSERT_EQ(s.parameters[1].values.size(), 4u);
  EXPECT_EQ(as_double(s.parameters[1].values[0]), 100.0);
  EXPECT_EQ(as_double(s.parameters[1].values[1]), 150.0);
  EXPECT_EQ(as_double(s.parameters[1].values[3]), 250.0);
  EXPECT_EQ(expand_cases(s).size(), 16u);
}

TEST(StudySpec, BadSpecsNameThePlaceAndTheRule) {
  EXPECT_NE(errors_of("").find("parameter: missing"), std::string::npos);
  EXPECT_NE(errors_of("[[parameter]]\nkey = \"a.x\"\nvalues = [1]\nfrom = 1\nto = 2\nstep = 1\n")
                .find("give either values or from/to/step|count, not both"),
            std::string::npos);
  EXPECT_NE(errors_of("[[parameter]]\nkey = \"a.x\"\nvalus = [1]\n").find("parameter[0].valus: unknown key"),
            std::string::npos);
  EXPECT_NE(errors_of("[[parameter]]\nkey = \"a.x\"\nfrom = 2\nto = 1\nstep = 1\n").find("must be >= from"),
            std::string::npos);
  EXPECT_NE(errors_of("[[parameter]]\nkey = \"a.x\"\nfrom = 1\nto = 2\nstep = -1\n").find("step = -1: must be > 0"),
            std::string::npos);
  EXPECT_NE(errors_of("[[parameter]]\nkey = \"a.x\"\nfrom = 1\nto = 2\n").find("exactly one of step and count"),
            std::string::npos);
  EXPECT_NE(errors_of("[[parameter]]\nkey = \"a.x\"\nvalues = [1, 1]\n").find("listed twice"), std::string::npos);
  EXPECT_NE(errors_of("[[parameter]]\nkey = \"a.x\"\nvalues = [1]\n[[parameter]]\nkey = \"a.x\"\nvalues = [2]\n")
                .find("varied twice"),
            std::string::npos);
  EXPECT_NE(errors_of("combine = \"zip\"\n[[parameter]]\nkey = \"a.x\"\nvalues = [1, 2]\n"
                      "[[parameter]]\nkey = \"a.y\"\nvalues = [1]\n")
                .find("needs the same number as a.x (2)"),
            std::string::npos);
  EXPECT_NE(errors_of("[[parameter]]\nkey = \"a.x\"\nfrom = 0\nto = 1\nstep = 1e-9\n").find("levels, more than"),
            std::string::npos);
  EXPECT_NE(errors_of("pipeline2 = 1\n[[parameter]]\nkey = \"a.x\"\nvalues = [1]\n").find("pipeline2"),
            std::string::npos);
  EXPECT_NE(errors_of("[ev]\nbraking = [\"regen\"]\n[[parameter]]\nkey = \"a.x\"\nvalues = [1]\n")
                .find("ev.braking[0] = \"regen\": must be one of active, passive"),
            std::string::npos);
  // Positions: the line of the offending value.
  EXPECT_NE(errors_of("[[parameter]]\nkey = \"a.x\"\nfrom = 1\nto = 2\nstep = -1\n").find("s.toml:8:"),
            std::string::npos);
}

// [set]: fixed overrides (dotted keys or nested tables) on every case, before
// its parameters, and never a column; clashes with a parameter reported.
TEST(StudySpec, SetGivesFixedOverridesAppliedBeforeTheParameters) {
  SpecFile f("[set]\n\"tune.starts\" = 1\n[set.dp]\nsoc_step_pct = 0.2\n"
             "[[parameter]]\nkey = \"a.x\"\nvalues = [1, 2]\n");
  const StudySpec s = load_study_spec(f.path);
  ASSERT_EQ(s.fixed.size(), 2u);  // in key order (toml++ tables are sorted)
  EXPECT_EQ(s.fixed[0].key, "dp.soc_step_pct");
  EXPECT_EQ(s.fixed[1].key, "tune.starts");
  const auto cases = expand_cases(s);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[1].overrides.size(), 1u) << "the parameters only (the cases table's columns)";
  const auto all = cases[1].all_overrides();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].key, "dp.soc_step_pct");
  EXPECT_EQ(all[2].key, "a.x");
  EXPECT_EQ(as_double(all[2].value), 2);
  EXPECT_EQ(cases[1].label(), "case 1 (a.x = 2)");
  EXPECT_NE(errors_of("[set]\n\"a.x\" = 3\n[[parameter]]\nkey = \"a.x\"\nvalues = [1]\n").find("also fixed in [set]"),
            std::string::npos);
  EXPECT_NE(errors_of("[set]\n\"a.y\" = [1, 2]\n[[parameter]]\nkey = \"a.x\"\nvalues = [1]\n")
                .find("set.a.y = [1, 2]: must be a number, string or boolean"),
            std::string::npos);
}

TEST(StudySpec, ScooterPipelinesTakeTheirOwnSection) {
  auto spec = [](const std::string& pipeline, const std::string& body) {
    return "pipeline = \"" + pipeline + "\"\n" + body + "[[parameter]]\nkey = \"a.x\"\nvalues = [1]\n";
  };
  // (SpecFile writes pipeline = "ev" first; a second key would be a TOML error, so build the file here.)
  auto errors = [](const std::string& text) {
    test::TempDir d;
    test::write_text(d / "base.toml", "kind = \"scooter_rex\"\n");
    test::write_text(d / "s.toml", "kind = \"study\"\nbase = \"base.toml\"\n" + text);
    try {
      load_study_spec(d / "s.toml");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(errors(spec("ems_tune", "[ems]\ntune_on = \"training\"\n")), "");
  EXPECT_EQ(errors(spec("ems_compare", "")), "");
  EXPECT_NE(errors(spec("ems_tune", "[ems]\ntune_on = \"cycle\"\n")).find("ems.tune_on = \"cycle\": must be one of"),
            std::string::npos);
  EXPECT_NE(errors(spec("ems_compare", "[ev]\ncycles = [\"ftp75\"]\n")).find("ev: only for pipeline = \"ev\""),
            std::string::npos);
  EXPECT_NE(errors(spec("ev", "[ems]\ntune_on = \"run\"\n")).find("ems: only for the ems_compare and ems_tune"),
            std::string::npos);
  EXPECT_NE(errors(spec("ems_compare", "keep_tables = true\n")).find("ems_compare has no tables to keep"),
            std::string::npos);
  EXPECT_NE(errors(spec("regen", "")).find("pipeline = \"regen\""), std::string::npos);
}

}  // namespace
}  // namespace cf
