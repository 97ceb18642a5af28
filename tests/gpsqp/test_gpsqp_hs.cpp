// gpsqp on every Hock-Schittkowski problem of ppfc::problems, with the exact Hessian and
// with damped BFGS, from the standard starting point: the published optimal value within
// 1e-6 (relative; absolute where |f*| < 1), except the documented local optima below.
// Run the executable directly to see the iteration table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/hs.hpp"
#include "ppfc/solvers/gpsqp.hpp"

namespace hs = ppfc::problems::hs;
namespace nlp = ppfc::nlp;
namespace solvers = ppfc::solvers;
using nlp::HessianChoice;

namespace {

struct KnownException {
  const char* problem;
  HessianChoice hessian;
  double reached;
  const char* reason;
};
constexpr KnownException kKnownExceptions[] = {
    {"HS2", HessianChoice::kExact, 4.9412293508,
     "from x0 = (-2, 1) the Newton steps (as Ipopt's) go to the other local minimizer of "
     "Rosenbrock's function on the bound x2 = 1.5, x = (-1.2210263, 1.5), f = 4.94123; the "
     "published x* = (1.2243707, 1.5), f* = 0.0504262, is the global one. BFGS, whose first "
     "step is a scaled gradient step, reaches the global one."},
};

// Problems whose minimizer is flat to high order, so that x is determined only to about
// f-accuracy^(1/p): the objective is checked, x is not. HS49: (x5 - 1)^6 and (x4 - 1)^4.
bool flat_minimum(const std::string& problem) {
  return problem == "HS49";
}

const KnownException* known_exception(const std::string& problem, HessianChoice hessian) {
  for (const auto& e : kKnownExceptions) {
    if (problem == e.problem && hessian == e.hessian) return &e;
  }
  return nullptr;
}

struct Row {
  std::string exact = "-", bfgs = "-";
};
std::map<int, std::pair<std::string, Row>>& table() {
  static std::map<int, std::pair<std::string, Row>> t;
  return t;
}

class IterationTable : public testing::Environment {
 public:
  void TearDown() override {
    if (table().empty()) return;
    std::cout << "\ngpsqp on the Hock-Schittkowski problems (tol 1e-8): SQP iterations / QP "
                 "iterations\n"
              << std::left << std::setw(8) << "problem" << std::right << std::setw(34) << "exact"
              << std::setw(34) << "bfgs"
              << "\n";
    for (const auto& [number, entry] : table()) {
      std::cout << std::left << std::setw(8) << entry.first << std::right << std::setw(34)
                << entry.second.exact << std::setw(34) << entry.second.bfgs << "\n";
    }
  }
};
const auto* const kTableEnvironment = testing::AddGlobalTestEnvironment(new IterationTable);

using Param = std::tuple<std::string, HessianChoice>;

std::string param_name(const testing::TestParamInfo<Param>& info) {
  return std::get<0>(info.param) +
         (std::get<1>(info.param) == HessianChoice::kExact ? "_exact" : "_bfgs");
}

std::vector<std::string> problem_names() {
  std::vector<std::string> names;
  for (const auto& p : hs::hs_problems()) names.push_back(p.name);
  return names;
}

class HsGpsqp : public testing::TestWithParam<Param> {};

}  // namespace

TEST_P(HsGpsqp, ReachesThePublishedOptimum) {
  const auto& [name, hessian] = GetParam();
  const auto& info = hs::find_hs_problem(name);
  auto problem = info.build();

  nlp::SolverOptions options;
  options.tolerance = 1e-8;
  options.hessian = hessian;
  options.max_iterations = hessian == HessianChoice::kExact ? 500 : 3000;
  auto solver = solvers::make_gpsqp_solver(options);
  const nlp::SolveResult r = solver->solve(*problem);

  RecordProperty("iterations", r.iterations);
  RecordProperty("solve_status", nlp::to_string(r.status));
  auto& row = table()[info.number];
  row.first = info.name;
  std::ostringstream cell;
  cell << r.iterations << " / " << r.counters.qp_iterations;
  if (r.status != nlp::SolveStatus::kConverged) cell << " (" << nlp::to_string(r.status) << ")";
  if (known_exception(name, hessian) != nullptr) cell << " *";
  (hessian == HessianChoice::kExact ? row.second.exact : row.second.bfgs) = cell.str();

  const double tol = 1e-6 * std::max(1.0, std::abs(info.f_star));
  if (const auto* e = known_exception(name, hessian)) {
    RecordProperty("known_exception", e->reason);
    EXPECT_TRUE(nlp::usable(r.status)) << name << ": " << r.message;
    EXPECT_NEAR(r.objective, e->reached, 1e-6 * std::max(1.0, std::abs(e->reached)))
        << name << " is a documented exception (" << e->reason
        << ") but no longer ends where documented: update kKnownExceptions";
    return;
  }
  EXPECT_TRUE(nlp::succeeded(r.status))
      << name << ": " << nlp::to_string(r.status) << " - " << r.message;
  EXPECT_NEAR(r.objective, info.f_star, tol) << name << " after " << r.iterations << " iterations";
  EXPECT_LE(r.constraint_violation, 1e-6) << name;
  if (info.x_star && !flat_minimum(name)) {
    EXPECT_LT((r.x - *info.x_star).lpNorm<Eigen::Infinity>(), 1e-3) << name;
  }
  if (problem->num_constraints() > 0 && problem->structure().all_constraints_linear()) {
    EXPECT_LE(r.constraint_violation, 1e-8) << name << ": the feasible path left the set";
  }
}

INSTANTIATE_TEST_SUITE_P(All, HsGpsqp,
                         testing::Combine(testing::ValuesIn(problem_names()),
                                          testing::Values(HessianChoice::kExact,
                                                          HessianChoice::kQuasiNewton)),
                         param_name);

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
// optima (and the same documented exception).
TEST(HsGpsqpSparse, EveryProblemOnTheCholmodPath) {
  for (const auto& info : hs::hs_problems()) {
    auto problem = info.build();
    nlp::SolverOptions o;
    o.tolerance = 1e-8;
    o.max_iterations = 500;
    o.backend["linear_solver"] = std::string("sparse");
    const auto r = solvers::make_gpsqp_solver(o)->solve(*problem);
    EXPECT_EQ(r.counters.sparse_linear_algebra, 1.0);
    const auto* e = known_exception(info.name, HessianChoice::kExact);
    const double target = e != nullptr ? e->reached : info.f_star;
    EXPECT_TRUE(nlp::succeeded(r.status)) << info.name << ": " << r.message;
    EXPECT_NEAR(r.objective, target, 1e-6 * std::max(1.0, std::abs(target))) << info.name;
  }
}
