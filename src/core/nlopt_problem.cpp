#include "core/nlopt_problem.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace cf {

NloptProblem::NloptProblem(nlopt_algorithm algorithm, unsigned dimension) : opt_(nlopt_create(algorithm, dimension)) {
  if (opt_ == nullptr)
    throw std::runtime_error(std::string("NLopt: cannot create a problem for ") + nlopt_algorithm_name(algorithm) +
                             " in " + std::to_string(dimension) + " dimensions");
}

NloptProblem::~NloptProblem() { nlopt_destroy(opt_); }

NloptProblem::Callback* NloptProblem::keep(Role role, Function f) {
  callbacks_.push_back({this, role, std::move(f)});
  return &callbacks_.back();
}

namespace {
void check(nlopt_result rc, const char* what) {
  if (rc < 0) throw std::runtime_error(std::string("NLopt: ") + what + " failed (code " + std::to_string(rc) + ")");
}
}  // namespace

void NloptProblem::set_min_objective(Function f) {
  check(nlopt_set_min_objective(opt_, trampoline, keep(Role::minimise, std::move(f))), "set_min_objective");
}

void NloptProblem::set_max_objective(Function f) {
  check(nlopt_set_max_objective(opt_, trampoline, keep(Role::maximise, std::move(f))), "set_max_objective");
}

void NloptProblem::add_inequality_constraint(Function f, double tolerance) {
  check(nlopt_add_inequality_constraint(opt_, trampoline, keep(Role::constraint, std::move(f)), tolerance),
        "add_inequality_constraint");
}

double NloptProblem::trampoline(unsigned n, const double* x, double* grad, void* data) {
  auto* cb = static_cast<Callback*>(data);
  const double worst = cb->role == Role::maximise ? -HUGE_VAL : HUGE_VAL;
  if (cb->owner->error_) return worst;  // stopping: NLopt may still ask once more
  try {
    return cb->f(n, x, grad);
  } catch (...) {
    cb->owner->error_ = std::current_exception();
    nlopt_force_stop(cb->owner->opt_);
    return worst;
  }
}

nlopt_result NloptProblem::optimize(double* x, double* f) {
  error_ = nullptr;
  nlopt_set_force_stop(opt_, 0);  // a stop of an earlier run does not carry over
  const nlopt_result rc = nlopt_optimize(opt_, x, f);
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  return rc;
}

void NloptProblem::force_stop() { nlopt_force_stop(opt_); }

}  // namespace cf
