// The active strategy's regen limit: the optimal regen torque table
// tau*(SOC %, motor speed rpm) of a regen TableSet (`calforge regen build`),
// the same table a user would flash, looked up (clamped, bilinear) at the
// present SOC and motor speed.
#pragma once

#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/lut.hpp"
#include "core/table_set.hpp"
#include "ev/ev_config.hpp"

namespace cf {

inline constexpr const char* kRegenTorqueTable = "regen_torque_opt_Nm";

struct RegenLimit {
  Lut2 torque_Nm;  // over (soc_pct, motor_speed_rpm); magnitudes >= 0
  // A pack whose temperature moves (the thermal model): the planes of a 3-D
  // table at its temperature breakpoints (C, increasing). Empty for a 2-D
  // table, whose one plane torque_Nm holds at every temperature.
  std::vector<double> temperature_C;
  std::vector<Lut2> planes;
  double plane_temperature_C = 0;  // the battery temperature torque_Nm is the plane of (3-D tables)
  bool has_temperature_axis() const { return !planes.empty(); }
  // The limit of a pack held at T (C): torque_Nm the plane at T (at a
  // breakpoint that plane bit for bit, between two the linear blend of their
  // values, so its bilinear lookup is the trilinear one up to rounding;
  // clamped at the axis's ends), without planes. A 2-D limit: a copy.
  RegenLimit plane_at(double battery_C) const;
  // tau* at SOC (fraction) and motor speed (rad/s), N*m.
  // `hint`: the cell of a previous call, where the search starts
  // (Lut2::clamped_near); the result does not depend on it.
  double at(double soc, double w_rad_s, Lut2::Hint& hint) const {
    return torque_Nm.clamped_near(soc * 100.0, w_rad_s * (1.0 / config::kRpmToRadPerS), hint);
  }
  double at(double soc, double w_rad_s) const {
    Lut2::Hint hint;
    return at(soc, w_rad_s, hint);
  }
  // tau* at battery temperature T (C) as well: trilinear, CLAMPED in T at
  // the axis's ends as the ECU's cf_table3 (the table ends where its data
  // ends; the simulator reports the time the pack spends outside it). A 2-D
  // table: its plane, whatever T.
  double at(double soc, double w_rad_s, double battery_C, Lut2::Hint& hint) const {
    return planes.empty() ? at(soc, w_rad_s, hint) : at_temperature(soc, w_rad_s, battery_C, hint);
  }

 private:
  double at_temperature(double soc, double w_rad_s, double battery_C, Lut2::Hint& hint) const;
};

// From the table regen_torque_opt_Nm of `set` (axes soc_pct, motor_speed_rpm).
// A 3-D set over battery temperature (issue 21, regen/regen_temperature.hpp)
// gives its plane at `battery_temperature_C` (the pack's, which the
// simulator holds fixed until the thermal model: exact at a breakpoint,
// linear between two, an error outside the axis). Throws UserError naming
// `where` if the table is missing or malformed.
RegenLimit regen_limit_from_tables(const TableSet& set, const std::string& where, double battery_temperature_C);

// The limit the thesis's controller knows without the regen tables: the
// motor's generating-torque curve tau_gen,max(speed) alone, the same at every
// SOC (SPEC A.11 item 4). Bilinear over (SOC, speed) on the curve's own
// speed breakpoints, so it is the curve's linear interpolation exactly.
RegenLimit regen_limit_generating_curve(const Motor& motor);

// Checks that a table set read from a file was built for this config: the
// provenance's inputs hash (config and every file it names) and the SOC and
// speed axes of the config's regen grid must match. Throws UserError naming
// `where` (e.g. "--tables FILE") with one line saying what differs.
void check_tables_match_config(const TableSet& set, const EvModel& model, const std::string& where);

}  // namespace cf
