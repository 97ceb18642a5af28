// AutoDiffCost, AutoDiffResidual and AutoDiffConstraint against the hand-written
// components computing the same functions: same values, gradients, Jacobians and Hessians
// (to rounding), through a problem whose local orders differ from the global one.
#include <gtest/gtest.h>

#include <memory>

#include "nlp_test_components.hpp"

using namespace ppfc::nlp;
using namespace ppfc::nlp::testing;

namespace {

// The functions of nlp_test_components.hpp, written once as templates (local order
// (b0, b1, b2, a0, a1)).
struct CrossCostFn {
  template <class T>
  T operator()(const Eigen::Matrix<T, 5, 1>& x) const {
    return x[kA0] * x[kB1] + x[kA0] * x[kA0] + x[kB2] * x[kB2] * x[kB2] / 3.0;
  }
};
struct CrossConstraintFn {
  template <class T>
  void operator()(const Eigen::Matrix<T, 5, 1>& x, Eigen::Matrix<T, 2, 1>& g) const {
    g[0] = x[kB2] * x[kA0];
    g[1] = x[kB0] * x[kB0] + x[kA1];
  }
};
struct SampleResidualFn {
  template <class T>
  void operator()(const Eigen::Matrix<T, 5, 1>& x, Eigen::Matrix<T, 3, 1>& r) const {
    r[0] = x[kA0] * x[kB0] - 1.0;
    r[1] = x[kB1] * x[kB1] + x[kA1];
    r[2] = 3.0 * x[kB2];
  }
};
// Elementary functions through ADL (after using std::...).
struct Transcendental {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    using std::cos;
    using std::exp;
    using std::log;
    using std::sin;
    using std::sqrt;
    return sin(x[0]) * exp(x[1]) + log(1.0 + x[0] * x[0]) + sqrt(2.0 + cos(x[1]));
  }
};

const std::vector<std::string> kBA = {"b", "a"};

struct Pair {
  CompositeProblem hand, automatic;
};

std::unique_ptr<Pair> make_pair() {
  auto p = std::make_unique<Pair>();
  add_ab_variables(p->hand);
  p->hand.add_cost(std::make_shared<CrossCost>());
  p->hand.add_cost(std::make_shared<SampleResidual>());
  p->hand.add_constraints(std::make_shared<CrossConstraint>());
  p->hand.finalize();

  add_ab_variables(p->automatic);
  p->automatic.add_cost(std::make_shared<AutoDiffCost<5, CrossCostFn>>("f", kBA));
  p->automatic.add_cost(std::make_shared<AutoDiffResidual<3, 5, SampleResidualFn>>("ls", kBA));
  Eigen::Vector2d lo(-1.0, 1.0), up(2.0, 1.0);
  p->automatic.add_constraints(
      std::make_shared<AutoDiffConstraint<2, 5, CrossConstraintFn>>("c", kBA, lo, up));
  p->automatic.finalize();
  return p;
}

Vector point() {
  Vector x(5);
  x << 0.3, -0.7, 1.1, 0.4, -0.9;
  return x;
}

}  // namespace

TEST(AutoDiff, MatchesHandWrittenComponents) {
  auto p = make_pair();
  const Vector x = point();
  EXPECT_NEAR(p->hand.objective(x), p->automatic.objective(x), 1e-14);
  Vector g1(5), g2(5);
  p->hand.gradient(x, g1);
  p->automatic.gradient(x, g2);
  EXPECT_TRUE(g1.isApprox(g2, 1e-14)) << g1.transpose() << "\n" << g2.transpose();
  Vector c1(2), c2(2);
  p->hand.constraints(x, c1);
  p->automatic.constraints(x, c2);
  EXPECT_TRUE(c1.isApprox(c2, 1e-15));
  EXPECT_TRUE(dense_jacobian(p->hand, x).isApprox(dense_jacobian(p->automatic, x), 1e-14));
  Vector lambda(2);
  lambda << 0.6, -1.3;
  for (HessianMode mode : {HessianMode::kExact, HessianMode::kGaussNewton}) {
    const Matrix h1 = dense_hessian(p->hand, mode, x, 0.7, lambda);
    const Matrix h2 = dense_hessian(p->automatic, mode, x, 0.7, lambda);
    EXPECT_TRUE(h1.isApprox(h2, 1e-14)) << to_string(mode) << "\n" << h1 << "\n\n" << h2;
  }
}

TEST(AutoDiff, DeclaresDenseLowerTrianglesAndPassesTheChecker) {
  auto p = make_pair();
  // The AutoDiff problem's Hessian pattern is the union of dense local blocks: all 15
  // lower-triangle entries of 5 x 5.
  EXPECT_EQ(p->automatic.structure().hessian_exact.nnz(), 15);
  EXPECT_EQ(p->automatic.structure().jacobian.nnz(), 10);
  const auto report = check_derivatives(p->automatic, point());
  EXPECT_TRUE(report.passed());
}

TEST(AutoDiff, CostWithTranscendentalFunctions) {
  AutoDiffCost<2, Transcendental> cost("t", {"x"});
  CompositeProblem p;
  p.add_variables(VariableSet("x", 2));
  auto term = std::make_shared<AutoDiffCost<2, Transcendental>>("t", std::vector<std::string>{"x"});
  p.add_cost(term);
  p.finalize();
  Vector x(2);
  x << 0.4, -0.3;
  const double a = x[0], b = x[1];
  Vector grad(2);
  p.gradient(x, grad);
  const double s = std::sqrt(2.0 + std::cos(b));
  EXPECT_NEAR(grad[0], std::cos(a) * std::exp(b) + 2 * a / (1 + a * a), 1e-14);
  EXPECT_NEAR(grad[1], std::sin(a) * std::exp(b) - std::sin(b) / (2 * s), 1e-14);
  const Matrix h = dense_hessian(p, HessianMode::kExact, x, 1.0, Vector(0));
  EXPECT_NEAR(h(0, 0), -std::sin(a) * std::exp(b) + (2 - 2 * a * a) / ((1 + a * a) * (1 + a * a)),
              1e-13);
  EXPECT_NEAR(h(1, 0), std::cos(a) * std::exp(b), 1e-14);
  EXPECT_NEAR(h(0, 1), h(1, 0), 0.0);
  const double d2 = -std::cos(b) / (2 * s) - std::sin(b) * std::sin(b) / (4 * s * s * s);
  EXPECT_NEAR(h(1, 1), std::sin(a) * std::exp(b) + d2, 1e-13);
}

namespace {
struct Affine {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& g) const {
    g[0] = 2.0 * x[0] - x[1] + 1.0;
  }
};
}  // namespace

TEST(AutoDiff, LinearConstraintHasNoHessianAndIsFlagged) {
  CompositeProblem p;
  p.add_variables(VariableSet("x", 2));
  Eigen::Matrix<double, 1, 1> lo, up;
  lo << 0.0;
  up << kInfinity;
  p.add_constraints(std::make_shared<AutoDiffConstraint<1, 2, Affine>>(
      "lin", std::vector<std::string>{"x"}, lo, up, Affine{}, /*linear=*/true));
  p.finalize();
  EXPECT_TRUE(p.structure().all_constraints_linear());
  EXPECT_TRUE(p.structure().has_exact_hessian);
  EXPECT_EQ(p.structure().hessian_exact.nnz(), 0);
  const Matrix j = dense_jacobian(p, Vector::Zero(2));
  EXPECT_EQ(j(0, 0), 2.0);
  EXPECT_EQ(j(0, 1), -1.0);
}

namespace {

// Every elementary function autodiff.hpp documents, in the cost, the residual and the
// constraint (so in the nested Hessian type too), at a point where each is smooth.
struct EveryFunction {
  template <class T>
  T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cos, std::cosh, std::exp,
        std::log, std::pow, std::sin, std::sinh, std::sqrt, std::tan, std::tanh;
    const T a = x[0], b = x[1];
    return pow(a, 2.5) + pow(a, 2) + sqrt(a) * exp(b) + log(a) * sin(b) + cos(a) * tan(b) +
           asin(0.5 * b) + acos(0.25 * a) + atan(a * b) + atan2(a, b) + sinh(b) * cosh(a) +
           tanh(a - b) + abs(a - 2.0 * b) + a / b;
  }
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, Eigen::Matrix<T, 1, 1>& r) const {
    r[0] = (*this)(x);
  }
};

}  // namespace

TEST(AutoDiff, EveryDocumentedFunctionCompilesAndIsExact) {
  for (int variant = 0; variant < 3; ++variant) {
    CompositeProblem p;
    p.add_variables(VariableSet("x", Vector::Constant(2, -kInfinity),
                                Vector::Constant(2, kInfinity), Eigen::Vector2d(1.3, 0.7)));
    if (variant == 0)
      p.add_cost(
          std::make_shared<AutoDiffCost<2, EveryFunction>>("f", std::vector<std::string>{"x"}));
    if (variant == 1) {
      p.add_cost(std::make_shared<AutoDiffResidual<1, 2, EveryFunction>>(
          "r", std::vector<std::string>{"x"}));
    }
    if (variant == 2) {
      p.add_constraints(std::make_shared<AutoDiffConstraint<1, 2, EveryFunction>>(
          "g", std::vector<std::string>{"x"}, Eigen::Matrix<double, 1, 1>(0.0),
          Eigen::Matrix<double, 1, 1>(kInfinity)));
    }
    p.finalize();
    const DerivativeReport report = check_derivatives(p, Eigen::Vector2d(1.3, 0.7));
    EXPECT_TRUE(report.passed()) << "variant " << variant << ", worst " << report.max_rel_error();
  }
  // The value, against plain doubles.
  const Eigen::Vector2d x(1.3, 0.7);
  const double a = x[0], b = x[1];
  const double f = std::pow(a, 2.5) + a * a + std::sqrt(a) * std::exp(b) +
                   std::log(a) * std::sin(b) + std::cos(a) * std::tan(b) + std::asin(0.5 * b) +
                   std::acos(0.25 * a) + std::atan(a * b) + std::atan2(a, b) +
                   std::sinh(b) * std::cosh(a) + std::tanh(a - b) + std::abs(a - 2.0 * b) + a / b;
  EXPECT_NEAR(EveryFunction{}(x), f, 1e-13);
}
