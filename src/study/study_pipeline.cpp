#include "study/study_pipeline.hpp"

#include <cctype>

#include "ev/ev_sim.hpp"
#include "ev/regen_limit.hpp"
#include "regen/regen_build.hpp"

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

}  // namespace

StudyInputs load_study_inputs(StudySpec spec) {
  StudyInputs in{std::move(spec), {}};
  Problems pr;
  for (const auto& name : in.spec.ev.cycles) {
    try {
      in.cycles.push_back(load_cycle(name));
    } catch (const UserError& e) {
      for (const auto& p : e.problems()) pr.add(location(in.spec.file), "ev.cycles: " + p.str());
    }
  }
  pr.throw_if_any();
  return in;
}

std::string check_case(const StudyInputs& in, const StudyCase& c) {
  const EvModel m = load_ev_config(in.spec.base, c.overrides);
  make_regen_problem(m.motor, m.pack, m.config.regen, location(m.file));  // grid bounds, feasibility
  for (const Cycle& cy : in.cycles) check_cycle_reachable(m, cy, location(m.file));
  return m.provenance.inputs_sha256;
}

CaseResult run_case(const StudyInputs& in, const StudyCase& c) {
  RegenBuildOptions o;
  o.method = in.spec.ev.regen_method;
  o.threads = 1;  // cases run in parallel; each case on one thread
  RegenBuild b = build_regen(load_ev_config(in.spec.base, c.overrides), o);
  CaseResult r;
  const RegenLimit limit = regen_limit_from_tables(b.tables, b.model.name);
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
    for (const auto& br : in.spec.ev.braking) {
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
  if (in.spec.keep_tables) r.tables = std::move(b.tables);
  return r;
}

}  // namespace cf
