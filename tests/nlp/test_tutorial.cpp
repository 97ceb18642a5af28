// A tutorial: how to write an optimisation problem with ppfc's NLP layer.
//
// The layer follows ifopt's idea: a problem is assembled from named pieces.
//   * VariableSet   a named block of variables with bounds and a starting value;
//   * ConstraintSet a block of rows  lower <= g(x_local) <= upper;
//   * CostTerm      a scalar term summed into the objective.
// A constraint set or cost term names the variable sets it depends on and only ever
// sees their concatenation ("local" coordinates); CompositeProblem maps local to global
// indices once, in finalize(), and then evaluates without allocating.
//
// The example is ifopt's:
//
//     min  -(x1 - 2)^2
//     s.t. x0^2 + x1 = 1,   -1 <= x0 <= 1,
//
// whose solution is x = (1, 0) with f = -4. It is written three ways: by hand, with
// automatic derivatives, and as a least-squares term.
#include <gtest/gtest.h>

#include <memory>
#include <sstream>

#include "ppfc/nlp/nlp.hpp"

namespace nlp = ppfc::nlp;
using nlp::ConstVectorRef;
using nlp::Index;
using nlp::SparsityPattern;
using nlp::Vector;
using nlp::VectorRef;

namespace {

// --- 1. The pieces, with hand-written derivatives ---------------------------------------

// The variables: one set "x" of two, x0 in [-1, 1], x1 free, starting at (3.5, 1.5).
nlp::VariableSet example_variables() {
  Vector lower(2), upper(2), start(2);
  lower << -1.0, -nlp::kInfinity;
  upper << 1.0, nlp::kInfinity;
  start << 3.5, 1.5;  // a start outside the bounds is allowed; a solver will project it
  return nlp::VariableSet("x", lower, upper, start);
}

// The constraint x0^2 + x1 = 1: one row, depending on "x".
class ExConstraint : public nlp::ConstraintSet {
 public:
  ExConstraint() : ConstraintSet("circle", /*rows=*/1, /*dependencies=*/{"x"}) {}

  // Bounds of the rows; equal bounds make an equality.
  void bounds(VectorRef lower, VectorRef upper) const override {
    lower[0] = 1.0;
    upper[0] = 1.0;
  }
  void evaluate(const ConstVectorRef& x, VectorRef g) override { g[0] = x[0] * x[0] + x[1]; }

  // The Jacobian's structure is declared once (rows() x local_size()); its values are
  // then written in the same order.
  SparsityPattern jacobian_sparsity() const override { return SparsityPattern::dense(1, 2); }
  void jacobian_values(const ConstVectorRef& x, VectorRef values) override {
    values[0] = 2.0 * x[0];  // d g / d x0
    values[1] = 1.0;         // d g / d x1
  }

  // The Hessian of lambda^T g: lower triangle only. Its one nonzero is (0, 0).
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = 2;
    p.add(0, 0);
    return p;
  }
  void hessian_values(const ConstVectorRef&, const ConstVectorRef& lambda,
                      VectorRef values) override {
    values[0] = 2.0 * lambda[0];
  }
};

// The cost -(x1 - 2)^2.
class ExCost : public nlp::CostTerm {
 public:
  ExCost() : CostTerm("cost", {"x"}) {}
  double value(const ConstVectorRef& x) override { return -(x[1] - 2.0) * (x[1] - 2.0); }
  void gradient(const ConstVectorRef& x, VectorRef grad) override {  // writes, not adds
    grad[0] = 0.0;
    grad[1] = -2.0 * (x[1] - 2.0);
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = 2;
    p.add(1, 1);
    return p;
  }
  // `factor` is the objective's weight in the Lagrangian (Ipopt's obj_factor).
  void hessian_values(const ConstVectorRef&, double factor, VectorRef values) override {
    values[0] = -2.0 * factor;
  }
};

// --- 2. The same pieces with automatic derivatives ---------------------------------------
// Written once as templates over the scalar type; gradient, Jacobian and Hessian follow.

struct CircleFunction {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = x[0] * x[0] + x[1];
  }
};

struct CostFunction {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    return -(x[1] - 2.0) * (x[1] - 2.0);
  }
};

// --- 3. The cost as a least-squares term ----------------------------------------------------
// f = weight * sum_i r_i^2 with r = x1 - 2 and weight -1 is not allowed (weights are >= 0),
// so here the least-squares form is shown on the positive term (x1 - 2)^2 instead.
class Offset : public nlp::LeastSquaresTerm {
 public:
  Offset() : LeastSquaresTerm("offset", /*residual_size=*/1, {"x"}) {}
  bool is_affine() const override { return true; }  // exact Hessian = 2 J^T W J
  void residual(const ConstVectorRef& x, VectorRef r) override { r[0] = x[1] - 2.0; }
  SparsityPattern residual_jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = 1;
    p.cols = 2;
    p.add(0, 1);
    return p;
  }
  void residual_jacobian_values(const ConstVectorRef&, VectorRef values) override {
    values[0] = 1.0;
  }
};

}  // namespace

// Building a problem: add variables, constraints and costs, then finalize().
TEST(Tutorial, BuildAndEvaluateAHandWrittenProblem) {
  nlp::CompositeProblem problem;
  problem.add_variables(example_variables());
  problem.add_constraints(std::make_shared<ExConstraint>());
  problem.add_cost(std::make_shared<ExCost>());
  problem.finalize();  // structure frozen; errors in the description are thrown here

  // The structure a solver reads: sizes, bounds, start, patterns.
  const nlp::ProblemStructure& s = problem.structure();
  EXPECT_EQ(s.num_variables, 2);
  EXPECT_EQ(s.num_constraints, 1);
  EXPECT_EQ(s.g_lower[0], 1.0);
  EXPECT_EQ(s.g_upper[0], 1.0);
  EXPECT_EQ(s.jacobian.nnz(), 2);
  EXPECT_TRUE(s.has_exact_hessian);
  EXPECT_EQ(s.hessian_exact.nnz(), 2);  // (0,0) from the constraint, (1,1) from the cost
  EXPECT_EQ(problem.variable_name(1), "x[1]");
  EXPECT_EQ(problem.constraint_name(0), "circle[0]");

  // Evaluation fills caller-owned arrays.
  Vector x(2), g(1), grad(2), jac(2);
  x << 1.0, 0.0;  // the solution
  EXPECT_DOUBLE_EQ(problem.objective(x), -4.0);
  problem.constraints(x, g);
  EXPECT_DOUBLE_EQ(g[0], 1.0);

  // KKT conditions at the solution (sign conventions of problem.hpp):
  //   grad f + J^T lambda - z_lower + z_upper = 0,  z >= 0.
  // grad f = (0, 4) and J = (2, 1); the bound x0 <= 1 is active, so lambda = -4 from the
  // second component and z_upper[0] = 8 from the first.
  problem.gradient(x, grad);
  problem.jacobian_values(x, jac);
  const double lambda = -4.0, z_upper0 = 8.0;
  EXPECT_NEAR(grad[0] + jac[0] * lambda + z_upper0, 0.0, 1e-14);
  EXPECT_NEAR(grad[1] + jac[1] * lambda, 0.0, 1e-14);
  EXPECT_EQ(x[0], s.x_upper[0]);
}

// The derivative checker compares every derivative with central differences and
// reports per block; run it on every new problem.
TEST(Tutorial, CheckTheDerivatives) {
  nlp::CompositeProblem problem;
  problem.add_variables(example_variables());
  problem.add_constraints(std::make_shared<ExConstraint>());
  problem.add_cost(std::make_shared<ExCost>());
  problem.finalize();

  const nlp::DerivativeReport report =
      nlp::check_derivatives(problem, problem.structure().x_initial);
  std::ostringstream table;
  report.print(table);  // one row per block: gradient, jacobian:circle, hessian:exact
  EXPECT_TRUE(report.passed()) << table.str();
  ASSERT_EQ(report.blocks.size(), 3u);
  EXPECT_EQ(report.blocks[0].block, "gradient");
  EXPECT_EQ(report.blocks[1].block, "jacobian:circle");
  EXPECT_EQ(report.blocks[2].block, "hessian:exact");
}

// The same problem with automatic derivatives gives the same numbers.
TEST(Tutorial, AutomaticDerivativesGiveTheSameProblem) {
  nlp::CompositeProblem by_hand, automatic;
  by_hand.add_variables(example_variables());
  by_hand.add_constraints(std::make_shared<ExConstraint>());
  by_hand.add_cost(std::make_shared<ExCost>());
  by_hand.finalize();

  automatic.add_variables(example_variables());
  Eigen::Matrix<double, 1, 1> one;
  one << 1.0;
  automatic.add_constraints(std::make_shared<nlp::AutoDiffConstraint<1, 2, CircleFunction>>(
      "circle", std::vector<std::string>{"x"}, one, one));
  automatic.add_cost(
      std::make_shared<nlp::AutoDiffCost<2, CostFunction>>("cost", std::vector<std::string>{"x"}));
  automatic.finalize();

  Vector x(2), lambda(1);
  x << 0.3, -1.7;
  lambda << 0.8;
  EXPECT_DOUBLE_EQ(by_hand.objective(x), automatic.objective(x));
  Vector g1(2), g2(2);
  by_hand.gradient(x, g1);
  automatic.gradient(x, g2);
  EXPECT_TRUE(g1.isApprox(g2, 1e-14));
  // Patterns may differ (AutoDiff declares dense blocks); compare dense matrices.
  auto dense = [&](nlp::CompositeProblem& p) {
    const auto& hp = p.structure().hessian_exact;
    Vector v(hp.nnz());
    p.hessian_values(nlp::HessianMode::kExact, x, 1.0, lambda, v);
    nlp::Matrix m;
    nlp::scatter_to_dense(hp, {v.data(), static_cast<std::size_t>(v.size())}, m, true);
    return m;
  };
  EXPECT_TRUE(dense(by_hand).isApprox(dense(automatic), 1e-14));
}

// Least-squares terms assemble value, gradient and (Gauss-Newton) Hessian from the
// residual and its Jacobian; terms can be weighted and switched off.
TEST(Tutorial, LeastSquaresTermsAndSwitchingTermsOff) {
  nlp::CompositeProblem problem;
  problem.add_variables(example_variables());
  problem.add_constraints(std::make_shared<ExConstraint>());
  auto offset = std::make_shared<Offset>();
  offset->set_weight(3.0);  // f = 3 (x1 - 2)^2
  problem.add_cost(offset);
  problem.add_cost(std::make_shared<ExCost>());  // -(x1 - 2)^2
  problem.finalize();

  Vector x(2);
  x << 0.5, 0.0;
  EXPECT_DOUBLE_EQ(problem.objective(x), 3.0 * 4.0 - 4.0);
  // The structure stays; only the values change.
  problem.cost("offset").set_active(false);
  EXPECT_DOUBLE_EQ(problem.objective(x), -4.0);
  EXPECT_TRUE(problem.structure().has_gauss_newton_hessian);
}
