// The regen tables over battery temperature (issue 21, SPEC A.5: the Rint
// data R_chg, R_dis, V_oc, capacity and coulombic efficiency depend on the
// cell temperature T_b).
//
// The tables are built plane by plane: at each temperature of
// [regen] temperature_C the pack is made from the cell data at that
// temperature and the whole 2-D build (grid sweep, method, charge-current
// limit) runs on it. The 2-D planes are then stacked into 3-D tables whose
// FIRST axis is battery_temperature_C (row-major, last axis fastest, so the
// plane at temperature t is the contiguous block t * n_soc * n_speed ..):
//   value(t, i, j) = values[(t * n1 + i) * n2 + j].
// With one temperature the planes are the tables: today's 2-D set, byte for
// byte. Consumers that hold the battery at one temperature (the EV
// simulator, calforge-rt, until a thermal model exists) take the plane at
// that temperature with regen_tables_at_temperature().
#pragma once

#include <string>
#include <vector>

#include "core/table_set.hpp"
#include "regen/regen_params.hpp"

namespace cf {

inline constexpr const char* kBatteryTemperatureAxis = "battery_temperature_C";

// The temperatures of the tables: p.temperature_C, or the cell data's
// temperatures when that is empty. Throws UserError naming `where` (the
// config) when one temperature is given that is not battery.temperature_C
// (a 2-D table has no temperature axis, so it must be the battery's), when
// battery.temperature_C lies outside the temperatures (the simulator would
// clamp it silently), or when a temperature lies outside the cell data.
std::vector<double> regen_temperatures(const RegenGridParams& p, const std::vector<double>& data_temperatures_C,
                                       double battery_temperature_C, const std::string& where);

// The 3-D set from the 2-D planes (one per temperature, all of the same
// tables and axes): every table whose values differ between planes, or that
// has a soc_pct axis, gains the first axis battery_temperature_C; a table
// the battery does not change (the motor's torque limit over speed) stays as
// it is. One plane: that plane, unchanged. The set's name, description and
// provenance are the first plane's; provenance setting "regen.temperature_C"
// lists the temperatures (3-D sets only).
TableSet stack_temperature_planes(const std::vector<TableSet>& planes, const std::vector<double>& temperatures_C);

// The set at battery temperature `t_C`: every table with the first axis
// battery_temperature_C is replaced by its plane at t_C (at a breakpoint the
// plane itself, bit for bit; between two, linear in temperature, so a
// bilinear lookup of the result is the trilinear lookup of the 3-D table up
// to rounding).
// A set without that axis is returned unchanged. Throws UserError naming
// `where` when t_C lies outside the temperature axis (no silent clamp).
TableSet regen_tables_at_temperature(const TableSet& set, double t_C, const std::string& where);

// The temperature axis of a 3-D set, empty for a 2-D set.
std::vector<double> table_set_temperatures(const TableSet& set);

}  // namespace cf
