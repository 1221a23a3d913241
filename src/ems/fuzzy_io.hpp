// The fuzzy energy manager in the formats other tools read, and back:
//   - FLL, the fuzzylite language (fuzzylite 6): 2 input variables (SOC %,
//     Pm kW) with Triangle terms (the end sets as degenerate triangles,
//     inputs locked to the range, which clamps them exactly as calforge
//     does), a Takagi-Sugeno output of 13 Constant terms, WeightedAverage
//     defuzzifier, AlgebraicProduct conjunction, one rule per (SOC set, Pm set);
//   - FIS, MATLAB's Fuzzy Logic Toolbox text format (Type 'sugeno', trimf
//     inputs, constant outputs, prod / wtaver). MATLAB does not clamp an
//     input to its range: clamp SOC to [peak 1, peak 7] and Pm to [peak 1,
//     peak 6] before evalfis for the same output as calforge.
// Every number is written in the shortest form that reads back to the same
// double (round-trip exact). read_fll() reads calforge's own FLL back
// (strictly: the structure above, a strong partition), so a committed .fll
// is an exact, reviewable text form of a tuned system.
//
// The tuned system's TableSet (`scooter_rex_fuzzy`): peaks, singletons, rule
// table, the 7 x 6 map on the peaks and a dense 101 x 61 map (SOC 0 .. 100 %
// step 1 %, P_m 0 .. 6 kW step 0.1 kW) with axes; read_fuzzy_tables() reads
// the system back from an .h5 of it, or from an .fll.
#pragma once

#include <filesystem>
#include <string>

#include "core/table_set.hpp"
#include "ems/fuzzy.hpp"
#include "ems/fuzzy_state.hpp"

namespace cf {

// Shortest "%.{15,16,17}g" text that strtod reads back to exactly v.
std::string exact_number(double v);

// The index axes of the fuzzy tables every TableSet writes (rule tables,
// peaks, singletons): fuzzy_soc_set 0 .. 6, fuzzy_pm_set 0 .. 5,
// fuzzy_output_set 0 .. 12.
struct FuzzyIndexAxes {
  TableAxis soc, pm, output;
};
const FuzzyIndexAxes& fuzzy_index_axes();

std::string fuzzy_to_fll(const FuzzySystem& f, const std::string& name);
std::string fuzzy_to_fis(const FuzzySystem& f, const std::string& name);
// The stateful manager (SPEC C.2) as ONE engine with a third input G, the
// generator's state (0 off, 1 running; triangles exactly 1 / 0 there) and
// 84 rules (the off table with G is off, the on table with G is on); the
// start / stop thresholds and the minimum on-time are a state machine, not
// rules: the FLL's description states them.
std::string fuzzy_state_to_fll(const FuzzyStateSystem& z, const std::string& name);
std::string fuzzy_state_to_fis(const FuzzyStateSystem& z, const std::string& name);

// Throws UserError (one Problem per issue, at "where:line") for anything that
// is not calforge's FLL structure or not a valid system.
FuzzySystem fuzzy_from_fll(const std::string& text, const std::string& where);
FuzzySystem read_fll_file(const std::filesystem::path& file);
// The stateful manager's FLL (fuzzy_state_to_fll's structure, the state
// machine's numbers read from the engine's description) back; likewise
// strict. fll_is_stateful: the text has the input G.
FuzzyStateSystem fuzzy_state_from_fll(const std::string& text, const std::string& where);
bool fll_is_stateful(const std::string& text);

TableSet fuzzy_table_set(const FuzzySystem& f, const std::string& name, const std::string& description,
                         const Provenance& provenance);
// An .fll file (by extension) or an .h5 holding a fuzzy_table_set.
FuzzySystem read_fuzzy_tables(const std::filesystem::path& file);
// A stateful .fll, or an .h5 holding add_fuzzy_state_tables' tables (the
// tuned system's file carries the tuned stateful manager).
FuzzyStateSystem read_fuzzy_state_tables(const std::filesystem::path& file);

}  // namespace cf
