#include "core/nlopt_problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.hpp"

namespace {

using cf::NloptProblem;

// f(x) = (x - 2)^2 on [-10, 10]: the minimum 0 at x = 2 (closed form).
double parabola(const double* x, double* grad) {
  if (grad) grad[0] = 2.0 * (x[0] - 2.0);
  return (x[0] - 2.0) * (x[0] - 2.0);
}

void bounds(NloptProblem& p, double lo, double hi) {
  nlopt_set_lower_bounds(p.handle(), &lo);
  nlopt_set_upper_bounds(p.handle(), &hi);
}

TEST(NloptProblem, MinimisesAParabolaToItsClosedFormMinimum) {
  NloptProblem p(NLOPT_LD_SLSQP, 1);
  bounds(p, -10, 10);
  int calls = 0;
  p.set_min_objective([&](unsigned n, const double* x, double* g) {
    EXPECT_EQ(n, 1u);
    ++calls;
    return parabola(x, g);
  });
  nlopt_set_xtol_abs1(p.handle(), 1e-10);
  double x = -7.0, f = 0;
  const nlopt_result rc = p.optimize(&x, &f);
  EXPECT_GT(rc, 0) << rc;
  EXPECT_NEAR(x, 2.0, 1e-8);
  EXPECT_NEAR(f, 0.0, 1e-14);
  EXPECT_GT(calls, 1);
}

TEST(NloptProblem, AConstraintBindsAtItsClosedFormPoint) {
  // max -(x - 2)^2 subject to x <= 1: the optimum is on the constraint, x = 1.
  NloptProblem p(NLOPT_LD_SLSQP, 1);
  bounds(p, -10, 10);
  p.set_max_objective([](unsigned, const double* x, double* g) {
    const double v = -parabola(x, g);
    if (g) g[0] = -g[0];
    return v;
  });
  p.add_inequality_constraint([](unsigned, const double* x, double* g) {
    if (g) g[0] = 1.0;
    return x[0] - 1.0;
  }, 1e-12);
  nlopt_set_xtol_abs1(p.handle(), 1e-12);
  double x = -5.0, f = 0;
  const nlopt_result rc = p.optimize(&x, &f);
  EXPECT_TRUE(rc > 0 || rc == NLOPT_ROUNDOFF_LIMITED) << rc;
  EXPECT_NEAR(x, 1.0, 1e-9);
  EXPECT_NEAR(f, -1.0, 1e-8);
}

// The exception of an objective comes out of optimize() unchanged (a
// UserError keeps its problem), after NLopt returned, and the callable is
// not run again once it threw.
TEST(NloptProblem, AThrowingObjectiveIsRethrownAfterTheOptimiserReturns) {
  NloptProblem p(NLOPT_LN_BOBYQA, 1);
  bounds(p, -10, 10);
  int calls = 0;
  p.set_min_objective([&](unsigned, const double* x, double*) {
    if (++calls == 3) throw cf::UserError("model.key", "= 7: must be < 3");
    return parabola(x, nullptr);
  });
  nlopt_set_maxeval(p.handle(), 100);
  double x = -7.0, f = 0;
  try {
    p.optimize(&x, &f);
    FAIL() << "no exception";
  } catch (const cf::UserError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].where, "model.key");
    EXPECT_EQ(e.problems()[0].message, "= 7: must be < 3");
  }
  EXPECT_EQ(calls, 3);
}

TEST(NloptProblem, AThrowingConstraintIsRethrownAndTheProblemRunsAgainAfterwards) {
  NloptProblem p(NLOPT_LD_SLSQP, 1);
  bounds(p, -10, 10);
  bool fail = true;
  int constraint_calls = 0;
  p.set_min_objective([](unsigned, const double* x, double* g) { return parabola(x, g); });
  p.add_inequality_constraint([&](unsigned, const double* x, double* g) {
    ++constraint_calls;
    if (fail) throw std::runtime_error("constraint broke");
    if (g) g[0] = 1.0;
    return x[0] - 5.0;  // inactive at the optimum x = 2
  }, 1e-12);
  nlopt_set_xtol_abs1(p.handle(), 1e-10);
  double x = -7.0, f = 0;
  EXPECT_THROW(
      {
        try {
          p.optimize(&x, &f);
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "constraint broke");
          throw;
        }
      },
      std::runtime_error);
  EXPECT_EQ(constraint_calls, 1);
  // Neither the stored exception nor the forced stop carries over to the next run.
  fail = false;
  x = -7.0;
  const nlopt_result rc = p.optimize(&x, &f);
  EXPECT_GT(rc, 0) << rc;
  EXPECT_NEAR(x, 2.0, 1e-8);
}

// force_stop() from a callback ends the run after that evaluation, with
// NLOPT_FORCED_STOP and the best point seen so far.
TEST(NloptProblem, AForcedStopEndsTheRunAfterThatEvaluation) {
  NloptProblem p(NLOPT_LN_BOBYQA, 1);
  bounds(p, -10, 10);
  int calls = 0;
  double best_f = HUGE_VAL, best_x = 0;
  p.set_min_objective([&](unsigned, const double* x, double*) {
    const double v = parabola(x, nullptr);
    if (v < best_f) best_f = v, best_x = x[0];
    if (++calls == 4) p.force_stop();
    return v;
  });
  nlopt_set_maxeval(p.handle(), 100);
  double x = -7.0, f = 0;
  EXPECT_EQ(p.optimize(&x, &f), NLOPT_FORCED_STOP);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(f, best_f);
  EXPECT_EQ(x, best_x);
  EXPECT_GT(f, 0.0);  // stopped before the minimum
}

TEST(NloptProblem, RefusesAnAlgorithmNloptDoesNotHave) {
  EXPECT_THROW(NloptProblem(static_cast<nlopt_algorithm>(NLOPT_NUM_ALGORITHMS + 5), 1), std::runtime_error);
}

}  // namespace
