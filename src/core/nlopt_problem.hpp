// One NLopt problem, owned: the handle is created in the constructor and
// destroyed on every path (nlopt_destroy in the destructor), and the
// objective and constraints are C++ callables whose exceptions never cross
// NLopt's C frames.
//
// Guarded callbacks: each callable runs inside a try block in a C
// trampoline. The first exception it throws is stored, nlopt_force_stop is
// called, the trampoline returns the worst value (+inf for a minimised
// objective or a constraint, -inf for a maximised objective) and later calls
// return it at once without running the callable; optimize() rethrows the
// stored exception, unchanged (a UserError keeps its problems), once
// nlopt_optimize has returned. A callable may also end the run on purpose
// with force_stop(): optimize() then returns NLOPT_FORCED_STOP and the best
// point found so far.
//
// Why not nlopt.hpp (Debian's libnlopt-cxx-dev): its nlopt::opt also catches
// and force-stops, but rethrows a generic nlopt::forced_stop or
// std::runtime_error("nlopt failure") in place of the callback's exception
// (the message of a UserError is lost), and it throws on
// NLOPT_ROUNDOFF_LIMITED, whose point regen/refine.cpp still uses.
//
// Settings are NLopt's own setters on handle() (bounds, tolerances,
// budgets); their order does not change the optimiser's path. One problem is
// used from one thread at a time (NLopt's random generator is per thread:
// seed it with nlopt_srand on the thread that calls optimize()).
#pragma once

#include <nlopt.h>

#include <deque>
#include <exception>
#include <functional>

namespace cf {

class NloptProblem {
 public:
  // f(n, x, grad): the value at x[0 .. n); grad, when not null, receives the
  // n partial derivatives (gradient-based algorithms only).
  using Function = std::function<double(unsigned n, const double* x, double* grad)>;

  // Throws std::runtime_error when NLopt refuses the algorithm or dimension.
  NloptProblem(nlopt_algorithm algorithm, unsigned dimension);
  ~NloptProblem();
  // The callbacks hold this object's address: neither copied nor moved.
  NloptProblem(const NloptProblem&) = delete;
  NloptProblem& operator=(const NloptProblem&) = delete;

  nlopt_opt handle() const { return opt_; }

  void set_min_objective(Function f);
  void set_max_objective(Function f);
  // Feasible where f(x) <= 0, to within tolerance.
  void add_inequality_constraint(Function f, double tolerance);

  // nlopt_optimize from x (in place: the best point on return) into *f.
  // Rethrows a callback's exception; otherwise NLopt's result code (failure
  // codes included: what they mean is the caller's decision).
  nlopt_result optimize(double* x, double* f);

  // From a callback: end the run after this evaluation (NLOPT_FORCED_STOP).
  void force_stop();

 private:
  enum class Role { minimise, maximise, constraint };
  struct Callback {
    NloptProblem* owner;
    Role role;
    Function f;
  };
  static double trampoline(unsigned n, const double* x, double* grad, void* data);
  Callback* keep(Role role, Function f);

  nlopt_opt opt_ = nullptr;
  std::deque<Callback> callbacks_;  // deque: stable addresses, handed to NLopt
  std::exception_ptr error_;       // the first callback exception of a run
};

}  // namespace cf
