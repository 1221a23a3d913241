// The range-extender scooter config (calib/scooter_rex.toml, kind =
// "scooter_rex"): vehicle, transmission, motor, battery, genset, the energy
// manager's window and strategies, and the paper's experiments. Read strictly
// (one Schema per section, next to its struct); load_scooter_config also loads
// the components it names and builds the models, reporting every problem.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config_override.hpp"
#include "core/progress.hpp"
#include "core/table_set.hpp"
#include "ems/fuzzy.hpp"
#include "ems/fuzzy_state.hpp"
#include "models/genset.hpp"
#include "models/scooter_battery.hpp"
#include "models/scooter_motor.hpp"
#include "models/scooter_vehicle.hpp"

namespace cf {

// [ems]: the SOC window and the run defaults.
struct EmsParams {
  double soc_low = 0.5;    // fraction; window low (thermostat on below it)
  double soc_high = 0.8;   // fraction; window high (thermostat off above it)
  double soc0 = 0.65;      // initial SOC of a run unless --soc0-pct
  double dt_s = 1.0;       // simulation step unless --dt
};
struct ThermostatParams {
  std::optional<double> power_W;  // absent: the optimal line's best point (electrical)
};
struct FollowerParams {
  double correction_power_max_W = 0;  // P_chg,max of the SOC correction (SPEC B.3)
};
struct FuzzyParams {
  std::vector<double> soc_peaks_pct, pm_peaks_kW, singletons_kW;  // in file units (%, kW)
  std::array<int, kFuzzyRules> rules{};  // read by a custom reader ([fuzzy] rules = 7 rows of 6)
};
// [fuzzy_state]: the stateful manager (ems/fuzzy_state.hpp, SPEC C.2).
struct FuzzyStateParams {
  std::vector<double> soc_peaks_pct, pm_peaks_kW, singletons_kW;  // shared by both tables, file units (%, kW)
  std::array<int, kFuzzyRules> rules_off{}, rules_on{};  // custom reader: 7 rows of 6 each
  double p_start_kW = 0, p_stop_kW = 0, min_on_time_s = 0;
};
// [experiments]: SPEC B.4.
struct ExperimentParams {
  std::string electric_cycle = "ece15";
  int electric_repeat = 31;
  double electric_grade_pct = 0;
  double electric_soc0 = 1.0;
  std::string hybrid_cycle = "ece15";
  int hybrid_repeat = 300;
  double hybrid_grade_pct = 5;
  double hybrid_soc0 = 0.65;
};

// [dp]: the dynamic-programming benchmark's grids (ems/dp.hpp).
struct DpParams {
  double soc_step = 0.001;      // fraction (file: soc_step_pct, default 0.1 %)
  double power_step_W = 100.0;  // generator power step (file: power_step_kW, default 0.1 kW)
};
// [ecms]: the equivalent-consumption strategy (ems/ecms.hpp).
struct EcmsParams {
  double power_step_W = 100.0;  // candidate generator powers
  double soc_tolerance = 1e-4;  // charge-sustaining tolerance of the s search, fraction
  int iterations_max = 60;      // simulations of the s search
  double switch_horizon_s = 30; // a generator switch's start fuel is spread over it
  double soc_gain = 1;          // SOC feedback on the equivalence factor
};
// One run of the tuner's training or validation list ([[tune.training]]).
struct TuneRunParams {
  std::string cycle = "ece15";  // a known cycle name, or a CSV path relative to the config's folder
  int repeat = 1;
  double grade_pct = 0;
  double soc0 = 0.65;  // fraction (file: soc0_pct)
  bool cap_envelope = false;  // file: cap_motor_envelope: steps beyond the motor's envelope capped and flagged
};
// The objective's weights (ems/tuner.hpp), resolved for one system.
struct TuneWeights {
  double soc_variance = 0.1, window = 10.0, soc_end = 1.0, soc_end_tolerance = 0.01, current = 10.0;
};
// [tune.state]: the stateful tuner's own weights; an absent key takes [tune]'s.
struct TuneStateWeightParams {
  std::optional<double> weight_soc_variance, weight_window, weight_soc_end, soc_end_tolerance, weight_current;
};
// [tune]: the fuzzy tuner (ems/tuner.hpp, SPEC C.2).
struct TuneParams {
  std::vector<TuneRunParams> training, validation;
  // Objective = sum over training runs of
  //   fuel_corr / fuel_ref + w_var var(SOC) / var_ref + w_window t_out / T
  //   + w_end max(0, |SOC_end - SOC_0| - tol) / tol + w_current n_limit / n
  std::optional<double> fuel_ref_g;         // absent: the default fuzzy system's SOC-corrected fuel on that run
  std::optional<double> soc_var_ref_pct2;   // absent: the default fuzzy system's SOC variance on that run, %^2
  double weight_soc_variance = 0.1;
  double weight_window = 10.0;              // per share of time outside the SOC window
  double weight_soc_end = 1.0;              // per tolerance beyond the tolerance
  double soc_end_tolerance = 0.01;          // fraction (file: soc_end_tolerance_pct)
  double weight_current = 10.0;             // per share of steps at a battery current limit
  std::string global_algorithm = "GN_CRS2_LM";
  std::string local_algorithm = "LN_BOBYQA";
  int starts = 4;                // seeded starts (start 0 from the config's system)
  int global_evaluations = 3000; // per start
  int local_evaluations = 1500;  // per start
  int rule_sweeps = 1;           // per start: sweeps of the discrete pass over the 42 rule consequents (0: none)
  double pm_peak_min_W = -4000;  // the P_m peaks' range in the tuner (file: pm_peak_min_kW / pm_peak_max_kW)
  double pm_peak_max_W = 6000;
  TuneStateWeightParams state;  // [tune.state]
  // The weights of the memoryless (stateful = false) or the stateful tuner.
  TuneWeights weights(bool stateful) const {
    TuneWeights w{weight_soc_variance, weight_window, weight_soc_end, soc_end_tolerance, weight_current};
    if (!stateful) return w;
    w.soc_variance = state.weight_soc_variance.value_or(w.soc_variance);
    w.window = state.weight_window.value_or(w.window);
    w.soc_end = state.weight_soc_end.value_or(w.soc_end);
    w.soc_end_tolerance = state.soc_end_tolerance.value_or(w.soc_end_tolerance);
    w.current = state.weight_current.value_or(w.current);
    return w;
  }
  double min_on_time_max_s = 600;  // tuned_state: the minimum on-time's range is [0, this], s
  double time_cap_s = 300;       // per start and stage: a safety cap (reported when it, not the budget, ends a stage)
  int seed = 1;
};

struct ScooterConfig {
  std::string kind;  // "scooter_rex"
  std::string description;
  ScooterVehicleParams vehicle;
  ScooterTransmissionParams transmission;
  ScooterMotorParams motor;
  ScooterBatteryParams battery;
  GensetParams genset;
  EmsParams ems;
  ThermostatParams thermostat;
  FollowerParams follower;
  FuzzyParams fuzzy;
  FuzzyStateParams fuzzy_state;
  ExperimentParams experiments;
  DpParams dp;
  EcmsParams ecms;
  TuneParams tune;
};
const config::Schema<ScooterConfig>& scooter_config_schema();

struct ScooterModel {
  std::string name;  // config stem ("scooter_rex"): names the table set
  std::filesystem::path file;
  ScooterConfig config;
  ScooterDrivetrain drivetrain;
  ScooterMotor motor;
  ScooterBattery battery;
  Genset genset;
  FuzzySystem fuzzy;
  FuzzyStateSystem fuzzy_state;  // `--strategy fuzzy_state`: the config's [fuzzy_state]
  // The tuned system (`--strategy tuned`), when one was loaded (ems/tuned_io.hpp).
  std::optional<FuzzySystem> tuned_fuzzy;
  // The tuned stateful system (`--strategy tuned_state`), likewise.
  std::optional<FuzzyStateSystem> tuned_fuzzy_state;
  double thermostat_power_W = 0;
  Provenance provenance;
  // Run-time option, not from the config: progress of the DP solve on stderr
  // (`--progress`; results never depend on it).
  ProgressMode dp_progress = ProgressMode::kOff;
};

ScooterModel load_scooter_config(const std::filesystem::path& file);
// The same with dotted-key overrides set on top of the file (batch studies,
// core/config_override.hpp), recorded in the provenance.
ScooterModel load_scooter_config(const std::filesystem::path& file, const std::vector<config::Override>& overrides);

// Top speed (m/s) the drivetrain allows at the motor's top speed (paper: 8000 rpm
// -> 65.0 km/h with 14/55 x 21/49 and D = 0.3952 m; the paper prints 71).
double scooter_top_speed_mps(const ScooterModel& m);

}  // namespace cf
