// The Ipopt adapter: solves, statuses, warm starts, budgets and error paths.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ppfc/nlp/nlp.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/solvers/ipopt_solver.hpp"

namespace {

using namespace ppfc;
using nlp::Vector;

// Ipopt's own example, hs071: min x1 x4 (x1 + x2 + x3) + x3
// s.t. x1 x2 x3 x4 >= 25, sum x_i^2 = 40, 1 <= x <= 5. f* = 17.0140172891563.
struct Hs071Objective {
  template <class T>
  T operator()(const Eigen::Matrix<T, 4, 1>& x) const {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
};
struct Hs071Constraints {
  template <class T>
  void operator()(const Eigen::Matrix<T, 4, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x.squaredNorm();
  }
};

std::unique_ptr<nlp::CompositeProblem> hs071() {
  auto p = std::make_unique<nlp::CompositeProblem>();
  p->add_variables(nlp::VariableSet("x", Vector::Constant(4, 1.0), Vector::Constant(4, 5.0),
                                    (Vector(4) << 1, 5, 5, 1).finished()));
  p->add_cost(
      std::make_shared<nlp::AutoDiffCost<4, Hs071Objective>>("f", std::vector<std::string>{"x"}));
  p->add_constraints(std::make_shared<nlp::AutoDiffConstraint<2, 4, Hs071Constraints>>(
      "g", std::vector<std::string>{"x"}, Eigen::Vector2d(25, 40),
      Eigen::Vector2d(nlp::kInfinity, 40)));
  p->finalize();
  return p;
}

constexpr double kHs071Optimum = 17.0140172891563;

TEST(IpoptSolver, SolvesHs071WithExactHessian) {
  auto p = hs071();
  solvers::IpoptSolver solver;
  auto r = solver.solve(*p);
  ASSERT_EQ(r.status, nlp::SolveStatus::kConverged) << r.message;
  EXPECT_NEAR(r.objective, kHs071Optimum, 1e-6 * kHs071Optimum);
  // Ipopt relaxes bounds by bound_relax_factor (1e-8 relative) before solving.
  EXPECT_LT(r.constraint_violation, 1e-7);
  EXPECT_LT(r.kkt_residual, 1e-6);
  EXPECT_GT(r.iterations, 0);
  EXPECT_NEAR(r.x[0], 1.0, 1e-6);
}

TEST(IpoptSolver, SolvesHs071WithLimitedMemory) {
  auto p = hs071();
  nlp::SolverOptions o;
  o.hessian = nlp::HessianChoice::kQuasiNewton;
  auto r = nlp::make_solver("ipopt", o)->solve(*p);
  ASSERT_TRUE(nlp::succeeded(r.status)) << r.message;
  EXPECT_NEAR(r.objective, kHs071Optimum, 1e-6 * kHs071Optimum);
}

TEST(IpoptSolver, WarmStartFromOwnOptimumTakesFewIterations) {
  auto p = hs071();
  solvers::IpoptSolver solver;
  nlp::SolveResult r;
  solver.solve(*p, r, nlp::StartPoint::kProblemInitial);
  ASSERT_EQ(r.status, nlp::SolveStatus::kConverged);
  const int cold = r.iterations;
  solver.solve(*p, r, nlp::StartPoint::kPrimalDual);  // ReOptimizeTNLP path
  ASSERT_TRUE(nlp::succeeded(r.status)) << r.message;
  EXPECT_NEAR(r.objective, kHs071Optimum, 1e-6 * kHs071Optimum);
  EXPECT_LT(r.iterations, cold);
}

TEST(IpoptSolver, IterationCapIsReported) {
  auto p = hs071();
  nlp::SolverOptions o;
  o.max_iterations = 2;
  auto r = nlp::make_solver("ipopt", o)->solve(*p);
  EXPECT_EQ(r.status, nlp::SolveStatus::kMaxIterations) << r.message;
}

TEST(IpoptSolver, BadOptionIsReportedNotIgnored) {
  nlp::SolverOptions o;
  o.backend["mu_strategy"] = std::string("no-such-strategy");
  auto p = hs071();
  const auto solver = nlp::make_solver("ipopt", o);
  // Up front, with Ipopt's own reason (its journal, not the console)...
  const std::string refused = solver->option_problems();
  EXPECT_NE(refused.find("mu_strategy = 'no-such-strategy'"), std::string::npos) << refused;
  EXPECT_NE(refused.find("is not a valid setting"), std::string::npos) << refused;
  // ... and from every solve.
  auto r = solver->solve(*p);
  EXPECT_EQ(r.status, nlp::SolveStatus::kInvalidOption);
  EXPECT_EQ(r.message, refused);
  // Good options: nothing refused.
  nlp::SolverOptions good;
  good.backend["mu_strategy"] = std::string("monotone");
  EXPECT_EQ(nlp::make_solver("ipopt", good)->option_problems(), "");
}

// The text Ipopt prints for one solve of hs071 with options `o` (print_level > 0).
std::string log_of_solve(nlp::SolverOptions o) {
  std::string text;
  o.log = [&](std::string_view t) { text += t; };
  auto p = hs071();
  const auto r = solvers::IpoptSolver(o).solve(*p);
  EXPECT_TRUE(nlp::succeeded(r.status)) << r.message;
  return text;
}

TEST(IpoptSolver, MumpsSettingsForRepeatedSmallSolvesReachIpopt) {
  nlp::SolverOptions o;
  o.print_level = 1;
  o.backend["print_user_options"] = std::string("yes");  // Ipopt lists what it was given
  const std::string text = log_of_solve(o);
  // Ipopt's own defaults would be 1000, 7 and 1 (and absent from the user-set list).
  EXPECT_NE(text.find("mumps_mem_percent = 20"), std::string::npos) << text;
  EXPECT_NE(text.find("mumps_permuting_scaling = 0"), std::string::npos) << text;
  EXPECT_NE(text.find("min_refinement_steps = 0"), std::string::npos) << text;
  // A scenario's backend options still override them.
  o.backend["mumps_mem_percent"] = 1000;
  const std::string overridden = log_of_solve(o);
  EXPECT_NE(overridden.find("mumps_mem_percent = 1000"), std::string::npos) << overridden;
  EXPECT_EQ(overridden.find("mumps_mem_percent = 20"), std::string::npos) << overridden;
}

TEST(IpoptSolver, UnavailableLinearSolverIsRefusedBeforeIpoptSeesIt) {
  nlp::SolverOptions o;
  o.backend["linear_solver"] = std::string("ma97");  // would exit(1) inside Ipopt
  auto p = hs071();
  auto r = nlp::make_solver("ipopt", o)->solve(*p);
  EXPECT_EQ(r.status, nlp::SolveStatus::kInvalidOption);
  EXPECT_NE(r.message.find("ma97"), std::string::npos) << r.message;
}

TEST(IpoptSolver, UnknownSolverNameListsKnownOnes) {
  try {
    nlp::make_solver("cplex");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ipopt"), std::string::npos);
  }
}

// A cost that turns NaN away from the start: the failure must come back as a status.
struct NanAwayFromStart {
  template <class T>
  T operator()(const Eigen::Matrix<T, 1, 1>& x) const {
    using std::sqrt;
    return sqrt(x[0] - 0.5) + (x[0] - 3.0) * (x[0] - 3.0);  // NaN for x < 0.5
  }
};

TEST(IpoptSolver, NanFromCallbackIsAnEvaluationErrorWithTheComponentName) {
  nlp::CompositeProblem p;
  p.add_variables(nlp::VariableSet("x", Vector::Constant(1, -1.0), Vector::Constant(1, 1.0),
                                   Vector::Constant(1, -0.5)));
  p.add_cost(std::make_shared<nlp::AutoDiffCost<1, NanAwayFromStart>>(
      "sqrt_term", std::vector<std::string>{"x"}));
  p.finalize();
  auto r = nlp::make_solver("ipopt")->solve(p);
  EXPECT_FALSE(nlp::succeeded(r.status));
  EXPECT_NE(r.message.find("sqrt_term"), std::string::npos) << r.message;
}

}  // namespace
