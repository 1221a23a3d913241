#include "pipeline/case_pipeline.hpp"

#include <cctype>
#include <stdexcept>

#include "core/format.hpp"
#include "ems/comparison.hpp"
#include "ems/fuzzy_io.hpp"
#include "ems/report.hpp"
#include "ems/scooter_config.hpp"
#include "ems/strategies.hpp"
#include "ems/tuner.hpp"
#include "ev/ev_sim.hpp"
#include "ev/regen_limit.hpp"
#include "pipeline/regen_build.hpp"


namespace cf {

namespace {

// A cycle name as part of a C identifier ("my-cycle" -> "my_cycle").
std::string ident(const std::string& s) {
  std::string r;
  for (char ch : s) r += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  if (r.empty() || std::isdigit(static_cast<unsigned char>(r.front()))) r = "c" + r;
  return r;
}

Braking braking_of(const std::string& s) { return s == "passive" ? Braking::kPassive : Braking::kActive; }

// The run every scooter case is measured on: the config's hybrid experiment
// (SPEC B.4 (2); vary experiments.hybrid_* to change it).
EmsRunSpec hybrid_run(const ScooterModel& m) {
  const ExperimentParams& x = m.config.experiments;
  EmsRunSpec r;
  r.cycle = x.hybrid_cycle;
  r.repeat = x.hybrid_repeat;
  r.grade_pct = x.hybrid_grade_pct;
  r.soc0 = x.hybrid_soc0;
  r.dt_s = m.config.ems.dt_s;
  return r;
}

std::string run_label(const EmsRunSpec& r) {
  return std::to_string(r.repeat) + " x " + r.cycle + ", grade " + num(r.grade_pct) + " %, SOC0 " + num(100 * r.soc0) + " %";
}

const EmsResult& run_of(const EmsComparison& c, const std::string& strategy) {
  for (const auto& r : c.runs)
    if (r.strategy == strategy) return r;
  throw std::logic_error("study: no " + strategy + " run in the comparison");
}

// ems_compare: every strategy on the case's run; SOC-corrected fuel (g) and
// the gap to the DP optimum (%) of each.
CaseResult run_ems_compare(const CaseInputs& in, const std::vector<config::Override>& overrides) {
  const ScooterModel m = load_scooter_config(in.pipeline.base, overrides);
  const EmsRunSpec run = hybrid_run(m);
  const EmsComparison cmp = compare_strategies(m, make_ems_profile(m, run), run.soc0, run_label(run));
  CaseResult r;
  const std::string on = " on the case's run (experiments.hybrid_*)";
  r.metrics.push_back({"distance_km", "km", "distance of the run", cmp.runs.front().distance_m / 1000});
  for (const auto& x : cmp.runs)
    r.metrics.push_back({x.strategy + "_fuel_corr_g", "g", "SOC-corrected fuel of the " + x.strategy + " strategy" + on,
                         x.fuel_soc_corrected_g});
  for (const auto& x : cmp.runs)
    if (x.strategy != "dp")
      r.metrics.push_back({x.strategy + "_gap_to_dp_pct", "%",
                           "(fuel_corr - fuel_corr_dp) / fuel_corr_dp of the " + x.strategy + " strategy" + on,
                           cmp.gap_to_dp_pct(x)});
  return r;
}

// ems_tune: tunes the fuzzy system (the config's [tune] budget and seed; on
// the case's run or on [[tune.training]]), then runs the default system, the
// tuned one and DP on the case's run.
CaseResult run_ems_tune(const CaseInputs& in, const std::vector<config::Override>& overrides, const std::string& label) {
  ScooterModel m = load_scooter_config(in.pipeline.base, overrides);
  const EmsRunSpec run = hybrid_run(m);
  if (in.pipeline.ems.tune_on == "run") {
    TuneRunParams t;
    t.cycle = run.cycle;
    t.repeat = run.repeat;
    t.grade_pct = run.grade_pct;
    t.soc0 = run.soc0;
    m.config.tune.training = {t};
  }
  TuneOptions o;
  o.seed = static_cast<unsigned>(m.config.tune.seed);
  o.jobs = 1;  // cases run in parallel; each case on one thread
  const TuneResult tuned = tune_fuzzy(m, o);
  m.tuned_fuzzy = tuned.tuned;
  const EmsDemandProfile prof = make_ems_profile(m, run);
  EmsComparison cmp;
  cmp.label = run_label(run);
  for (const auto& name : {"fuzzy", "tuned", "dp"}) cmp.runs.push_back(simulate_ems(m, prof, parse_strategy(name), run.soc0));
  CaseResult r;
  const std::string on = " on the case's run (experiments.hybrid_*)";
  const EmsResult& fz = run_of(cmp, "fuzzy");
  const EmsResult& tu = run_of(cmp, "tuned");
  r.metrics.push_back({"tuned_fuel_corr_g", "g", "SOC-corrected fuel of the tuned fuzzy system" + on, tu.fuel_soc_corrected_g});
  r.metrics.push_back({"dp_fuel_corr_g", "g", "SOC-corrected fuel of the DP optimum" + on, cmp.dp().fuel_soc_corrected_g});
  r.metrics.push_back({"tuned_gap_to_dp_pct", "%", "gap of the tuned system to DP" + on, cmp.gap_to_dp_pct(tu)});
  r.metrics.push_back({"fuzzy_fuel_corr_g", "g", "SOC-corrected fuel of the config's (untuned) fuzzy system" + on,
                       fz.fuel_soc_corrected_g});
  r.metrics.push_back({"fuzzy_gap_to_dp_pct", "%", "gap of the untuned system to DP" + on, cmp.gap_to_dp_pct(fz)});
  r.metrics.push_back({"tuned_soc_end_pct", "%", "SOC at the end, tuned system" + on, tu.soc_end * 100});
  r.metrics.push_back({"tune_objective_default", "-", "tuner objective of the config's system (on its training runs)",
                       tuned.objective_default});
  r.metrics.push_back({"tune_objective_tuned", "-", "tuner objective of the tuned system", tuned.objective_tuned});
  r.metrics.push_back({"tune_evaluations", "-", "objective evaluations the tuner spent", static_cast<double>(tuned.evaluations)});
  if (in.pipeline.keep_tables) {
    r.tables = fuzzy_table_set(tuned.tuned, m.name + "_fuzzy", "Tuned fuzzy energy manager of " + m.name + ", " + label,
                               m.provenance);
    add_fuzzy_state_tables(*r.tables, m.fuzzy_state);
  }
  return r;
}

}  // namespace

CaseInputs load_case_inputs(CasePipeline pipeline) {
  CaseInputs in{std::move(pipeline), {}};
  Problems pr;
  if (in.pipeline.kind != "ev") return in;
  for (const auto& name : in.pipeline.ev.cycles) {
    try {
      in.cycles.push_back(load_cycle(name));
    } catch (const UserError& e) {
      for (const auto& p : e.problems()) pr.add(location(in.pipeline.spec_file), "ev.cycles: " + p.str());
    }
  }
  pr.throw_if_any();
  return in;
}

std::string check_case(const CaseInputs& in, const std::vector<config::Override>& overrides) {
  if (in.pipeline.kind != "ev") {
    ScooterModel m = load_scooter_config(in.pipeline.base, overrides);
    const EmsRunSpec run = hybrid_run(m);
    check_soc0(m, run.soc0);
    make_ems_profile(m, run);  // the cycle exists and the drive can follow it
    if (in.pipeline.kind == "ems_tune" && in.pipeline.ems.tune_on == "training")
      for (const auto& t : m.config.tune.training) make_tune_run_profile(m, t);
    return m.provenance.inputs_sha256;
  }
  const EvModel m = load_ev_config(in.pipeline.base, overrides);
  make_regen_problem(m.motor, m.pack, m.config.regen, location(m.file));  // grid bounds, feasibility
  for (const Cycle& cy : in.cycles) check_cycle_reachable(m, cy, location(m.file));
  return m.provenance.inputs_sha256;
}

CaseResult run_case(const CaseInputs& in, const std::vector<config::Override>& overrides, const std::string& label) {
  if (in.pipeline.kind == "ems_compare") return run_ems_compare(in, overrides);
  if (in.pipeline.kind == "ems_tune") return run_ems_tune(in, overrides, label);
  RegenBuildOptions o;
  o.method = in.pipeline.ev.regen_method;
  o.threads = 1;  // cases run in parallel; each case on one thread
  RegenBuild b = build_regen(load_ev_config(in.pipeline.base, overrides), o);
  CaseResult r;
  const RegenLimit limit = regen_limit_from_tables(b.tables, b.model.name, b.model.config.battery.temperature_C);
  {
    const Table* t = nullptr;
    for (const auto& x : b.tables.tables)
      if (x.name == kRegenTorqueTable) t = &x;
    double sum = 0;
    for (double v : t->values) sum += v;
    r.metrics.push_back({"regen_torque_mean_Nm", "N*m", "mean of the optimal regen-torque table over its cells",
                         sum / static_cast<double>(t->values.size())});
  }
  for (const Cycle& cy : in.cycles) {
    for (const auto& br : in.pipeline.ev.braking) {
      SimOptions so;
      so.braking = braking_of(br);
      const SimResult s = simulate_ev(b.model, limit, cy, so);
      const std::string p = ident(cy.name) + "_" + br + "_";
      const std::string on = " on " + cy.name + ", " + br + " braking";
      r.metrics.push_back({p + "err_pct", "%", "energy recovery ratio E_reg / E_dis" + on, s.ledger.err_pct()});
      r.metrics.push_back({p + "e_reg_J", "J", "regenerated electrical energy" + on, s.ledger.e_reg_J});
      r.metrics.push_back({p + "e_dis_J", "J", "electrical energy into the inverter while driving" + on, s.ledger.e_dis_J});
      r.metrics.push_back({p + "soc_end_pct", "%", "SOC at the end" + on, s.soc_end * 100.0});
      r.metrics.push_back({p + "speed_error_rms_kmh", "km/h", "RMS speed-tracking error" + on,
                           s.speed_error_rms_mps * 3.6});
    }
  }
  if (in.pipeline.keep_tables) r.tables = std::move(b.tables);
  return r;
}

}  // namespace cf
