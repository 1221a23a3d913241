// Reports of EV runs: the JSON object of `calforge ev simulate --json`
// (snake_case keys, unit last; the fields are plant_ev_report.h's, which
// calforge-rt prints too) and the readable text, plus the trace as a
// TableSet for HDF5 (one curve per quantity over time_s).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/table_set.hpp"
#include "ev/ev_sim.hpp"
#include "plant_ev_report.h"

namespace cf {

// Above this RMS speed error (km/h) a result is not to be trusted (SPEC A.3;
// plant_ev_report.h, calforge-rt's too).
inline constexpr double kTrackingRmsLimit_kmh = PLANT_EV_TRACKING_RMS_LIMIT_KMH;

nlohmann::ordered_json sim_result_json(const SimResult& r);
std::string sim_result_text(const SimResult& r, const std::string& config_name);

// The trace of a run with a trace: time_s axis, one table per quantity, with
// units and descriptions. Throws std::logic_error if the run had no trace.
TableSet trace_table_set(const SimResult& r, const Provenance& provenance);

}  // namespace cf
