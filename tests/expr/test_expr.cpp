// The expression graph and its tapes: simplification, merging of identical
// subexpressions, values against an independent double evaluation, derivatives of every
// elementary function against finite differences, and exact structural sparsity.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <utility>

#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/expr_tape.hpp"
#include "ppfc/nlp/opti.hpp"
#include "random_expr.hpp"

using namespace ppfc::nlp;

namespace {

Vector random_point(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  Vector x(n);
  for (int i = 0; i < n; ++i) x[i] = u(rng);
  return x;
}

double eval(const Expr& e, const Vector& x) {
  Tape t({e}, static_cast<int>(x.size()), 0, 0);
  double out = 0;
  t.evaluate(x.data(), nullptr, nullptr, &out);
  return out;
}

}  // namespace

TEST(Expr, SimplifiesWhatIsStructurallyKnown) {
  const Expr x = Expr::variable(0), y = Expr::variable(1);
  EXPECT_TRUE((x * 0.0).is_zero());
  EXPECT_TRUE((x - x).is_zero());
  EXPECT_TRUE((0.0 * sin(y) + 0.0).is_zero());
  EXPECT_TRUE((x * 1.0).same(x));
  EXPECT_TRUE((x + 0.0).same(x));
  EXPECT_EQ(pow(x, 2.0).op(), ExprOp::kSquare);
  EXPECT_TRUE(pow(x, 1.0).same(x));
  EXPECT_TRUE((-(-x)).same(x));
  EXPECT_DOUBLE_EQ((Expr(2.0) * 3.0 + 1.0).constant_value(), 7.0);
  EXPECT_DOUBLE_EQ(sin(Expr(0.5)).constant_value(), std::sin(0.5));
  // Constants gather in front: 2 * (3 * x) is one multiplication.
  const Expr e = 2.0 * (3.0 * x);
  ASSERT_EQ(e.op(), ExprOp::kMul);
  EXPECT_DOUBLE_EQ(e.a().constant_value(), 6.0);
  EXPECT_THROW(x.constant_value(), std::logic_error);
  EXPECT_EQ(to_string(x * sin(y)), "(x0 * sin(x1))");
}

TEST(Expr, ComparisonsBuildConstraints) {
  const Expr x = Expr::variable(0);
  const ExprConstraint a = x <= 3.0, b = 1.0 <= x, c = x == 2.0, d = (1.0 <= x) <= 3.0;
  EXPECT_EQ(a.upper, 3.0);
  EXPECT_EQ(a.lower, -kInfinity);
  EXPECT_EQ(b.lower, 1.0);
  EXPECT_EQ(b.upper, kInfinity);
  EXPECT_EQ(c.lower, 2.0);
  EXPECT_EQ(c.upper, 2.0);
  EXPECT_EQ(d.lower, 1.0);
  EXPECT_EQ(d.upper, 3.0);
  EXPECT_THROW((void)((x <= 3.0) <= 4.0), std::invalid_argument);
  const ExprConstraint e = x * x >= x;  // x^2 - x >= 0
  EXPECT_EQ(e.lower, 0.0);
  EXPECT_DOUBLE_EQ(eval(e.g, Vector::Constant(1, 3.0)), 6.0);
}

TEST(Expr, TapeMergesIdenticalSubexpressions) {
  const Expr x = Expr::variable(0), y = Expr::variable(1);
  // Built twice, as separate nodes: one sin, one cos, one multiplication each once.
  const Expr a = sin(x) * cos(y), b = sin(x) * cos(y);
  EXPECT_FALSE(a.same(b));
  Tape t({a + b, a}, 2, 0, 0);
  EXPECT_EQ(t.instructions(), 4u);  // sin, cos, *, +
  const Vector v = Vector::Constant(2, 0.7);
  double out[2];
  t.evaluate(v.data(), nullptr, nullptr, out);
  EXPECT_DOUBLE_EQ(out[1], std::sin(0.7) * std::cos(0.7));
  EXPECT_DOUBLE_EQ(out[0], 2 * out[1]);
  EXPECT_THROW(Tape({Expr::variable(3)}, 2, 0, 0), std::invalid_argument);
}

TEST(Expr, TapeValuesMatchAnIndependentEvaluation) {
  for (int k = 0; k < test::kFunctions; ++k) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      test::RandomExpressions gen(4, seed * 31 + static_cast<unsigned>(k));
      const test::Pair p = gen.apply(k, 2);
      const Vector x = random_point(4, seed);
      EXPECT_NEAR(eval(p.e, x), p.f(x), 1e-12 * std::max(1.0, std::abs(p.f(x))))
          << "function " << k << ": " << p.e;
    }
  }
}

TEST(Expr, EigenMatricesOfExpressions) {
  ExprVector x(3);
  for (int i = 0; i < 3; ++i) x[i] = Expr::variable(i);
  Eigen::Matrix3d a;
  a << 1, 2, 0, 0, 1, 3, 4, 0, 1;
  const ExprVector ax = a.cast<Expr>() * x;
  const Expr q = x.dot(ax);  // x^T A x
  const Vector v(Eigen::Vector3d(0.3, -1.2, 2.0));
  EXPECT_NEAR(eval(q, v), v.dot(a * v), 1e-12);
  EXPECT_NEAR(eval(x.sum(), v), v.sum(), 1e-15);
  EXPECT_NEAR(eval(sumsqr(x), v), v.squaredNorm(), 1e-15);
  EXPECT_NEAR(eval(dot(x, x), v), v.squaredNorm(), 1e-15);
  // a x, with the structure of a: 7 products, no products with zero.
  EXPECT_EQ(gradient(ax[0]).index, (std::vector<int>{0, 1}));
  EXPECT_EQ(gradient(ax[2]).index, (std::vector<int>{0, 2}));
}

// Derivatives of every elementary function, composed at random, against central finite
// differences: objective gradient, Jacobian and the Hessian of the Lagrangian.
TEST(ExprDerivatives, EveryElementaryFunctionPassesTheChecker) {
  for (int k = 0; k < test::kFunctions; ++k) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      test::RandomExpressions gen(4, 1000 * seed + static_cast<unsigned>(k));
      Opti opti;
      opti.variable("x", 4);
      opti.set_recognize_least_squares(false);
      opti.minimize(gen.apply(k, 2).e + gen.apply(k, 1).e);
      opti.subject_to(gen.apply(k, 2).e <= 1.0);
      opti.subject_to(0.0 <= gen.apply(k, 1).e * gen.apply(k, 1).e);
      CompositeProblem problem = opti.build();
      const Vector x = random_point(4, seed + 7);
      const DerivativeReport report = check_derivatives(problem, x);
      EXPECT_TRUE(report.passed())
          << "function " << k << " seed " << seed << ", worst " << report.max_rel_error();
    }
  }
}

TEST(ExprSparsity, ExactForAKnownProblem) {
  Opti opti;
  const ExprVector x = opti.variable("x", 5);
  // f: x0 x1 (Hessian (1,0)), sin(x2) ((2,2)), x3 linear, x4 - x4 cancels.
  opti.set_recognize_least_squares(false);
  opti.minimize(x[0] * x[1] + sin(x[2]) + x[3] + x[4] - x[4]);
  opti.subject_to(x[0] + 2.0 * x[4] == 1.0);   // linear
  opti.subject_to(x[1] * x[2] + x[3] >= 0.0);  // Hessian (2,1)
  CompositeProblem p = opti.build();
  const ProblemStructure& s = p.structure();
  ASSERT_EQ(s.num_constraints, 2);
  std::set<std::pair<int, int>> jac, hess;
  for (Index k = 0; k < s.jacobian.nnz(); ++k) jac.emplace(s.jacobian.row[k], s.jacobian.col[k]);
  for (Index k = 0; k < s.hessian_exact.nnz(); ++k) {
    hess.emplace(s.hessian_exact.row[k], s.hessian_exact.col[k]);
  }
  // Linear rows come first.
  EXPECT_EQ(jac, (std::set<std::pair<int, int>>{{0, 0}, {0, 4}, {1, 1}, {1, 2}, {1, 3}}));
  EXPECT_EQ(hess, (std::set<std::pair<int, int>>{{1, 0}, {2, 2}, {2, 1}}));
  EXPECT_TRUE(s.linear_constraint[0]);
  EXPECT_FALSE(s.linear_constraint[1]);
}

// On random expressions the structural pattern is the numerical one: every entry is
// nonzero at a random point, and finite differences find nothing outside it.
TEST(ExprSparsity, StructuralPatternIsTheNumericalOne) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    test::RandomExpressions gen(6, seed, /*smooth=*/true);
    std::vector<Expr> rows;
    for (int i = 0; i < 3; ++i) rows.push_back(gen.make(2).e);
    const SparseHessian h = lagrangian_hessian(rows);
    const Vector x = random_point(6, seed);
    const Vector w = Vector::Constant(3, 0.7);
    Tape t(h.value, 6, 0, 3);
    Vector values(static_cast<Index>(h.value.size()));
    t.evaluate(x.data(), nullptr, w.data(), values.data());
    for (Index k = 0; k < values.size(); ++k) EXPECT_NE(values[k], 0.0) << "seed " << seed;
    // Finite differences of the Lagrangian's gradient.
    std::vector<Expr> terms;
    for (int i = 0; i < 3; ++i) terms.push_back(0.7 * rows[static_cast<std::size_t>(i)]);
    const SparseGradient g = gradient(sum(terms));
    std::vector<Expr> dense(6, Expr(0.0));
    for (std::size_t k = 0; k < g.index.size(); ++k)
      dense[static_cast<std::size_t>(g.index[k])] = g.value[k];
    Tape tg(dense, 6, 0, 0);
    std::set<std::pair<int, int>> pattern;
    for (std::size_t k = 0; k < h.row.size(); ++k) pattern.emplace(h.row[k], h.col[k]);
    for (int c = 0; c < 6; ++c) {
      Vector xp = x, xm = x, gp(6), gm(6);
      xp[c] += 1e-6;
      xm[c] -= 1e-6;
      tg.evaluate(xp.data(), nullptr, nullptr, gp.data());
      tg.evaluate(xm.data(), nullptr, nullptr, gm.data());
      for (int r = c; r < 6; ++r) {
        if (std::abs(gp[r] - gm[r]) > 1e-9) {
          EXPECT_TRUE(pattern.count({r, c})) << "seed " << seed << " (" << r << "," << c << ")";
        }
      }
    }
  }
}
