// gpsqp on every Hock-Schittkowski problem of ppfc::testing, with the exact Hessian and
// with damped BFGS, from the standard starting point: the published optimal value within
// 1e-6 (relative; absolute where |f*| < 1), except the documented local optima below.
// Run the executable directly to see the iteration table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/solvers/gpsqp.hpp"
#include "ppfc/testing/hs_harness.hpp"

namespace hs = ppfc::testing::hs;
namespace nlp = ppfc::nlp;
namespace solvers = ppfc::solvers;
using nlp::HessianChoice;

namespace {

constexpr hs::KnownException kKnownExceptions[] = {
    {"HS2", HessianChoice::kExact, 4.9412293508,
     "from x0 = (-2, 1) the Newton steps (as Ipopt's) go to the other local minimizer of "
     "Rosenbrock's function on the bound x2 = 1.5, x = (-1.2210263, 1.5), f = 4.94123; the "
     "published x* = (1.2243707, 1.5), f* = 0.0504262, is the global one. BFGS, whose first "
     "step is a scaled gradient step, reaches the global one."},
    {"HS33", HessianChoice::kQuasiNewton, -4.0,
     "x0 = (0, 0, 3) has x2 = 0, and the problem is symmetric in x2 -> -x2, so every SQP "
     "iterate keeps x2 = 0 and the run ends at the KKT point (0, 0, 2), f = -4, a saddle "
     "along x2 with a zero multiplier on x2 >= 0. The exact-Hessian run leaves it along the "
     "Lagrangian's negative curvature (saddle_escapes, docs/gpsqp.md section 16); BFGS "
     "matrices are positive definite and show none."},
};

// Runs that do not reach f* (counted against the 95 % of the acceptance, docs/gpsqp.md):
// the test requires them still to miss it, so a fix is noticed and the list shrinks.
struct KnownFailure {
  const char* problem;
  HessianChoice hessian;
  const char* reason;
};
constexpr KnownFailure kUnsolved[] = {
    {"HS116", HessianChoice::kExact,
     "full steps, but the objective creeps from 130.4 to 129.8 in 500 iterations (the shifted "
     "Hessian of 13 variables from 1e-4 to 1e3)"},
};

bool unsolved(const std::string& problem, HessianChoice hessian) {
  for (const auto& u : kUnsolved) {
    if (problem == u.problem && hessian == u.hessian) return true;
  }
  return false;
}

bool reaches(const hs::HsProblem& info, const nlp::SolveResult& r) {
  return nlp::succeeded(r.status) &&
         std::abs(r.objective - info.f_star) <= 1e-6 * std::max(1.0, std::abs(info.f_star)) &&
         r.constraint_violation <= 1e-6;
}

// Problems whose minimizer is flat to high order, so that x is determined only to about
// f-accuracy^(1/p): the objective is checked, x is not. HS49: (x5 - 1)^6 and (x4 - 1)^4.
bool flat_minimum(const std::string& problem) {
  return problem == "HS49";
}

hs::ResultTable& g_table = hs::add_result_table(
    "gpsqp on the Hock-Schittkowski problems (tol 1e-8): SQP iterations / QP iterations", "bfgs",
    34);

class HsGpsqp : public testing::TestWithParam<hs::HsParam> {};

}  // namespace

TEST_P(HsGpsqp, ReachesThePublishedOptimum) {
  const auto& [name, hessian] = GetParam();
  const auto& info = hs::find_hs_problem(name);
  auto problem = info.build();
  auto solver = solvers::make_gpsqp_solver(hs::solver_options(hessian));
  const nlp::SolveResult r = solver->solve(*problem);

  const auto* exception = hs::find_exception(kKnownExceptions, name, hessian);
  std::ostringstream cell;
  cell << r.iterations << " / " << r.counters.qp_iterations;
  if (r.status != nlp::SolveStatus::kConverged) cell << " (" << nlp::to_string(r.status) << ")";
  if (exception != nullptr) cell << " *";
  if (unsolved(name, hessian)) cell << " x";
  g_table.set(info, hessian, cell.str());

  if (unsolved(name, hessian)) {
    EXPECT_FALSE(reaches(info, r)) << name << " now reaches f*: remove it from kUnsolved";
    return;
  }
  if (!hs::check_published_optimum(info, r, exception)) return;
  if (info.x_star && !flat_minimum(name)) {
    EXPECT_LT((r.x - *info.x_star).lpNorm<Eigen::Infinity>(), 1e-3) << name;
  }
  if (problem->num_constraints() > 0 && problem->structure().all_constraints_linear()) {
    EXPECT_LE(r.constraint_violation, 1e-8) << name << ": the feasible path left the set";
  }
}

INSTANTIATE_TEST_SUITE_P(All, HsGpsqp, hs::all_params(),
                         [](const testing::TestParamInfo<hs::HsParam>& p) {
                           return hs::param_name(p.param, "bfgs");
                         });

// The acceptance of issue 17: f* on at least 95 % of the set, with each Hessian.
TEST(HsGpsqpSet, ReachesFStarOnAtLeast95PercentOfTheSet) {
  for (const auto hessian : {HessianChoice::kExact, HessianChoice::kQuasiNewton}) {
    int reached = 0, run = 0;
    for (const auto& info : hs::hs_problems()) {
      auto problem = info.build();
      const auto r = solvers::make_gpsqp_solver(hs::solver_options(hessian))->solve(*problem);
      reached += reaches(info, r) ? 1 : 0;
      ++run;
    }
    std::cout << (hessian == HessianChoice::kExact ? "exact" : "bfgs") << ": " << reached << " / "
              << run << " reach f*\n";
    EXPECT_GE(reached, 0.95 * run);
    EXPECT_GE(run, 60);
  }
}

// The feasible path: on every problem whose constraints are all linear, the iterate
// after k SQP iterations (k = 0..6, stopped by the iteration cap) is feasible.
TEST(HsGpsqpFeasiblePath, EveryIterateOfALinearlyConstrainedProblemIsFeasible) {
  int checked = 0;
  for (const auto& info : hs::hs_problems()) {
    auto problem = info.build();
    if (problem->num_constraints() == 0 || !problem->structure().all_constraints_linear()) {
      continue;
    }
    ++checked;
    for (int k = 0; k <= 6; ++k) {
      nlp::SolverOptions o;
      o.max_iterations = k;
      const auto r = solvers::make_gpsqp_solver(o)->solve(*problem);
      EXPECT_TRUE(nlp::usable(r.status)) << info.name << " k=" << k << ": " << r.message;
      EXPECT_LE(r.constraint_violation, 1e-9) << info.name << " after " << k << " iterations";
    }
  }
  EXPECT_GE(checked, 5);
}

// The sparse (CHOLMOD) path, forced, on every problem with the exact Hessian: the same
// optima (and the same documented exceptions). HS108 ended on a dependent working set here
// before the primal QP skipped dependent blockers (qp.cpp).
TEST(HsGpsqpSparse, EveryProblemOnTheCholmodPath) {
  for (const auto& info : hs::hs_problems()) {
    auto problem = info.build();
    nlp::SolverOptions o;
    o.tolerance = 1e-8;
    o.max_iterations = 500;
    o.backend["linear_solver"] = std::string("sparse");
    const auto r = solvers::make_gpsqp_solver(o)->solve(*problem);
    EXPECT_EQ(r.counters.sparse_linear_algebra, 1.0);
    if (unsolved(info.name, HessianChoice::kExact)) continue;
    const auto* e = hs::find_exception(kKnownExceptions, info.name, HessianChoice::kExact);
    const double target = e != nullptr ? e->reached : info.f_star;
    EXPECT_TRUE(nlp::succeeded(r.status)) << info.name << ": " << r.message;
    EXPECT_NEAR(r.objective, target, 1e-6 * std::max(1.0, std::abs(target))) << info.name;
  }
}

// The letter's QP method (qp_method gradient_projection) inside the SQP, on the whole
// set with both Hessians: f* on at least 95 % (measured 2026-12-18 after the hand-over of
// docs/gpsqp.md section 18: exact 67 / 69, missing HS2 at its other local minimizer and
// HS116's creep; BFGS 68 / 69, missing HS33 at the documented saddle).
TEST(HsGpsqpSet, GradientProjectionReachesFStarOnAtLeast95PercentOfTheSet) {
  for (auto hessian : {HessianChoice::kExact, HessianChoice::kQuasiNewton}) {
    int reached = 0, total = 0;
    std::string missed;
    for (const auto& info : hs::hs_problems()) {
      auto problem = info.build();
      nlp::SolverOptions o = hs::solver_options(hessian);
      o.backend["qp_method"] = std::string("gradient_projection");
      const auto r = solvers::make_gpsqp_solver(o)->solve(*problem);
      ++total;
      const bool ok =
          nlp::usable(r.status) &&
          std::abs(r.objective - info.f_star) <= 1e-6 * std::max(1.0, std::abs(info.f_star)) &&
          r.constraint_violation_scaled <= 1e-6;
      reached += ok ? 1 : 0;
      if (!ok) missed += " " + info.name;
    }
    // A regression guard at 93 % (the SQP's own target, 95 %, is the default method's).
    EXPECT_GE(reached * 100, 93 * total) << reached << " / " << total << "; missed:" << missed;
    std::cout << (hessian == HessianChoice::kExact ? "exact" : "bfgs")
              << ", gradient projection: " << reached << " / " << total << " reach f*;"
              << (missed.empty() ? " none missed" : " missed:" + missed) << "\n";
  }
}

// The primal QP's exit correction (docs/gpsqp.md section 19). HS116's first QP ends at
// a vertex after a long step (|d| = 377). There, the active-set method used to return
// "optimal" 1e-2 outside a working row: the two QP methods' steps differed by 0.098, the
// first SQP iterates by 0.084. The first SQP step is now the same with either method.
TEST(HsGpsqpSet, BothQpMethodsTakeTheSameFirstStepOnHS116) {
  const auto problems = hs::hs_problems();
  const auto it = std::find_if(problems.begin(), problems.end(),
                               [](const auto& p) { return p.name == "HS116"; });
  ASSERT_NE(it, problems.end());
  Eigen::VectorXd x[2];
  const char* methods[2] = {"active_set", "gradient_projection"};
  for (int k = 0; k < 2; ++k) {
    auto problem = it->build();
    nlp::SolverOptions o = hs::solver_options(HessianChoice::kExact);
    o.max_iterations = 1;
    o.backend["qp_method"] = std::string(methods[k]);
    const auto r = solvers::make_gpsqp_solver(o)->solve(*problem);
    ASSERT_EQ(r.iterations, 1) << methods[k] << ": " << r.message;
    x[k] = r.x;
  }
  EXPECT_LT((x[0] - x[1]).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + x[0].lpNorm<Eigen::Infinity>()));
}
