#pragma once
// Automatic derivatives (forward mode, Eigen's AutoDiffScalar with fixed-size derivative
// vectors, so evaluation allocates nothing) for terms written once as a template over
// the scalar type. First derivatives by one forward pass, second derivatives by nesting.
//
//   struct Rosenbrock {
//     template <class T> T operator()(const Eigen::Matrix<T, 2, 1>& x) const {
//       return (1 - x[0]) * (1 - x[0]) + 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]);
//     }
//   };
//   problem.add_cost(std::make_shared<AutoDiffCost<2, Rosenbrock>>("rosen", {"x"}));
//
// Write elementary functions unqualified after `using std::sin;` etc. so that argument-
// dependent lookup finds Eigen's overloads for AutoDiffScalar. Every one of these works
// for gradients and for the exact (nested) Hessian: + - * /, sqrt, exp, log, sin, cos,
// tan, asin, acos, atan, atan2, sinh, cosh, tanh, abs (non-smooth at 0), pow(x, double)
// (tests/nlp/test_autodiff.cpp). Eigen's module lacks atan and, in the nested type, pow
// and abs; they are added below.
// Eigen's AutoDiff module does not include Eigen/Core itself: it must come first.
#include <Eigen/Core>

#include <unsupported/Eigen/AutoDiff>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "ppfc/nlp/components.hpp"

namespace ppfc::nlp::detail {
template <class T>
struct IsAutoDiff : std::false_type {};
template <class D>
struct IsAutoDiff<Eigen::AutoDiffScalar<D>> : std::true_type {};
// The scalar of an AutoDiffScalar's derivative vector (double, or AutoDiffScalar when nested).
template <class DerType>
using AutoDiffInner =
    typename Eigen::internal::traits<typename Eigen::internal::remove_all<DerType>::type>::Scalar;
template <class DerType>
using AutoDiffPlain =
    Eigen::AutoDiffScalar<typename Eigen::internal::remove_all<DerType>::type::PlainObject>;
template <class DerType>
concept NestedAutoDiff = IsAutoDiff<AutoDiffInner<DerType>>::value;
}  // namespace ppfc::nlp::detail

// Found by argument-dependent lookup, as Eigen's own overloads.
namespace Eigen {
// d/dx atan(x) = 1 / (1 + x^2); missing from Eigen's AutoDiff module.
template <typename DerType>
ppfc::nlp::detail::AutoDiffPlain<DerType> atan(const AutoDiffScalar<DerType>& x) {
  using std::atan;
  using Scalar = ppfc::nlp::detail::AutoDiffInner<DerType>;
  const Scalar v = x.value();
  return {atan(v), (x.derivatives() * (Scalar(1.0) / (Scalar(1.0) + v * v))).eval()};
}
// The nested (second-order) type: Eigen's pow(x, y) asks for pow(inner, inner), and its
// abs multiplies the derivatives by an int; neither exists for the inner AutoDiffScalar.
template <typename DerType>
requires ppfc::nlp::detail::NestedAutoDiff<DerType> ppfc::nlp::detail::AutoDiffPlain<DerType> pow(
    const AutoDiffScalar<DerType>& x, double y) {
  using Scalar = ppfc::nlp::detail::AutoDiffInner<DerType>;
  const Scalar v = x.value();
  return {pow(v, y), (x.derivatives() * Scalar(y * pow(v, y - 1.0))).eval()};
}
template <typename DerType>
requires ppfc::nlp::detail::NestedAutoDiff<DerType> ppfc::nlp::detail::AutoDiffPlain<DerType> abs(
    const AutoDiffScalar<DerType>& x) {
  using Scalar = ppfc::nlp::detail::AutoDiffInner<DerType>;
  const Scalar v = x.value();
  return {abs(v), (x.derivatives() * Scalar(v < 0.0 ? -1.0 : 1.0)).eval()};
}
}  // namespace Eigen

namespace ppfc::nlp {

template <int N>
struct AutoDiffTypes {
  static_assert(N > 0, "automatic derivatives need a fixed, positive local size");
  using D1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;
  using D2 = Eigen::AutoDiffScalar<Eigen::Matrix<D1, N, 1>>;
  using V1 = Eigen::Matrix<D1, N, 1>;
  using V2 = Eigen::Matrix<D2, N, 1>;

  // Seeds x for first derivatives.
  static void seed(const ConstVectorRef& x, V1& out) {
    for (int i = 0; i < N; ++i) out[i] = D1(x[i], N, i);
  }
  // Seeds x for second derivatives: value and inner derivative carry d/dx_i, the outer
  // derivative carries d/dx_i too.
  static void seed(const ConstVectorRef& x, V2& out) {
    for (int i = 0; i < N; ++i) {
      Eigen::Matrix<D1, N, 1> outer;
      for (int j = 0; j < N; ++j) outer[j] = D1(i == j ? 1.0 : 0.0);
      out[i] = D2(D1(x[i], N, i), outer);
    }
  }
  // Lower triangle of the Hessian of y, in SparsityPattern::dense_lower(N) order.
  static void hessian_lower(const D2& y, double factor, VectorRef values) {
    Index k = 0;
    for (int c = 0; c < N; ++c) {
      for (int r = c; r < N; ++r) values[k++] = factor * y.derivatives()[r].derivatives()[c];
    }
  }
};

// A scalar cost term with automatic gradient and exact Hessian.
template <int N, class F>
class AutoDiffCost : public CostTerm {
  using AD = AutoDiffTypes<N>;

 public:
  AutoDiffCost(std::string name, std::vector<std::string> dependencies, F f = F{})
      : CostTerm(std::move(name), std::move(dependencies)), f_(std::move(f)) {}

  void on_bind() override {
    if (local_size() != N) {
      throw ProblemError("autodiff cost '" + name() + "' is written for " + std::to_string(N) +
                         " variables but depends on " + std::to_string(local_size()));
    }
  }
  double value(const ConstVectorRef& x) override {
    xd_ = x;
    return f_(xd_);
  }
  void gradient(const ConstVectorRef& x, VectorRef grad) override {
    AD::seed(x, x1_);
    grad = f_(x1_).derivatives();
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override { return SparsityPattern::dense_lower(N); }
  void hessian_values(const ConstVectorRef& x, double factor, VectorRef values) override {
    AD::seed(x, x2_);
    AD::hessian_lower(f_(x2_), factor, values);
  }
  const F& function() const { return f_; }

 private:
  F f_;
  Eigen::Matrix<double, N, 1> xd_;
  typename AD::V1 x1_;
  typename AD::V2 x2_;
};

// A least-squares term whose residual r(x) (NR residuals of N variables) is written once;
// Jacobian and residual second derivatives are automatic.
//   F: template <class T> void operator()(const Eigen::Matrix<T, N, 1>& x,
//                                         Eigen::Matrix<T, NR, 1>& r) const;
template <int NR, int N, class F>
class AutoDiffResidual : public LeastSquaresTerm {
  using AD = AutoDiffTypes<N>;

 public:
  AutoDiffResidual(std::string name, std::vector<std::string> dependencies, F f = F{})
      : LeastSquaresTerm(std::move(name), NR, std::move(dependencies)), f_(std::move(f)) {}

  void on_bind() override {
    if (local_size() != N) {
      throw ProblemError("autodiff residual '" + name() + "' is written for " + std::to_string(N) +
                         " variables but depends on " + std::to_string(local_size()));
    }
    LeastSquaresTerm::on_bind();
  }
  void residual(const ConstVectorRef& x, VectorRef r) override {
    xd_ = x;
    f_(xd_, rd_);
    r = rd_;
  }
  SparsityPattern residual_jacobian_sparsity() const override {
    return SparsityPattern::dense(NR, N);
  }
  void residual_jacobian_values(const ConstVectorRef& x, VectorRef values) override {
    residual_and_jacobian(x, scratch_, values);
  }
  void residual_and_jacobian(const ConstVectorRef& x, VectorRef r, VectorRef values) override {
    AD::seed(x, x1_);
    f_(x1_, r1_);
    for (int i = 0; i < NR; ++i) {
      r[i] = r1_[i].value();
      for (int j = 0; j < N; ++j) values[j * NR + i] = r1_[i].derivatives()[j];
    }
  }
  bool has_residual_hessian() const override { return true; }
  SparsityPattern residual_hessian_sparsity() const override {
    return SparsityPattern::dense_lower(N);
  }
  void residual_hessian_values(const ConstVectorRef& x, const ConstVectorRef& c,
                               VectorRef values) override {
    AD::seed(x, x2_);
    f_(x2_, r2_);
    values.setZero();
    for (int i = 0; i < NR; ++i) {
      for (int k = 0, cc = 0; cc < N; ++cc) {
        for (int rr = cc; rr < N; ++rr) {
          values[k++] += c[i] * r2_[i].derivatives()[rr].derivatives()[cc];
        }
      }
    }
  }

 private:
  F f_;
  Eigen::Matrix<double, N, 1> xd_;
  Eigen::Matrix<double, NR, 1> rd_;
  Vector scratch_ = Vector(NR);
  typename AD::V1 x1_;
  Eigen::Matrix<typename AD::D1, NR, 1> r1_;
  typename AD::V2 x2_;
  Eigen::Matrix<typename AD::D2, NR, 1> r2_;
};

// A constraint set lower <= g(x) <= upper (NR rows, N variables) written once;
// Jacobian and the Hessian of lambda^T g are automatic.
//   F: template <class T> void operator()(const Eigen::Matrix<T, N, 1>& x,
//                                         Eigen::Matrix<T, NR, 1>& g) const;
template <int NR, int N, class F>
class AutoDiffConstraint : public ConstraintSet {
  using AD = AutoDiffTypes<N>;

 public:
  AutoDiffConstraint(std::string name, std::vector<std::string> dependencies,
                     Eigen::Matrix<double, NR, 1> lower, Eigen::Matrix<double, NR, 1> upper,
                     F f = F{}, bool linear = false)
      : ConstraintSet(std::move(name), NR, std::move(dependencies)),
        f_(std::move(f)),
        lower_(lower),
        upper_(upper),
        linear_(linear) {}

  void on_bind() override {
    if (local_size() != N) {
      throw ProblemError("autodiff constraint '" + name() + "' is written for " +
                         std::to_string(N) + " variables but depends on " +
                         std::to_string(local_size()));
    }
  }
  void bounds(VectorRef lower, VectorRef upper) const override {
    lower = lower_;
    upper = upper_;
  }
  bool is_linear() const override { return linear_; }
  void evaluate(const ConstVectorRef& x, VectorRef g) override {
    xd_ = x;
    f_(xd_, gd_);
    g = gd_;
  }
  SparsityPattern jacobian_sparsity() const override { return SparsityPattern::dense(NR, N); }
  void jacobian_values(const ConstVectorRef& x, VectorRef values) override {
    AD::seed(x, x1_);
    f_(x1_, g1_);
    for (int i = 0; i < NR; ++i) {
      for (int j = 0; j < N; ++j) values[j * NR + i] = g1_[i].derivatives()[j];
    }
  }
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override {
    return linear_ ? ConstraintSet::hessian_sparsity() : SparsityPattern::dense_lower(N);
  }
  void hessian_values(const ConstVectorRef& x, const ConstVectorRef& lambda,
                      VectorRef values) override {
    if (linear_) return;
    AD::seed(x, x2_);
    f_(x2_, g2_);
    values.setZero();
    for (int i = 0; i < NR; ++i) {
      for (int k = 0, cc = 0; cc < N; ++cc) {
        for (int rr = cc; rr < N; ++rr) {
          values[k++] += lambda[i] * g2_[i].derivatives()[rr].derivatives()[cc];
        }
      }
    }
  }

 private:
  F f_;
  Eigen::Matrix<double, NR, 1> lower_, upper_;
  bool linear_;
  Eigen::Matrix<double, N, 1> xd_;
  Eigen::Matrix<double, NR, 1> gd_;
  typename AD::V1 x1_;
  Eigen::Matrix<typename AD::D1, NR, 1> g1_;
  typename AD::V2 x2_;
  Eigen::Matrix<typename AD::D2, NR, 1> g2_;
};

}  // namespace ppfc::nlp
