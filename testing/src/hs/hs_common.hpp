#pragma once
// Building blocks shared by the Hock-Schittkowski problems (private to testing/src/hs).
#include <cmath>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ppfc/nlp/autodiff.hpp"
#include "ppfc/nlp/components.hpp"
#include "ppfc/nlp/composite_problem.hpp"
#include "ppfc/testing/hs.hpp"

namespace ppfc::testing::hs::detail {

using nlp::ConstVectorRef;
using nlp::Index;
using nlp::kInfinity;
using nlp::Matrix;
using nlp::SparsityPattern;
using nlp::Vector;
using nlp::VectorRef;

inline Vector vec(std::initializer_list<double> values) {
  Vector v(static_cast<Index>(values.size()));
  Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> fixed(std::initializer_list<double> values) {
  Eigen::Matrix<double, N, 1> v;
  Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// A row-major matrix literal.
inline Matrix mat(Index rows, Index cols, std::initializer_list<double> values) {
  Matrix m(rows, cols);
  Index k = 0;
  for (double v : values) {
    m(k / cols, k % cols) = v;
    ++k;
  }
  return m;
}

// x^a for x > 0 as exp(a log x): Eigen's pow does not nest for second derivatives.
template <class T>
T power(const T& x, double a) {
  using std::exp;
  using std::log;
  return exp(a * log(x));
}

// The problem skeleton: one variable set "x" with bounds and the starting point.
std::unique_ptr<nlp::CompositeProblem> make_problem(Vector lower, Vector upper, Vector x0);
// Unbounded variables.
std::unique_ptr<nlp::CompositeProblem> make_problem(Vector x0);

// A registry entry whose build() makes the skeleton (bounds, start), lets `terms` add the
// cost terms and constraint sets, and finalises.
HsProblem make_entry(int number, std::string classification, std::string formulation, double f_star,
                     std::function<void(nlp::CompositeProblem&)> terms, Vector lower, Vector upper,
                     Vector x0, std::optional<Vector> x_star = std::nullopt);

// f = 0.5 x^T H x + c^T x + d with hand-written gradient and Hessian (H symmetric).
class QuadraticCost final : public nlp::CostTerm {
 public:
  QuadraticCost(std::string name, Matrix hessian, Vector linear, double constant);
  void on_bind() override;
  double value(const ConstVectorRef& x) override;
  void gradient(const ConstVectorRef& x, VectorRef grad) override;
  bool has_hessian() const override { return true; }
  SparsityPattern hessian_sparsity() const override;
  void hessian_values(const ConstVectorRef& x, double factor, VectorRef values) override;

 private:
  Matrix h_;
  Vector c_;
  double d_;
  std::vector<Index> rows_, cols_;  // structural nonzeros of the lower triangle
  Vector hx_;
};

// lower <= A x <= upper with hand-written (constant) Jacobian; is_linear(). The pattern
// holds the nonzeros of A, declared row by row (not canonical: the problem sorts it).
class LinearConstraints final : public nlp::ConstraintSet {
 public:
  LinearConstraints(std::string name, Matrix a, Vector lower, Vector upper);
  void bounds(VectorRef lower, VectorRef upper) const override;
  bool is_linear() const override { return true; }
  void evaluate(const ConstVectorRef& x, VectorRef g) override;
  SparsityPattern jacobian_sparsity() const override;
  void jacobian_values(const ConstVectorRef& x, VectorRef values) override;

 private:
  Matrix a_;
  Vector lower_, upper_;
  std::vector<Index> rows_, cols_;
};

// Affine residuals r = A x - b as a least-squares term (weight * |r|^2, exact Hessian
// 2 weight A^T A): hand-written, is_affine().
class AffineResidual final : public nlp::LeastSquaresTerm {
 public:
  AffineResidual(std::string name, Matrix a, Vector b, double weight = 1.0);
  bool is_affine() const override { return true; }
  void residual(const ConstVectorRef& x, VectorRef r) override;
  SparsityPattern residual_jacobian_sparsity() const override;
  void residual_jacobian_values(const ConstVectorRef& x, VectorRef values) override;

 private:
  Matrix a_;
  Vector b_;
  std::vector<Index> rows_, cols_;
};

// Shorthands for AutoDiff components on the single variable set "x".
template <int N, class F>
std::shared_ptr<nlp::CostTerm> ad_cost(std::string name, F f = F{}) {
  return std::make_shared<nlp::AutoDiffCost<N, F>>(std::move(name), std::vector<std::string>{"x"},
                                                   f);
}

template <int NR, int N, class F>
std::shared_ptr<nlp::ConstraintSet> ad_constraint(std::string name,
                                                  Eigen::Matrix<double, NR, 1> lower,
                                                  Eigen::Matrix<double, NR, 1> upper, F f = F{},
                                                  bool linear = false) {
  return std::make_shared<nlp::AutoDiffConstraint<NR, N, F>>(
      std::move(name), std::vector<std::string>{"x"}, lower, upper, f, linear);
}

template <int NR>
Eigen::Matrix<double, NR, 1> zeros() {
  return Eigen::Matrix<double, NR, 1>::Zero();
}
template <int NR>
Eigen::Matrix<double, NR, 1> infinities() {
  return Eigen::Matrix<double, NR, 1>::Constant(kInfinity);
}

// Registration, one function per source file, in hs_registry.cpp's order.
void add_unconstrained(std::vector<HsProblem>& out);  // HS1-5, HS25, HS38, HS45
void add_equality(std::vector<HsProblem>& out);       // HS6, 7, 26, 27, 39, 40
void add_linear(std::vector<HsProblem>& out);         // HS21, 28, 35-37, 44, 48-52, 76
void add_mixed(std::vector<HsProblem>& out);          // HS10-12, 14, 43, 65, 71, 100
void add_small(std::vector<HsProblem>& out);          // HS15-34: two and three variables
void add_medium(std::vector<HsProblem>& out);         // HS41-104
void add_scaled(std::vector<HsProblem>& out);         // HS105-110: badly scaled
void add_scaled_large(std::vector<HsProblem>& out);   // HS111-119

}  // namespace ppfc::testing::hs::detail
