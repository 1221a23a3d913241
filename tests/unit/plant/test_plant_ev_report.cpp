// The EV run's report fields (src/plant/plant_ev_report.h), the one list both
// calforge and calforge-rt print: every key once, snake_case, in the order of
// the shipped JSON, each value the quantity it names (the unit conversions
// checked on a run of round numbers), and the tracking limit at its bound.
#include "plant_ev_report.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "plant_ev_sim.h"

namespace {

struct Field {
  std::string key, kind;
  double value;
};

std::vector<Field> fields_of(const plant_ev_run_out& r) {
  const plant_ev_ledger* L = &r.ledger;
  std::vector<Field> f;
#define CF_COLLECT(key, kind, value) f.push_back({key, #kind, static_cast<double>(value)});
  PLANT_EV_REPORT_FIELDS(CF_COLLECT, r, L, r.stops)
#undef CF_COLLECT
  return f;
}

bool snake_case(const std::string& k) {
  if (k.empty() || !std::islower(static_cast<unsigned char>(k[0]))) return false;
  for (char c : k)
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_' ||
          c == 'J' || c == 'C' || c == 'K'))
      return false;
  return true;
}

double value_of(const std::vector<Field>& f, const std::string& key) {
  for (const auto& x : f)
    if (x.key == key) return x.value;
  ADD_FAILURE() << "no field " << key;
  return 0.0;
}

TEST(PlantEvReport, KeysAreUniqueAndInTheShippedOrder) {
  plant_ev_run_out r;
  std::memset(&r, 0, sizeof r);
  const auto f = fields_of(r);
  std::set<std::string> seen;
  for (const auto& x : f) {
    EXPECT_TRUE(seen.insert(x.key).second) << "twice: " << x.key;
    EXPECT_TRUE(snake_case(x.key)) << x.key;
  }
  ASSERT_EQ(f.size(), 34u);
  EXPECT_EQ(f.front().key, "dt_s");
  EXPECT_EQ(f.back().key, "flagged_steps");
  EXPECT_EQ(f[6].key, "err_pct");
}

TEST(PlantEvReport, ValuesAreTheQuantitiesTheyName) {
  plant_ev_run_out r;
  std::memset(&r, 0, sizeof r);
  r.dt_s = 0.1;
  r.steps = 18770;
  r.distance_m = 17770.0;
  r.soc_start = 0.9;
  r.soc_end = 0.85;
  r.speed_error_rms_mps = 0.25;
  r.speed_error_max_mps = 1.0;
  r.stops = 23;
  r.ledger.e_dis_J = 8.0e6;
  r.ledger.e_reg_J = 1.2e6;
  r.ledger.flagged_steps = 3;
  const auto f = fields_of(r);
  EXPECT_DOUBLE_EQ(value_of(f, "distance_km"), 17.77);
  EXPECT_DOUBLE_EQ(value_of(f, "err_pct"), 15.0);
  EXPECT_DOUBLE_EQ(value_of(f, "soc_start_pct"), 90.0);
  EXPECT_NEAR(value_of(f, "delta_soc_pct"), -5.0, 1e-12);
  EXPECT_DOUBLE_EQ(value_of(f, "speed_error_rms_kmh"), 0.9);
  EXPECT_DOUBLE_EQ(value_of(f, "speed_error_max_kmh"), 3.6);
  EXPECT_EQ(value_of(f, "tracking_ok"), 1.0);
  EXPECT_EQ(value_of(f, "stops"), 23.0);
  EXPECT_EQ(value_of(f, "steps"), 18770.0);
  EXPECT_EQ(value_of(f, "flagged_steps"), 3.0);
}

TEST(PlantEvReport, TrackingLimitIsInclusive) {
  const double at_limit = PLANT_EV_TRACKING_RMS_LIMIT_KMH / PLANT_KMH_PER_MPS;
  EXPECT_EQ(plant_ev_tracking_ok(at_limit), 1);
  EXPECT_EQ(plant_ev_tracking_ok(at_limit * (1 + 1e-12)), 0);
}

TEST(PlantEvReport, ThermalBlockClosesItsBalance) {
  plant_ev_thermal_result t;
  std::memset(&t, 0, sizeof t);
  t.heat_joule_J = 100.0;
  t.heat_stored_J = 60.0;
  t.heat_out_J = 39.0;
  std::vector<std::string> keys;
  double balance = -1;
#define CF_COLLECT_T(key, kind, value)                      \
  keys.push_back(key);                                      \
  if (std::string(key) == "heat_balance_rel_error") balance = (value);
  PLANT_EV_THERMAL_REPORT_FIELDS(CF_COLLECT_T, t)
#undef CF_COLLECT_T
  EXPECT_EQ(keys.size(), 11u);
  EXPECT_DOUBLE_EQ(balance, 0.01);
}

}  // namespace
