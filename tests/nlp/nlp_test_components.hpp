#pragma once
// Small hand-written components shared by the NLP-layer tests. Two variable sets
// a = (a0, a1) and b = (b0, b1, b2) are declared in that order, so that the global vector
// is x = (a0, a1, b0, b1, b2); the components below name them as {"b", "a"}, so their
// local vector is (b0, b1, b2, a0, a1) and every local-to-global map is non-trivial.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ppfc/nlp/nlp.hpp"

namespace ppfc::nlp::testing {

// Local indices when depending on {"b", "a"}.
inline constexpr Index kB0 = 0, kB1 = 1, kB2 = 2, kA0 = 3, kA1 = 4;
// Global indices.
inline constexpr Index kGa0 = 0, kGa1 = 1, kGb0 = 2, kGb1 = 3, kGb2 = 4;

// g0 = b2 a0, g1 = b0^2 + a1, on {"b", "a"}; Jacobian entries declared in a scrambled
// order. Bounds: g0 in [lo0, up0], g1 = 1 (changeable, for refresh_bounds).
class CrossConstraint final : public ConstraintSet {
 public:
  explicit CrossConstraint(std::string name = "c")
      : ConstraintSet(std::move(name), 2, {"b", "a"}) {}
  double lo0 = -1.0, up0 = 2.0, eq1 = 1.0;
  // Test hooks.
  double jacobian_error = 0.0;  // added to d g0 / d a0
  double hessian_error = 0.0;   // added to the (b2, a0) Hessian entry
  bool return_nan = false;

  void bounds(VectorRef lower, VectorRef upper) const override {
    lower << lo0, eq1;
    upper << up0, eq1;
  }
  void evaluate(const ConstVectorRef& x, VectorRef g) override {
    g[0] = x[kB2] * x[kA0];
    g[1] = x[kB0] * x[kB0] + x[kA1];
    if (return_nan) g[1] = std::numeric_limits<double>::quiet_NaN();
  }
  SparsityPattern jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = 2;
    p.cols = local_size();
    p.add(1, kA1);
    p.add(0, kB2);
    p.add(0, kA0);
    p.add(1, kB0);
    return p;
  }
  void jacobian_values(const ConstVectorRef& x, VectorRef v) override {
    v[0] = 1.0;
    v[1] = x[kA0];
    v[2] = x[kB2] + jacobian_error;
    v[3] = 2.0 * x[kB0];
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = local_size();
    p.add(kA0, kB2);  // lower triangle locally; above the diagonal globally
    p.add(kB0, kB0);
    return p;
  }
  void hessian_values(const ConstVectorRef&, const ConstVectorRef& lambda, VectorRef v) override {
    v[0] = lambda[0] + hessian_error;
    v[1] = 2.0 * lambda[1];
  }
};

// f = a0 b1 + a0^2 + b2^3 / 3 on {"b", "a"}.
class CrossCost final : public CostTerm {
 public:
  explicit CrossCost(std::string name = "f") : CostTerm(std::move(name), {"b", "a"}) {}
  double gradient_error = 0.0;  // added to d f / d b1
  bool return_nan = false;
  double value(const ConstVectorRef& x) override {
    if (return_nan) return std::numeric_limits<double>::quiet_NaN();
    return x[kA0] * x[kB1] + x[kA0] * x[kA0] + x[kB2] * x[kB2] * x[kB2] / 3.0;
  }
  void gradient(const ConstVectorRef& x, VectorRef g) override {
    g.setZero();
    g[kB1] = x[kA0] + gradient_error;
    g[kB2] = x[kB2] * x[kB2];
    g[kA0] = x[kB1] + 2.0 * x[kA0];
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = local_size();
    p.add(kA0, kA0);
    p.add(kA0, kB1);
    p.add(kB2, kB2);
    return p;
  }
  void hessian_values(const ConstVectorRef& x, double factor, VectorRef v) override {
    v[0] = 2.0 * factor;
    v[1] = factor;
    v[2] = 2.0 * x[kB2] * factor;
  }
};

// f = a0 a1 + a0^2 on {"a"} (its (a0, a0) entry overlaps CrossCost's).
class ACost final : public CostTerm {
 public:
  ACost() : CostTerm("fa", {"a"}) {}
  double value(const ConstVectorRef& x) override { return x[0] * x[1] + x[0] * x[0]; }
  void gradient(const ConstVectorRef& x, VectorRef g) override {
    g[0] = x[1] + 2.0 * x[0];
    g[1] = x[0];
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = 2;
    p.add(1, 0);
    p.add(0, 0);
    return p;
  }
  void hessian_values(const ConstVectorRef&, double factor, VectorRef v) override {
    v[0] = factor;
    v[1] = 2.0 * factor;
  }
};

// Residuals on {"b", "a"}: r0 = a0 b0 - 1, r1 = b1^2 + a1, r2 = 3 b2 (hand-written
// Jacobian in a scrambled order, and residual second derivatives).
class SampleResidual final : public LeastSquaresTerm {
 public:
  explicit SampleResidual(std::string name = "ls")
      : LeastSquaresTerm(std::move(name), 3, {"b", "a"}) {}
  void residual(const ConstVectorRef& x, VectorRef r) override {
    r[0] = x[kA0] * x[kB0] - 1.0;
    r[1] = x[kB1] * x[kB1] + x[kA1];
    r[2] = 3.0 * x[kB2];
  }
  SparsityPattern residual_jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = 3;
    p.cols = local_size();
    p.add(2, kB2);
    p.add(0, kA0);
    p.add(1, kB1);
    p.add(0, kB0);
    p.add(1, kA1);
    return p;
  }
  void residual_jacobian_values(const ConstVectorRef& x, VectorRef v) override {
    v[0] = 3.0;
    v[1] = x[kB0];
    v[2] = 2.0 * x[kB1];
    v[3] = x[kA0];
    v[4] = 1.0;
  }
  bool has_residual_hessian() const override { return true; }
  SparsityPattern residual_hessian_sparsity() const override {
    SparsityPattern p;
    p.rows = p.cols = local_size();
    p.add(kA0, kB0);
    p.add(kB1, kB1);
    return p;
  }
  void residual_hessian_values(const ConstVectorRef&, const ConstVectorRef& c,
                               VectorRef v) override {
    v[0] = c[0];
    v[1] = 2.0 * c[1];
  }
  // Dense residual Jacobian in global coordinates (a0, a1, b0, b1, b2), for comparisons.
  static Matrix dense_global_jacobian(const ConstVectorRef& x) {
    Matrix j = Matrix::Zero(3, 5);
    j(0, kGa0) = x[kGb0];
    j(0, kGb0) = x[kGa0];
    j(1, kGb1) = 2.0 * x[kGb1];
    j(1, kGa1) = 1.0;
    j(2, kGb2) = 3.0;
    return j;
  }
  static Vector global_residual(const ConstVectorRef& x) {
    Vector r(3);
    r << x[kGa0] * x[kGb0] - 1.0, x[kGb1] * x[kGb1] + x[kGa1], 3.0 * x[kGb2];
    return r;
  }
};

inline void add_ab_variables(CompositeProblem& p) {
  Vector a0(2), b0(3);
  a0 << 0.3, -0.7;
  b0 << 1.1, 0.4, -0.9;
  p.add_variables(VariableSet("a", Vector::Constant(2, -5.0), Vector::Constant(2, 5.0), a0));
  p.add_variables(
      VariableSet("b", Vector::Constant(3, -kInfinity), Vector::Constant(3, kInfinity), b0));
}

// Dense copies of a problem's derivatives (for comparisons).
inline Matrix dense_jacobian(Problem& p, const ConstVectorRef& x) {
  const auto& s = p.structure();
  Vector v(s.jacobian.nnz());
  p.jacobian_values(x, v);
  Matrix d;
  scatter_to_dense(s.jacobian, {v.data(), static_cast<std::size_t>(v.size())}, d);
  return d;
}

inline Matrix dense_hessian(Problem& p, HessianMode mode, const ConstVectorRef& x, double sigma,
                            const ConstVectorRef& lambda) {
  const auto& pattern = p.structure().hessian(mode);
  Vector v(pattern.nnz());
  p.hessian_values(mode, x, sigma, lambda, v);
  Matrix d;
  scatter_to_dense(pattern, {v.data(), static_cast<std::size_t>(v.size())}, d, true);
  return d;
}

}  // namespace ppfc::nlp::testing
