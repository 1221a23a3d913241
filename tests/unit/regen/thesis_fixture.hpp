// The shipped ev_thesis config loaded once per test binary, with its regen
// problem, grid sweep, refined table and current limits (computed lazily).
#pragma once

#include "ev/ev_config.hpp"
#include "regen/current_limit.hpp"
#include "regen/grid_sweep.hpp"
#include "regen/refine.hpp"
#include "support/test_support.hpp"

namespace cf::test {

struct Thesis {
  EvModel model = load_ev_config(calib_dir() / "ev_thesis.toml");
  RegenProblem problem = make_regen_problem(model.motor, model.pack, model.config.regen);
  RegenSweep grid = sweep_regen_grid(problem, 2);
  CurrentLimitTables limits = current_limit_tables(problem);
  const RefinedTable& refined() const {
    static const RefinedTable r = refine_regen_table(problem, grid, {}, 2);
    return r;
  }
  std::vector<double> refined_torque() const {
    std::vector<double> v;
    for (const auto& c : refined().cells) v.push_back(c.torque_Nm);
    return v;
  }
};

inline const Thesis& thesis() {
  static const Thesis t;
  return t;
}

}  // namespace cf::test
