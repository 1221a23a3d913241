// The plant table lists (plant/plant_ev_tables.h, plant/plant_scooter_tables.h)
// against the writers that emit them (ev/plant_tables.cpp,
// ems/scooter_plant_tables.cpp) and the config schema whose keys they carry:
// every table written is in the list with the same unit and description and
// every list entry is written; where a table is a config key's value, the
// list's bounds are the schema's (a value just outside is rejected by the
// config reader, one on a closed bound accepted).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/plant_table_add.hpp"
#include "ems/scooter_config.hpp"
#include "ems/scooter_plant_tables.hpp"
#include "ev/ev_config.hpp"
#include "ev/plant_tables.hpp"
#include "plant_ev_tables.h"
#include "plant_scooter_tables.h"
#include "support/test_support.hpp"

namespace cf {
namespace {

using SpecOf = const plant_table_spec* (*)(int);

// Every table and axis of `set` is in the list with its unit and description;
// every entry of the list is in `set`.
void expect_set_is_the_list(const TableSet& set, SpecOf spec, int count) {
  std::set<std::string> listed, written;
  for (int i = 0; i < count; ++i) listed.insert(spec(i)->name);
  auto check = [&](const std::string& name, const std::string& unit, const std::string& desc) {
    written.insert(name);
    bool found = false;
    for (int i = 0; i < count; ++i) {
      if (name != spec(i)->name) continue;
      found = true;
      EXPECT_EQ(unit, spec(i)->unit) << name;
      EXPECT_EQ(desc, spec(i)->description) << name;
    }
    EXPECT_TRUE(found) << name << " is written but not in the list";
  };
  for (const Table& t : set.tables) {
    check(t.name, t.unit, t.description);
    for (const TableAxis& a : t.axes) check(a.name, a.unit, a.description);
  }
  EXPECT_EQ(written, listed);
  // Every array over the axes the list names, in order; an axis of the list
  // (axes NULL) is written as an axis, a scalar as a scalar.
  std::set<std::string> axes_written;
  for (const Table& t : set.tables)
    for (const TableAxis& a : t.axes) axes_written.insert(a.name);
  for (int i = 0; i < count; ++i) {
    const plant_table_spec* s = spec(i);
    const Table* t = set.find(s->name);
    if (t == nullptr) {
      EXPECT_EQ(plant_table_rank(s), 0) << s->name << " is listed over axes but written as none";
      EXPECT_TRUE(axes_written.count(s->name)) << s->name;
      continue;
    }
    ASSERT_EQ(static_cast<int>(t->axes.size()), plant_table_rank(s)) << s->name;
    for (int d = 0; d < plant_table_rank(s); ++d) EXPECT_EQ(t->axes[static_cast<std::size_t>(d)].name, s->axes[d]) << s->name;
  }
}

TEST(PlantTables, AWriterCannotPutATableOverOtherAxes) {
  TableSet set;
  set.name = "x_plant";
  const TableAxis w = plant_axis(plant_ev_table(PLANT_EV_motor_speed_rad_s), {0.0, 100.0});
  const TableAxis soc = plant_axis(plant_ev_table(PLANT_EV_battery_soc_frac), {0.0, 1.0});
  EXPECT_THROW(add_plant_table(set, plant_ev_table(PLANT_EV_battery_voc_V), {w}, {300.0, 400.0}), std::logic_error);
  EXPECT_THROW(add_plant_table(set, plant_ev_table(PLANT_EV_battery_voc_V), {}, {300.0}), std::logic_error);
  EXPECT_NO_THROW(add_plant_table(set, plant_ev_table(PLANT_EV_battery_voc_V), {soc}, {300.0, 400.0}));
}

TEST(PlantTables, EvWriterEmitsExactlyTheList) {
  const EvModel m = load_ev_config(test::calib_dir() / "ev_thesis.toml");
  expect_set_is_the_list(plant_table_set(m), plant_ev_table, PLANT_EV_TABLE_COUNT);
}

TEST(PlantTables, ScooterWriterEmitsExactlyTheList) {
  const ScooterModel m = load_scooter_config(test::calib_dir() / "scooter_rex.toml");
  expect_set_is_the_list(scooter_plant_table_set(m), plant_scooter_table, PLANT_SCOOTER_TABLE_COUNT);
}

// A list entry that is the value of config key `key` times `scale`.
struct KeyOf {
  int id;
  const char* key;
  double scale;  // list value = config value * scale
};

// The config reader's bound rule broken by `key` = v ("" if none): its line
// "<key> = <v>: must be ...", not a rule between two keys ("must be greater
// than <other key>"), which the plant checks hold separately (rt_plant.c).
template <class Load>
std::string error_at(Load load, const std::string& key, double v) {
  std::string what;
  try {
    load(std::vector<config::Override>{{key, v}});
  } catch (const UserError& e) {
    what = e.what();
  }
  std::istringstream lines(what);
  for (std::string line; std::getline(lines, line);)
    if (line.find(key + " = ") != std::string::npos && line.find(" than ") == std::string::npos) return line;
  return "";
}

template <class Load>
void expect_bounds_are_the_schemas(Load load, SpecOf spec, const std::vector<KeyOf>& keys) {
  for (const KeyOf& k : keys) {
    const plant_table_spec* t = spec(k.id);
    const std::string tag = std::string(t->name) + " <-> " + k.key;
    const std::string named = std::string(k.key) + " = ";
    const double lo = t->min / k.scale;
    const double below = lo - (std::fabs(lo) * 1e-6 + 1e-9);
    EXPECT_NE(error_at(load, k.key, below).find(named), std::string::npos) << tag << " below min";
    const std::string at_lo = error_at(load, k.key, lo);
    if (t->min_open)
      EXPECT_NE(at_lo.find(named), std::string::npos) << tag << " min is open";
    else
      EXPECT_EQ(at_lo.find(named), std::string::npos) << tag << " min is closed: " << at_lo;
    ASSERT_TRUE(std::isfinite(t->max)) << tag << ": the schema has a max";
    const double hi = t->max / k.scale;
    EXPECT_EQ(error_at(load, k.key, hi).find(named), std::string::npos) << tag << " max is closed";
    EXPECT_NE(error_at(load, k.key, hi + std::fabs(hi) * 1e-6 + 1e-9).find(named), std::string::npos)
        << tag << " above max";
  }
}

TEST(PlantTables, EvBoundsAreTheConfigSchemas) {
  auto load = [](const std::vector<config::Override>& o) { (void)load_ev_config(test::calib_dir() / "ev_thesis.toml", o); };
  expect_bounds_are_the_schemas(load, plant_ev_table,
                                {{PLANT_EV_vehicle_mass_kg, "vehicle.mass_kg", 1.0},
                                 {PLANT_EV_rotating_mass_kg, "vehicle.rotating_mass_kg", 1.0},
                                 {PLANT_EV_brake_capacity_N, "brake.capacity_N", 1.0},
                                 {PLANT_EV_brake_pedal_gain_N, "driver.brake_gain_N", 1.0},
                                 {PLANT_EV_blend_passive_regen_share, "blending.passive_regen_share", 1.0},
                                 {PLANT_EV_frontal_area_m2, "vehicle.frontal_area_m2", 1.0},
                                 {PLANT_EV_drag_coefficient, "vehicle.drag_coefficient", 1.0},
                                 {PLANT_EV_wheel_radius_m, "vehicle.wheel_radius_m", 1.0},
                                 {PLANT_EV_rolling_resistance, "vehicle.rolling_resistance", 1.0},
                                 {PLANT_EV_air_density_kg_m3, "vehicle.air_density_kg_m3", 1.0},
                                 {PLANT_EV_gravity_mps2, "vehicle.gravity_mps2", 1.0},
                                 {PLANT_EV_gear_ratio, "drivetrain.gear_ratio", 1.0},
                                 {PLANT_EV_drivetrain_efficiency, "drivetrain.efficiency", 1.0},
                                 {PLANT_EV_blend_sample_time_s, "blending.sample_time_s", 1.0},
                                 {PLANT_EV_blend_torque_rate_limit_Nm, "blending.torque_rate_limit_Nm", 1.0},
                                 {PLANT_EV_sim_dt_s, "simulation.dt_s", 1.0},
                                 {PLANT_EV_sim_initial_soc_frac, "simulation.initial_soc_pct", 0.01},
                                 {PLANT_EV_battery_connection_resistance_ohm, "battery.connection_resistance_ohm", 1.0}});
}

TEST(PlantTables, ScooterBoundsAreTheConfigSchemas) {
  auto load = [](const std::vector<config::Override>& o) {
    (void)load_scooter_config(test::calib_dir() / "scooter_rex.toml", o);
  };
  expect_bounds_are_the_schemas(load, plant_scooter_table,
                                {{PLANT_SCOOTER_scooter_mass_kg, "vehicle.mass_kg", 1.0},
                                 {PLANT_SCOOTER_gravity_mps2, "vehicle.gravity_mps2", 1.0},
                                 {PLANT_SCOOTER_wheel_radius_m, "transmission.tyre_diameter_m", 0.5},
                                 {PLANT_SCOOTER_battery_charge_current_max_A, "battery.charge_current_max_A", 1.0},
                                 {PLANT_SCOOTER_battery_discharge_current_max_A, "battery.discharge_current_max_A", 1.0},
                                 {PLANT_SCOOTER_battery_soc_min_frac, "battery.soc_min_pct", 0.01},
                                 {PLANT_SCOOTER_battery_soc_max_frac, "battery.soc_max_pct", 0.01},
                                 {PLANT_SCOOTER_genset_efficiency, "genset.efficiency", 1.0},
                                 {PLANT_SCOOTER_genset_time_constant_s, "genset.time_constant_s", 1.0},
                                 {PLANT_SCOOTER_genset_start_fuel_g, "genset.start_fuel_g", 1.0},
                                 {PLANT_SCOOTER_ems_soc_low_frac, "ems.soc_low_pct", 0.01},
                                 {PLANT_SCOOTER_ems_soc_high_frac, "ems.soc_high_pct", 0.01},
                                 {PLANT_SCOOTER_sim_initial_soc_frac, "ems.soc0_pct", 0.01},
                                 {PLANT_SCOOTER_sim_dt_s, "ems.dt_s", 1.0}});
}

TEST(PlantTables, BoundProblemNamesTableValueAndRule) {
  char buf[160];
  const plant_table_spec* g = plant_ev_table(PLANT_EV_gravity_mps2);
  EXPECT_EQ(plant_table_bound_problem(g, 9.81, buf, sizeof buf), nullptr);
  EXPECT_EQ(plant_table_bound_problem(g, 9.9, buf, sizeof buf), nullptr);
  EXPECT_STREQ(plant_table_bound_problem(g, 9.6, buf, sizeof buf), "plant_gravity_mps2 = 9.6: must be in 9.7 .. 9.9 m/s^2");
  EXPECT_STREQ(plant_table_bound_problem(g, NAN, buf, sizeof buf), "plant_gravity_mps2 = nan: must be in 9.7 .. 9.9 m/s^2");
  const plant_table_spec* m = plant_ev_table(PLANT_EV_vehicle_mass_kg);
  EXPECT_STREQ(plant_table_bound_problem(m, 0.0, buf, sizeof buf), "plant_vehicle_mass_kg = 0: must be in (0, 100000] kg");
  const plant_table_spec* r = plant_scooter_table(PLANT_SCOOTER_battery_r_ohm);
  EXPECT_STREQ(plant_table_bound_problem(r, -1.0, buf, sizeof buf), "plant_battery_r_ohm = -1: must be finite and > 0 ohm");
  EXPECT_STREQ(plant_table_bound_problem(r, INFINITY, buf, sizeof buf), "plant_battery_r_ohm = inf: must be finite and > 0 ohm");
  const plant_table_spec* e = plant_ev_table(PLANT_EV_drivetrain_efficiency);
  EXPECT_STREQ(plant_table_bound_problem(e, 1.01, buf, sizeof buf), "plant_drivetrain_efficiency = 1.01: must be in (0, 1]");
  const plant_table_spec* f = plant_scooter_table(PLANT_SCOOTER_motor_regen);
  EXPECT_EQ(plant_table_bound_problem(f, 1.0, buf, sizeof buf), nullptr);
  EXPECT_STREQ(plant_table_bound_problem(f, 0.5, buf, sizeof buf), "plant_motor_regen = 0.5: must be 0 or 1");
}

}  // namespace
}  // namespace cf
