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

namespace {

// r = A x_local - c on {"a", "b"} (contiguous in x): affine, so its Gauss-Newton
// Hessian is cached once per weight.
class AffineResidual final : public LeastSquaresTerm {
 public:
  AffineResidual() : LeastSquaresTerm("affine", 2, {"a", "b"}) {}
  bool is_affine() const override { return true; }
  void residual(const ConstVectorRef& x, VectorRef r) override {
    r[0] = x[0] - 2.0 * x[3] + 0.5;
    r[1] = 3.0 * x[1] + x[4];
  }
  SparsityPattern residual_jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = 2;
    p.cols = 5;
    p.add(0, 0);
    p.add(0, 3);
    p.add(1, 1);
    p.add(1, 4);
    return p;
  }
  void residual_jacobian_values(const ConstVectorRef&, VectorRef v) override {
    v << 1.0, -2.0, 3.0, 1.0;
  }
};

// r = (a0 b1 - 1, sin(b0) + a1^2, b2 a0) on {"a", "b"}: dense enough for the dense
// Gauss-Newton product, and contiguous, so it is added in place.
class DenseResidual final : public LeastSquaresTerm {
 public:
  DenseResidual() : LeastSquaresTerm("dense", 3, {"a", "b"}) {}
  void residual(const ConstVectorRef& x, VectorRef r) override {
    r[0] = x[0] * x[3] - 1.0;
    r[1] = std::sin(x[2]) + x[1] * x[1];
    r[2] = x[4] * x[0];
  }
  SparsityPattern residual_jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = 3;
    p.cols = 5;
    for (Index i = 0; i < 3; ++i) {
      for (Index j = 0; j < 5; ++j) p.add(i, j);
    }
    return p;
  }
  void residual_jacobian_values(const ConstVectorRef& x, VectorRef v) override {
    Matrix j = Matrix::Zero(3, 5);
    j(0, 0) = x[3];
    j(0, 3) = x[0];
    j(1, 2) = std::cos(x[2]);
    j(1, 1) = 2.0 * x[1];
    j(2, 4) = x[0];
    j(2, 0) = x[4];
    Index k = 0;
    for (Index i = 0; i < 3; ++i) {
      for (Index c = 0; c < 5; ++c) v[k++] = j(i, c);
    }
  }
};

}  // namespace

TEST(LeastSquaresTerm, DenseHessianMatchesTheSparseAssembly) {
  CompositeProblem p;
  add_ab_variables(p);
  auto sample = std::make_shared<SampleResidual>();  // {"b", "a"}: scattered
  Vector w(3);
  w << 2.0, 0.0, 0.5;
  sample->set_residual_weights(w);
  sample->set_weight(1.7);
  auto affine = std::make_shared<AffineResidual>();  // in place, cached
  affine->set_weight(0.8);
  auto dense = std::make_shared<DenseResidual>();  // in place, rank update
  dense->set_weight(1.3);
  p.add_cost(sample);
  p.add_cost(affine);
  p.add_cost(dense);
  p.add_cost(std::make_shared<CrossCost>());  // no dense form: scattered
  p.add_constraints(std::make_shared<CrossConstraint>());
  p.finalize();
  const Vector x = point();
  Vector lambda(2);
  lambda << 0.7, -0.4;
  Matrix h(5, 5);
  // DenseResidual has no second derivatives: this problem offers Gauss-Newton only.
  EXPECT_FALSE(p.structure().offers(HessianMode::kExact));
  for (const HessianMode mode : {HessianMode::kGaussNewton}) {
    for (const double sigma : {1.0, 0.3}) {
      for (int round = 0; round < 2; ++round) {  // the second round reuses the caches
        h.setConstant(std::numeric_limits<double>::quiet_NaN());
        ASSERT_TRUE(p.hessian_dense(mode, x, sigma, lambda, h));
        const Matrix ref = dense_hessian(p, mode, x, sigma, lambda);
        EXPECT_TRUE(h.isApprox(ref, 1e-14)) << to_string(mode) << " sigma " << sigma << "\n"
                                            << h << "\n\n"
                                            << ref;
        EXPECT_TRUE(h.isApprox(h.transpose(), 0.0));
      }
    }
  }
  // A weight change is seen by the cached affine term.
  affine->set_weight(2.5);
  ASSERT_TRUE(p.hessian_dense(HessianMode::kGaussNewton, x, 1.0, lambda, h));
  EXPECT_TRUE(h.isApprox(dense_hessian(p, HessianMode::kGaussNewton, x, 1.0, lambda), 1e-14));
  // Wrong size refused.
  Matrix wrong(4, 4);
  EXPECT_THROW(p.hessian_dense(HessianMode::kGaussNewton, x, 1.0, lambda, wrong), ProblemError);

  // Exact mode (every component scattered from its values), on a problem offering it.
  CompositeProblem q;
  add_ab_variables(q);
  q.add_cost(std::make_shared<SampleResidual>());
  q.add_cost(std::make_shared<AffineResidual>());
  q.add_cost(std::make_shared<CrossCost>());
  q.add_constraints(std::make_shared<CrossConstraint>());
  q.finalize();
  ASSERT_TRUE(q.structure().offers(HessianMode::kExact));
  for (const HessianMode mode : {HessianMode::kExact, HessianMode::kGaussNewton}) {
    h.setConstant(std::numeric_limits<double>::quiet_NaN());
    ASSERT_TRUE(q.hessian_dense(mode, x, 0.3, lambda, h));
    EXPECT_TRUE(h.isApprox(dense_hessian(q, mode, x, 0.3, lambda), 1e-14)) << to_string(mode);
  }
}
