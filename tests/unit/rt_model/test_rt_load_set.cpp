// rt_model/rt_load_set.h: the runtime's model from a table set in memory
// (no HDF5). The full loads (every dataset, every rule) run in the
// integration tests on real table files (test_calforge_rt*.cpp); here, the
// dispatch on what a set is, and that a refused set leaves nothing owned.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "plant_scooter_tables.h"
#include "rt_load_set.h"

namespace {

// A set in a file of its own (cf_ts_file_free frees it), with scalars.
struct SetInMemory {
  cf_ts_file file{};
  explicit SetInMemory(const std::string& name) {
    file.nsets = 1;
    file.sets = static_cast<cf_ts_set*>(std::calloc(1, sizeof(cf_ts_set)));
    file.sets->name = cf_ts_strdup(name.c_str());
  }
  ~SetInMemory() { cf_ts_file_free(&file); }
  SetInMemory(const SetInMemory&) = delete;
  SetInMemory& operator=(const SetInMemory&) = delete;
  void scalar(const char* name, const char* unit, double v) {
    cf_ts_table* t = cf_ts_append(&file.sets->tables, &file.sets->ntables);
    ASSERT_NE(t, nullptr);
    t->name = cf_ts_strdup(name);
    t->unit = cf_ts_strdup(unit);
    t->description = cf_ts_strdup("");
    t->nvalues = 1;
    t->values = static_cast<double*>(std::malloc(sizeof(double)));
    t->values[0] = v;
  }
  // Loads it; the error line, "" on success.
  std::string load(rt_loaded& out) {
    char err[1024] = {0};
    return rt_load_set("src.h5", file.sets, &out, err, sizeof err) == 0 ? std::string() : std::string(err);
  }
};

TEST(RtLoadSet, ASetWithoutTheScootersPlantIsAnEvsAndNeedsTheRegenAxes) {
  SetInMemory s("x");
  rt_loaded out;
  const std::string err = s.load(out);
  EXPECT_EQ(err.rfind("src.h5: missing dataset x/soc_pct: calforge-rt needs it", 0), 0u) << err;
  EXPECT_EQ(out.n_owned, 0u);  // a refused set owns nothing
}

TEST(RtLoadSet, TheScootersPlantMakesItAScootersSet) {
  SetInMemory s("y_fuzzy");
  s.scalar(plant_scooter_table(PLANT_SCOOTER_scooter_mass_kg)->name, "kg", 120.0);
  rt_loaded out;
  const std::string err = s.load(out);
  EXPECT_EQ(out.kind, RT_KIND_SCOOTER);
  // The scooter's first dataset (its fuzzy map's SOC peaks), not the EV's soc_pct.
  EXPECT_EQ(err.rfind("src.h5: missing dataset y_fuzzy/fuzzy_soc_pct: calforge-rt needs it", 0), 0u) << err;
  EXPECT_EQ(out.n_owned, 0u);
}

TEST(RtLoadSet, AFuzzyManagerWithoutItsPlantIsNamed) {
  SetInMemory s("z_fuzzy");
  s.scalar("fuzzy_battery_power_kW", "kW", 0.0);
  rt_loaded out;
  EXPECT_EQ(s.load(out), "src.h5: z_fuzzy is a fuzzy energy manager without the scooter's plant_* tables: calforge-rt "
                         "needs them (write the file with calforge ems tune or calforge run)");
}

TEST(RtLoadSet, ASetNameLongerThanTheModelsIsRefused) {
  SetInMemory s(std::string(64, 'n'));
  rt_loaded out;
  EXPECT_EQ(s.load(out), "src.h5: the table set's name is longer than 63 characters");
}

}  // namespace
