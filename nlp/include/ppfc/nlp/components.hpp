#pragma once
// The composable pieces of a problem (in the spirit of ifopt): variable sets, constraint
// sets and cost terms. A component names the variable sets it depends on; it works in
// *local* coordinates, the concatenation of those sets in the order named, so that it
// never needs to know where they sit in the full x. CompositeProblem maps local to
// global indices once, when it is finalised.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ppfc/nlp/sparsity.hpp"
#include "ppfc/nlp/types.hpp"

namespace ppfc::nlp {

// A named block of variables with bounds and a starting value.
class VariableSet {
 public:
  VariableSet(std::string name, Index size);
  VariableSet(std::string name, Vector lower, Vector upper, Vector initial);

  const std::string& name() const { return name_; }
  Index size() const { return static_cast<Index>(initial_.size()); }
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }
  const Vector& initial() const { return initial_; }
  void set_bounds(const ConstVectorRef& lower, const ConstVectorRef& upper);
  void set_initial(const ConstVectorRef& initial);

 private:
  std::string name_;
  Vector lower_, upper_, initial_;
};

// Common part of constraint sets and cost terms.
class Component {
 public:
  Component(std::string name, std::vector<std::string> dependencies);
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& name() const { return name_; }
  const std::vector<std::string>& dependencies() const { return dependencies_; }
  // Size of the local vector (sum of the dependencies' sizes); set by the problem.
  Index local_size() const { return local_size_; }

  // Called by CompositeProblem once when it is finalised, after local_size() is known
  // and before any pattern is queried: the place to size workspaces.
  virtual void on_bind() {}

  // Identifies the point of the current evaluation: the same number means the same x,
  // so a component may reuse what it computed for that point (residual and Jacobian,
  // say). Increased by the problem whenever x changes.
  std::uint64_t point_id() const { return point_id_; }

 private:
  friend class CompositeProblem;
  std::string name_;
  std::vector<std::string> dependencies_;
  Index local_size_ = 0;
  std::uint64_t point_id_ = 0;
};

// A block of constraint rows  lower <= g(x_local) <= upper.
class ConstraintSet : public Component {
 public:
  ConstraintSet(std::string name, Index rows, std::vector<std::string> dependencies);
  Index rows() const { return rows_; }

  // Bounds may change between solves (e.g. limits relative to the current state);
  // CompositeProblem::refresh_bounds() reads them again.
  virtual void bounds(VectorRef lower, VectorRef upper) const = 0;
  // Affine in x: zero Hessian, and a feasible-path solver keeps it satisfied.
  virtual bool is_linear() const { return false; }

  virtual void evaluate(const ConstVectorRef& x, VectorRef g) = 0;
  // Local pattern (rows() x local_size()), queried once; values in the same order.
  virtual SparsityPattern jacobian_sparsity() const = 0;
  virtual void jacobian_values(const ConstVectorRef& x, VectorRef values) = 0;

  // Exact Hessian of sum_i lambda_i g_i (lower triangle, local). Linear sets need none.
  virtual bool has_hessian() const { return is_linear(); }
  virtual SparsityPattern hessian_sparsity() const;
  virtual void hessian_values(const ConstVectorRef& x, const ConstVectorRef& lambda,
                              VectorRef values);

 private:
  Index rows_;
};

// A scalar cost term f(x_local), summed into the objective. Terms can be switched off
// (set_active(false)) without changing the problem's structure.
class CostTerm : public Component {
 public:
  using Component::Component;

  virtual double value(const ConstVectorRef& x) = 0;
  // Writes (does not add) the local gradient.
  virtual void gradient(const ConstVectorRef& x, VectorRef grad) = 0;

  // Exact Hessian (lower triangle, local): values of factor * hess f.
  virtual bool has_hessian() const { return false; }
  virtual SparsityPattern hessian_sparsity() const;
  virtual void hessian_values(const ConstVectorRef& x, double factor, VectorRef values);

  // What the term offers in HessianMode::kGaussNewton; plain terms offer their exact
  // Hessian, least-squares terms override with 2 J^T W J.
  virtual bool has_gauss_newton() const { return has_hessian(); }
  virtual SparsityPattern gauss_newton_sparsity() const { return hessian_sparsity(); }
  virtual void gauss_newton_values(const ConstVectorRef& x, double factor, VectorRef values) {
    hessian_values(x, factor, values);
  }
  // Dense form of gauss_newton_values: adds factor * (the Gauss-Newton Hessian) to the
  // lower triangle of H (local_size() x local_size(); the strict upper triangle may be
  // touched too and is ignored) and returns true, or returns false without touching H
  // when not offered (the default; the problem then scatters gauss_newton_values).
  virtual bool add_gauss_newton_dense(const ConstVectorRef& x, double factor, MatrixRef H);

  bool active() const { return active_; }
  void set_active(bool active) { active_ = active; }

 private:
  bool active_ = true;
};

// A weighted least-squares term  f = weight * sum_i w_i r_i(x)^2  (w_i = 1 unless set).
// Subclasses provide the residual and its sparse Jacobian; the term assembles value,
// gradient 2 J^T W r and the Gauss-Newton Hessian 2 J^T W J, reusing the residual and
// Jacobian computed at the same point.
class LeastSquaresTerm : public CostTerm {
 public:
  LeastSquaresTerm(std::string name, Index residual_size, std::vector<std::string> dependencies);

  Index residual_size() const { return residual_size_; }
  double weight() const { return weight_; }
  void set_weight(double weight);
  // Per-residual weights w_i >= 0 (size residual_size()).
  void set_residual_weights(const ConstVectorRef& weights);
  const Vector& residual_weights() const { return residual_weights_; }

  virtual void residual(const ConstVectorRef& x, VectorRef r) = 0;
  virtual SparsityPattern residual_jacobian_sparsity() const = 0;  // residual_size x local
  virtual void residual_jacobian_values(const ConstVectorRef& x, VectorRef values) = 0;
  // Both at once (override when they share work).
  virtual void residual_and_jacobian(const ConstVectorRef& x, VectorRef r, VectorRef values);

  // Second derivatives of the residuals, for the exact Hessian:
  // values of sum_i c_i hess r_i (lower triangle, local). Affine residuals need none.
  virtual bool is_affine() const { return false; }
  virtual bool has_residual_hessian() const { return false; }
  virtual SparsityPattern residual_hessian_sparsity() const;
  virtual void residual_hessian_values(const ConstVectorRef& x, const ConstVectorRef& c,
                                       VectorRef values);

  // The residual and Jacobian at x (cached per point).
  const Vector& residual_at(const ConstVectorRef& x);
  const Vector& jacobian_at(const ConstVectorRef& x);  // values in pattern order
  const SparsityPattern& jacobian_pattern() const { return jac_pattern_; }

  // CostTerm interface, assembled from the residual.
  void on_bind() override;
  double value(const ConstVectorRef& x) final;
  void gradient(const ConstVectorRef& x, VectorRef grad) final;
  bool has_hessian() const final { return is_affine() || has_residual_hessian(); }
  SparsityPattern hessian_sparsity() const final;
  void hessian_values(const ConstVectorRef& x, double factor, VectorRef values) final;
  bool has_gauss_newton() const final { return true; }
  SparsityPattern gauss_newton_sparsity() const final { return gn_pattern_; }
  void gauss_newton_values(const ConstVectorRef& x, double factor, VectorRef values) final;
  bool add_gauss_newton_dense(const ConstVectorRef& x, double factor, MatrixRef H) final;

 private:
  void update(const ConstVectorRef& x, bool need_jacobian);

  Index residual_size_;
  double weight_ = 1.0;
  Vector residual_weights_;
  // Frozen at bind: Jacobian pattern, GN pattern, and for every product J_ia J_ib the
  // pair (a, b) of Jacobian entries and the GN position it adds to.
  SparsityPattern jac_pattern_;
  SparsityPattern gn_pattern_;
  SparsityPattern rh_pattern_;  // residual Hessian pattern
  std::vector<Index> gn_pair_a_, gn_pair_b_, gn_pair_pos_;
  // Dense path for small, dense Jacobians (cheaper than the pair list): J is scattered
  // into jac_dense_, H = J^T W J formed by Eigen, and gathered at the GN positions.
  bool gn_dense_ = false;
  Matrix jac_dense_, gn_dense_matrix_;
  // Row-wise dense path (add_gauss_newton_dense): row i of J only spans the local
  // columns [row_begin_[i], row_end_[i]) (e.g. lower block-triangular Jacobians of a
  // condensed OCP), so H gets one rank-1 update of that block per row.
  bool gn_rowwise_ = false;
  std::vector<Index> row_begin_, row_end_;
  // Affine residuals have a constant GN Hessian: computed once per weight.
  Vector gn_cache_;
  double gn_cache_weight_ = -1.0;
  Vector gn_cache_weights_;
  SparsityPattern exact_pattern_;
  std::vector<Index> gn_to_exact_;  // GN entry -> exact-Hessian position
  std::vector<Index> rh_to_exact_;  // residual-Hessian entry -> exact-Hessian position
  Vector r_, jac_, coeff_, gn_values_, rh_values_;
  // Point ids of the cached residual and Jacobian (0: none; the problem numbers points
  // from 1, so a term used on its own always recomputes).
  std::uint64_t r_point_ = 0, jac_point_ = 0;
};

}  // namespace ppfc::nlp
