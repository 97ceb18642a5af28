// External function nodes (ppfc/nlp/expr_external.hpp) on their own: F(r, phi) =
// (r cos phi, r sin phi, r^2) with hand-written value and Jacobian, composed with
// expressions. Values and gradients against the closed form, the declared structural
// zeros, the chain rule through nested calls, the components' Gauss-Newton-only offer.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "ppfc/nlp/composite_problem.hpp"
#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/expr_components.hpp"
#include "ppfc/nlp/expr_external.hpp"

using namespace ppfc::nlp;

namespace {

class Polar final : public ExternalFunction {
 public:
  std::string name() const override { return "polar"; }
  int num_inputs() const override { return 2; }
  int num_outputs() const override { return 3; }
  // r^2 does not depend on phi.
  bool jacobian_nonzero(int output, int input) const override { return output < 2 || input == 0; }
  void eval(const double* u, double* y) override {
    ++evaluations;
    y[0] = u[0] * std::cos(u[1]);
    y[1] = u[0] * std::sin(u[1]);
    y[2] = u[0] * u[0];
  }
  void jacobian(const double* u, double* J) override {
    ++jacobians;
    const double c = std::cos(u[1]), s = std::sin(u[1]);
    J[0] = c, J[1] = -u[0] * s;
    J[2] = s, J[3] = u[0] * c;
    J[4] = 2.0 * u[0], J[5] = 0.0;
  }
  int evaluations = 0, jacobians = 0;
};

}  // namespace

TEST(ExprExternal, ValuesAndGradientsThroughTheNode) {
  auto polar = std::make_shared<Polar>();
  const Expr x0 = Expr::variable(0), x1 = Expr::variable(1), p = Expr::parameter(0);
  // F at (x0 x1, x1 + p), then a residual around it.
  ExprVector args(2);
  args << x0 * x1, x1 + p;
  const ExprVector y = call(polar, args);
  const Expr f = y[0] * y[1] + sin(y[2]) - p * y[0];
  const SparseGradient g = gradient(f);
  ASSERT_EQ(g.index, (std::vector<int>{0, 1}));
  Tape value({f}, 2, 1, 0), grad(g.value, 2, 1, 0);
  const double x[2] = {0.7, -1.3}, pv = 0.4;
  double fv = 0, gv[2] = {0, 0};
  value.evaluate(x, &pv, nullptr, &fv);
  grad.evaluate(x, &pv, nullptr, gv);
  // Closed form: r = x0 x1, phi = x1 + p.
  const double r = x[0] * x[1], phi = x[1] + pv;
  const double a = r * std::cos(phi), b = r * std::sin(phi);
  EXPECT_NEAR(fv, a * b + std::sin(r * r) - pv * a, 1e-14);
  // df/dr, df/dphi, then the chain through (r, phi)(x).
  const double df_dr =
      std::cos(phi) * b + a * std::sin(phi) + std::cos(r * r) * 2.0 * r - pv * std::cos(phi);
  const double df_dphi = -b * b + a * a + pv * b;
  EXPECT_NEAR(gv[0], df_dr * x[1], 1e-13);
  EXPECT_NEAR(gv[1], df_dr * x[0] + df_dphi, 1e-13);
  // One call per tape evaluation, however many outputs and entries are read: the value
  // tape's, and the gradient tape's (which reads the outputs and the Jacobian).
  EXPECT_EQ(polar->evaluations, 2);
  EXPECT_EQ(polar->jacobians, 1);
  EXPECT_FALSE(twice_differentiable(f));
  EXPECT_THROW(lagrangian_hessian({f}), std::logic_error);
  ExprVector wrong(1);
  wrong << x0;
  EXPECT_THROW(call(polar, wrong), std::invalid_argument);
}

TEST(ExprExternal, DeclaredZerosAreNeverBuilt) {
  auto polar = std::make_shared<Polar>();
  ExprVector args(2);
  args << Expr::variable(0), Expr::variable(1);
  const ExprVector y = call(polar, args);
  EXPECT_EQ(gradient(y[2]).index, (std::vector<int>{0}));  // r^2: not phi
  EXPECT_EQ(gradient(y[1]).index, (std::vector<int>{0, 1}));
}

TEST(ExprExternal, ComponentsOfferGaussNewtonAndPassTheChecker) {
  auto polar = std::make_shared<Polar>();
  ExprVector args(2);
  args << Expr::variable(0), square(Expr::variable(1));
  const ExprVector y = call(polar, args);
  // Nested: F applied again to two of its own outputs.
  ExprVector again(2);
  again << y[0] + 2.0, y[1];
  const ExprVector z = call(polar, again);
  CompositeProblem problem;
  problem.add_variables(VariableSet("x", 2));
  auto residual = std::make_shared<ExpressionResidual>(
      "r", std::vector<std::string>{"x"}, std::vector<Expr>{z[0] - 1.0, z[2] - y[2], y[1]},
      ExpressionContext{2, nullptr});
  EXPECT_FALSE(residual->has_residual_hessian());
  EXPECT_FALSE(residual->is_affine());
  auto cost = std::make_shared<ExpressionCost>("f", std::vector<std::string>{"x"}, z[1] * y[0],
                                               ExpressionContext{2, nullptr});
  EXPECT_FALSE(cost->has_hessian());
  problem.add_cost(residual);
  problem.add_cost(cost);
  problem.finalize();
  DerivativeCheckOptions options;
  options.check_hessian = false;
  const DerivativeReport report = check_derivatives(problem, Eigen::Vector2d(0.8, 0.6), options);
  EXPECT_TRUE(report.passed()) << report.max_rel_error();
}
