// LeastSquaresTerm: value, gradient, Gauss-Newton and exact Hessians against dense
// computations, with a term weight and per-residual weights, used alone and inside a
// problem (where its local order differs from the global one).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "nlp_test_components.hpp"

using namespace ppfc::nlp;
using namespace ppfc::nlp::testing;

namespace {

Vector point() {
  Vector x(5);
  x << 0.3, -0.7, 1.1, 0.4, -0.9;
  return x;
}

struct LsFixture {
  CompositeProblem p;
  std::shared_ptr<SampleResidual> ls = std::make_shared<SampleResidual>();
  explicit LsFixture(double weight = 1.0, Vector w = Vector::Ones(3)) {
    add_ab_variables(p);
    ls->set_weight(weight);
    ls->set_residual_weights(w);
    p.add_cost(ls);
    p.finalize();
  }
};

// Dense references in global coordinates.
struct Reference {
  double value;
  Vector gradient;
  Matrix gauss_newton, exact;
};

Reference reference(const Vector& x, double weight, const Vector& w) {
  const Vector r = SampleResidual::global_residual(x);
  const Matrix j = SampleResidual::dense_global_jacobian(x);
  const Matrix wm = w.asDiagonal();
  Reference ref;
  ref.value = weight * r.dot(wm * r);
  ref.gradient = 2.0 * weight * j.transpose() * wm * r;
  ref.gauss_newton = 2.0 * weight * j.transpose() * wm * j;
  // Second derivatives: hess r0 = e_a0 e_b0^T + e_b0 e_a0^T, hess r1 = 2 e_b1 e_b1^T.
  Matrix h0 = Matrix::Zero(5, 5), h1 = Matrix::Zero(5, 5);
  h0(kGa0, kGb0) = h0(kGb0, kGa0) = 1.0;
  h1(kGb1, kGb1) = 2.0;
  ref.exact = ref.gauss_newton + 2.0 * weight * (w[0] * r[0] * h0 + w[1] * r[1] * h1);
  return ref;
}

}  // namespace

TEST(LeastSquaresTerm, UnweightedValueGradientAndHessians) {
  LsFixture fx;
  const Vector x = point();
  const Reference ref = reference(x, 1.0, Vector::Ones(3));
  EXPECT_NEAR(fx.p.objective(x), ref.value, 1e-14);
  Vector grad(5);
  fx.p.gradient(x, grad);
  EXPECT_TRUE(grad.isApprox(ref.gradient, 1e-14)) << grad.transpose();
  ASSERT_TRUE(fx.p.structure().has_gauss_newton_hessian);
  ASSERT_TRUE(fx.p.structure().has_exact_hessian);
  const Vector none(0);
  const Matrix gn = dense_hessian(fx.p, HessianMode::kGaussNewton, x, 1.0, none);
  EXPECT_TRUE(gn.isApprox(ref.gauss_newton, 1e-14)) << gn;
  const Matrix ex = dense_hessian(fx.p, HessianMode::kExact, x, 1.0, none);
  EXPECT_TRUE(ex.isApprox(ref.exact, 1e-14)) << ex;
}

TEST(LeastSquaresTerm, TermAndPerResidualWeights) {
  Vector w(3);
  w << 2.0, 0.0, 0.5;  // a zero weight switches one residual off
  LsFixture fx(1.7, w);
  const Vector x = point();
  const Reference ref = reference(x, 1.7, w);
  EXPECT_NEAR(fx.p.objective(x), ref.value, 1e-14);
  Vector grad(5);
  fx.p.gradient(x, grad);
  EXPECT_TRUE(grad.isApprox(ref.gradient, 1e-14));
  const Vector none(0);
  const double sigma = 0.3;
  EXPECT_TRUE(dense_hessian(fx.p, HessianMode::kGaussNewton, x, sigma, none)
                  .isApprox(sigma * ref.gauss_newton, 1e-14));
  EXPECT_TRUE(
      dense_hessian(fx.p, HessianMode::kExact, x, sigma, none).isApprox(sigma * ref.exact, 1e-14));
  // Weights can change between evaluations (same structure).
  fx.ls->set_residual_weights(Vector::Ones(3));
  fx.ls->set_weight(1.0);
  EXPECT_NEAR(fx.p.objective(x), reference(x, 1.0, Vector::Ones(3)).value, 1e-14);
  // The checker agrees (exact mode).
  DerivativeCheckOptions opt;
  EXPECT_TRUE(check_derivatives(fx.p, x, opt).passed());
}

TEST(LeastSquaresTerm, GaussNewtonPatternHoldsEveryPairOfARow) {
  LsFixture fx;
  const SparsityPattern& gn = fx.p.structure().hessian_gauss_newton;
  // Row 0 couples a0 and b0, row 1 couples b1 and a1, row 2 only b2: the GN pattern is
  // (a0,a0) (b0,a0) (a1,a1) (b1,a1) (b0,b0) (b1,b1) (b2,b2).
  std::vector<std::pair<Index, Index>> e;
  for (Index k = 0; k < gn.nnz(); ++k) {
    e.emplace_back(gn.row[static_cast<std::size_t>(k)], gn.col[static_cast<std::size_t>(k)]);
  }
  const std::vector<std::pair<Index, Index>> want = {{0, 0}, {2, 0}, {1, 1}, {3, 1},
                                                     {2, 2}, {3, 3}, {4, 4}};
  EXPECT_EQ(e, want);
}

TEST(LeastSquaresTerm, ResidualAndJacobianAreCachedPerPoint) {
  LsFixture fx;
  const Vector x = point();
  const double f = fx.p.objective(x);
  Vector local(5);
  fx.p.gather_local(*fx.ls, x, local);
  const Vector& r = fx.ls->residual_at(local);  // served from the cache of this point
  EXPECT_NEAR(f, r.squaredNorm(), 1e-15);
  EXPECT_TRUE(r.isApprox(SampleResidual::global_residual(x), 1e-15));
  // A new point is recomputed.
  Vector y(5);
  y << 0.3, -0.7, 1.1, 0.4, 2.0;
  EXPECT_NEAR(fx.p.objective(y), SampleResidual::global_residual(y).squaredNorm(), 1e-14);
}

TEST(LeastSquaresTerm, RejectsBadWeights) {
  SampleResidual ls;
  EXPECT_THROW(ls.set_weight(-1.0), ProblemError);
  EXPECT_THROW(ls.set_weight(std::numeric_limits<double>::quiet_NaN()), ProblemError);
  EXPECT_THROW(ls.set_residual_weights(Vector::Ones(2)), ProblemError);
  Vector w = Vector::Ones(3);
  w[1] = -0.5;
  try {
    ls.set_residual_weights(w);
    ADD_FAILURE() << "no exception";
  } catch (const ProblemError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'ls'"));
  }
}
