// Opti: variables, parameters changed between solves without rebuilding, the four kinds
// of constraints, least squares recognised (Gauss-Newton offered), both solvers,
// composition with a hand-written component, and a movable problem.
#include <gtest/gtest.h>

#include <memory>

#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/opti.hpp"
#include "ppfc/testing/banded_opti.hpp"

using namespace ppfc::nlp;

namespace {

// A hand-written cost (x0 - 3)^2 on the set it names.
class HandCost final : public CostTerm {
 public:
  explicit HandCost(std::string set) : CostTerm("hand", {std::move(set)}) {}
  double value(const ConstVectorRef& x) override { return (x[0] - 3) * (x[0] - 3); }
  void gradient(const ConstVectorRef& x, VectorRef g) override {
    g.setZero();
    g[0] = 2 * (x[0] - 3);
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = local_size();
    p.add(0, 0);
    return p;
  }
  void hessian_values(const ConstVectorRef&, double factor, VectorRef v) override {
    v[0] = 2 * factor;
  }
};

}  // namespace

TEST(Opti, ParametersChangeBetweenSolvesWithoutRebuilding) {
  // min (x - p)^2 + (y - 2 p)^2  s.t. x + y <= 1: the bound binds for p = 1 (x = 0, y = 1)
  // and not for p = 0.1 (x = 0.1, y = 0.2).
  Opti opti;
  const Expr x = opti.scalar_variable("x"), y = opti.scalar_variable("y");
  const Expr p = opti.scalar_parameter("p", 1.0);
  opti.minimize(square(x - p) + square(y - 2.0 * p));
  opti.subject_to(x + y <= 1.0);
  for (const char* solver : {"ipopt", "gpsqp"}) {
    opti.set_value(p, 1.0);
    const CompositeProblem* before = &opti.problem();
    SolveResult r = opti.solve(solver);
    ASSERT_TRUE(succeeded(r.status)) << solver << ": " << r.message;
    EXPECT_NEAR(r.x[0], 0.0, 1e-6) << solver;
    EXPECT_NEAR(r.x[1], 1.0, 1e-6) << solver;
    EXPECT_NEAR(r.lambda[0], 2.0, 1e-5) << solver;  // grad f + lambda grad g = 0
    opti.set_value(p, 0.1);
    r = opti.solve(solver);
    ASSERT_TRUE(succeeded(r.status)) << solver << ": " << r.message;
    EXPECT_EQ(&opti.problem(), before);
    EXPECT_NEAR(opti.value(x, r.x), 0.1, 1e-6) << solver;
    EXPECT_NEAR(opti.value(y, r.x), 0.2, 1e-6) << solver;
    EXPECT_NEAR(opti.value(x + y - 1.0, r.x), -0.7, 1e-6) << solver;
  }
}

TEST(Opti, RecognisesLeastSquaresAndOffersGaussNewton) {
  // Rosenbrock as residuals 1 - x and 10 (y - x^2), plus a non-square term.
  Opti opti;
  const ExprVector z = opti.variable("z", 2, -kInfinity, kInfinity, Eigen::Vector2d(-1.2, 1.0));
  opti.minimize(square(1.0 - z[0]) + 100.0 * square(z[1] - square(z[0])) + 0.0 * z[0]);
  CompositeProblem& p = opti.problem();
  ASSERT_EQ(p.costs().size(), 1u);
  auto* lsq = dynamic_cast<LeastSquaresTerm*>(p.costs()[0].get());
  ASSERT_NE(lsq, nullptr);
  EXPECT_EQ(lsq->residual_size(), 2);
  EXPECT_TRUE(p.structure().has_gauss_newton_hessian);
  EXPECT_TRUE(p.structure().has_exact_hessian);
  EXPECT_TRUE(check_derivatives(p, Eigen::Vector2d(0.3, -0.4)).passed());
  for (const char* solver : {"ipopt", "gpsqp"}) {
    SolverOptions o;
    o.hessian = HessianChoice::kGaussNewton;
    const SolveResult r = opti.solve(solver, o);
    ASSERT_TRUE(succeeded(r.status)) << solver << ": " << r.message;
    EXPECT_NEAR(r.x[0], 1.0, 1e-6) << solver;
    EXPECT_NEAR(r.x[1], 1.0, 1e-6) << solver;
  }
  // A negative-weight square and a mixed objective: one residual term, one plain cost.
  Opti mixed;
  const ExprVector w = mixed.variable("w", 2);
  mixed.minimize(square(w[0]) - 0.5 * square(w[1]) + sin(w[1]));
  CompositeProblem q = mixed.build();
  EXPECT_EQ(q.costs().size(), 2u);
  EXPECT_NEAR(q.objective(Eigen::Vector2d(0.5, 0.4)), 0.25 - 0.08 + std::sin(0.4), 1e-15);
}

TEST(Opti, FourKindsOfConstraintsAndTheirBounds) {
  Opti opti;
  const ExprVector x = opti.variable("x", 3, -10.0, 10.0);
  opti.subject_to(x[0] + x[1] <= 4.0);
  opti.subject_to(x[1] * x[2] >= -1.0);
  opti.subject_to(x[0] * x[0] == 2.0);
  opti.subject_to((-1.0 <= x[2] - x[0]) <= 1.0);
  opti.subject_to(0.0, x, 5.0);
  EXPECT_THROW(opti.subject_to(ExprConstraint{x[0], 2.0, 1.0}), ProblemError);
  CompositeProblem p = opti.build();
  const ProblemStructure& s = p.structure();
  ASSERT_EQ(s.num_constraints, 7);
  // Linear rows first, in order: x0 + x1, x2 - x0, x0, x1, x2; then x1 x2, x0^2.
  const Vector lo = (Vector(7) << -kInfinity, -1, 0, 0, 0, -1, 2).finished();
  const Vector hi = (Vector(7) << 4, 1, 5, 5, 5, kInfinity, 2).finished();
  EXPECT_EQ(s.g_lower, lo);
  EXPECT_EQ(s.g_upper, hi);
  EXPECT_EQ(std::count(s.linear_constraint.begin(), s.linear_constraint.end(), true), 5);
  EXPECT_EQ(s.x_lower, Vector::Constant(3, -10.0));
}

TEST(Opti, ComposesWithHandWrittenComponentsAndMoves) {
  // min (x0 - 3)^2 [hand-written] + (x1 - x0)^2 [expression]  s.t.  x0 + x1 <= 2:
  // x0 = 3 - lambda, x1 = 3 - 1.5 lambda, lambda = 1.6.
  Opti opti;
  const ExprVector x = opti.variable("x", 2);
  opti.minimize(square(x[1] - x[0]));
  opti.subject_to(x[0] + x[1] <= 2.0);
  CompositeProblem composite;
  opti.add_to(composite);
  composite.add_cost(std::make_shared<HandCost>("x"));
  composite.finalize();
  CompositeProblem moved = std::move(composite);
  EXPECT_TRUE(check_derivatives(moved, Eigen::Vector2d(0.4, -0.3)).passed());
  for (const char* solver : {"ipopt", "gpsqp"}) {
    const SolveResult r = make_solver(solver)->solve(moved);
    ASSERT_TRUE(succeeded(r.status)) << solver << ": " << r.message;
    EXPECT_NEAR(r.x[0], 1.4, 1e-6) << solver;
    EXPECT_NEAR(r.x[1], 0.6, 1e-6) << solver;
    EXPECT_NEAR(r.objective, 3.2, 1e-6) << solver;
  }
}

TEST(Opti, RefusesBadInputWithClearErrors) {
  Opti opti;
  const ExprVector x = opti.variable("x", 2);
  EXPECT_THROW(opti.variable("x", 1), ProblemError);
  EXPECT_THROW(opti.variable("y", Vector::Zero(2), Vector::Zero(1), Vector::Zero(2)), ProblemError);
  EXPECT_THROW(opti.set_value(x[0], 1.0), std::invalid_argument);  // not a parameter
  EXPECT_THROW(opti.set_initial(x[0] + 1.0, 1.0), std::invalid_argument);
  opti.minimize(square(x[0]));
  opti.problem();
  EXPECT_THROW(opti.subject_to(x[0] <= 1.0), std::logic_error);
  EXPECT_THROW(opti.value(x[0], Vector::Zero(3)), std::invalid_argument);
  opti.set_initial(x, Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(opti.problem().structure().x_initial, Eigen::Vector2d(1.0, 2.0));
}

// 1000 variables, banded: the Hessian's structural nonzeros are counted exactly and the
// tapes grow linearly with n.
TEST(Opti, BandedProblemHasExactSparsityAndLinearTapes) {
  std::size_t instructions[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const Index n = 1000 * (k + 1);
    Opti opti;
    ppfc::testing::banded_model(opti, n);
    CompositeProblem& p = opti.problem();
    EXPECT_EQ(p.structure().hessian_exact.nnz(), ppfc::testing::banded_hessian_nnz(n));
    EXPECT_EQ(p.structure().jacobian.nnz(), 3 * (n - 2));
    for (const auto& c : p.costs()) {
      if (auto* e = dynamic_cast<ExpressionResidual*>(c.get())) instructions[k] += e->tape_size();
    }
    for (const auto& c : p.constraint_sets()) {
      if (auto* e = dynamic_cast<ExpressionConstraints*>(c.get()))
        instructions[k] += e->tape_size();
    }
  }
  ASSERT_GT(instructions[0], 0u);
  // O(n): doubling n doubles the tapes (to within the constant part).
  EXPECT_NEAR(static_cast<double>(instructions[1]) / static_cast<double>(instructions[0]), 2.0,
              0.01);
  // Derivatives (at n = 100: the finite-difference Hessian is dense work).
  Opti opti;
  ppfc::testing::banded_model(opti, 100);
  EXPECT_TRUE(check_derivatives(opti.problem(), Vector::Constant(100, 0.3)).passed());
}

// SolverOptions::log receives the solvers' logs; nothing goes to stdout.
TEST(Opti, SolverLogsGoToTheCallback) {
  Opti opti;
  const ExprVector x = opti.variable("x", 2, -5.0, 5.0);
  opti.minimize(square(x[0] - 1.0) + square(x[1] - x[0] * x[0]));
  opti.subject_to(x[0] + x[1] <= 1.5);
  for (const char* solver : {"ipopt", "gpsqp"}) {
    std::string log;
    SolverOptions o;
    o.print_level = 5;
    o.log = [&log](std::string_view text) { log += text; };
    ::testing::internal::CaptureStdout();
    const SolveResult r = opti.solve(solver, o);
    const std::string out = ::testing::internal::GetCapturedStdout();
    EXPECT_TRUE(succeeded(r.status)) << solver;
    EXPECT_EQ(out, "") << solver;
    EXPECT_NE(log.find(solver == std::string("ipopt") ? "iter" : "gpsqp"), std::string::npos)
        << solver << " logged: " << log.substr(0, 200);
  }
}
