#include "ppfc/nlp/components.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ppfc::nlp {

// --- VariableSet -----------------------------------------------------------------------

VariableSet::VariableSet(std::string name, Index size)
    : name_(std::move(name)),
      lower_(Vector::Constant(std::max<Index>(size, 0), -kInfinity)),
      upper_(Vector::Constant(std::max<Index>(size, 0), kInfinity)),
      initial_(Vector::Zero(std::max<Index>(size, 0))) {
  if (size < 0) throw ProblemError("variable set '" + name_ + "' has a negative size");
}

VariableSet::VariableSet(std::string name, Vector lower, Vector upper, Vector initial)
    : name_(std::move(name)),
      lower_(std::move(lower)),
      upper_(std::move(upper)),
      initial_(std::move(initial)) {
  if (lower_.size() != initial_.size() || upper_.size() != initial_.size()) {
    throw ProblemError("variable set '" + name_ + "': bounds and initial values differ in size");
  }
}

void VariableSet::set_bounds(const ConstVectorRef& lower, const ConstVectorRef& upper) {
  if (lower.size() != size() || upper.size() != size()) {
    throw ProblemError("variable set '" + name_ + "': bounds of size " +
                       std::to_string(lower.size()) + "/" + std::to_string(upper.size()) +
                       ", expected " + std::to_string(size()));
  }
  lower_ = lower;
  upper_ = upper;
}

void VariableSet::set_initial(const ConstVectorRef& initial) {
  if (initial.size() != size()) {
    throw ProblemError("variable set '" + name_ + "': initial values of size " +
                       std::to_string(initial.size()) + ", expected " + std::to_string(size()));
  }
  initial_ = initial;
}

// --- Component, ConstraintSet, CostTerm ---------------------------------------------------

Component::Component(std::string name, std::vector<std::string> dependencies)
    : name_(std::move(name)), dependencies_(std::move(dependencies)) {}

ConstraintSet::ConstraintSet(std::string name, Index rows, std::vector<std::string> dependencies)
    : Component(std::move(name), std::move(dependencies)), rows_(rows) {
  if (rows < 0) throw ProblemError("constraint set '" + this->name() + "' has negative rows");
}

SparsityPattern ConstraintSet::hessian_sparsity() const {
  SparsityPattern p;
  p.rows = p.cols = local_size();
  return p;
}

void ConstraintSet::hessian_values(const ConstVectorRef&, const ConstVectorRef&, VectorRef) {}

SparsityPattern CostTerm::hessian_sparsity() const {
  SparsityPattern p;
  p.rows = p.cols = local_size();
  return p;
}

void CostTerm::hessian_values(const ConstVectorRef&, double, VectorRef) {}

// --- LeastSquaresTerm ----------------------------------------------------------------------

LeastSquaresTerm::LeastSquaresTerm(std::string name, Index residual_size,
                                   std::vector<std::string> dependencies)
    : CostTerm(std::move(name), std::move(dependencies)),
      residual_size_(residual_size),
      residual_weights_(Vector::Ones(residual_size)) {
  if (residual_size < 0) {
    throw ProblemError("least-squares term '" + this->name() + "' has a negative residual size");
  }
}

void LeastSquaresTerm::set_weight(double weight) {
  if (!std::isfinite(weight) || weight < 0.0) {
    throw ProblemError("least-squares term '" + name() + "': weight must be finite and >= 0");
  }
  weight_ = weight;
}

void LeastSquaresTerm::set_residual_weights(const ConstVectorRef& weights) {
  if (weights.size() != residual_size_ || !weights.allFinite() || (weights.array() < 0).any()) {
    throw ProblemError("least-squares term '" + name() + "': residual weights must be " +
                       std::to_string(residual_size_) + " finite values >= 0");
  }
  residual_weights_ = weights;
}

bool CostTerm::add_gauss_newton_dense(const ConstVectorRef&, double, MatrixRef) {
  return false;
}

void LeastSquaresTerm::residual_and_jacobian(const ConstVectorRef& x, VectorRef r,
                                             VectorRef values) {
  residual(x, r);
  residual_jacobian_values(x, values);
}

SparsityPattern LeastSquaresTerm::residual_hessian_sparsity() const {
  SparsityPattern p;
  p.rows = p.cols = local_size();
  return p;
}

void LeastSquaresTerm::residual_hessian_values(const ConstVectorRef&, const ConstVectorRef&,
                                               VectorRef) {}

void LeastSquaresTerm::on_bind() {
  jac_pattern_ = residual_jacobian_sparsity();
  if (jac_pattern_.rows != residual_size_ || jac_pattern_.cols != local_size()) {
    throw ProblemError("least-squares term '" + name() + "': residual Jacobian pattern is " +
                       std::to_string(jac_pattern_.rows) + " x " +
                       std::to_string(jac_pattern_.cols) + ", expected " +
                       std::to_string(residual_size_) + " x " + std::to_string(local_size()));
  }
  jac_pattern_.validate("least-squares term '" + name() + "' residual Jacobian");

  // Gauss-Newton pattern: every pair of entries in one residual row.
  std::vector<std::vector<Index>> entries_of_row(static_cast<std::size_t>(residual_size_));
  for (Index k = 0; k < jac_pattern_.nnz(); ++k) {
    entries_of_row[static_cast<std::size_t>(jac_pattern_.row[static_cast<std::size_t>(k)])]
        .push_back(k);
  }
  PatternBuilder builder(local_size(), local_size());
  gn_pair_a_.clear();
  gn_pair_b_.clear();
  for (const auto& entries : entries_of_row) {
    for (Index a : entries) {
      for (Index b : entries) {
        const Index ca = jac_pattern_.col[static_cast<std::size_t>(a)];
        const Index cb = jac_pattern_.col[static_cast<std::size_t>(b)];
        if (ca < cb) continue;  // lower triangle: row index ca >= column index cb
        builder.add(ca, cb);
        gn_pair_a_.push_back(a);
        gn_pair_b_.push_back(b);
      }
    }
  }
  gn_pattern_ = builder.build(gn_pair_pos_);
  // Pick the cheaper assembly: the pair list costs one indirect multiply-add per pair,
  // the dense product about rows * cols^2 / 2 vectorised ones.
  const double dense_cost = 0.5 * static_cast<double>(residual_size_) * local_size() * local_size();
  gn_dense_ = local_size() > 0 && dense_cost < 4.0 * static_cast<double>(gn_pair_a_.size());
  if (gn_dense_) {
    jac_dense_.setZero(residual_size_, local_size());
    gn_dense_matrix_.setZero(local_size(), local_size());
  }
  // Column span of every row; the row-wise rank-1 updates pay when the spans cover at
  // most half of what the full product would touch.
  row_begin_.assign(static_cast<std::size_t>(residual_size_), local_size());
  row_end_.assign(static_cast<std::size_t>(residual_size_), 0);
  for (Index k = 0; k < jac_pattern_.nnz(); ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const auto i = static_cast<std::size_t>(jac_pattern_.row[uk]);
    row_begin_[i] = std::min(row_begin_[i], jac_pattern_.col[uk]);
    row_end_[i] = std::max(row_end_[i], jac_pattern_.col[uk] + 1);
  }
  double spans = 0.0;
  for (std::size_t i = 0; i < row_begin_.size(); ++i) {
    const double len = std::max<Index>(0, row_end_[i] - row_begin_[i]);
    spans += len * len;
  }
  gn_rowwise_ =
      gn_dense_ && spans <= 0.5 * static_cast<double>(residual_size_) * local_size() * local_size();
  gn_cache_weight_ = -1.0;

  // Exact pattern: GN plus the residuals' own second derivatives.
  PatternBuilder exact(local_size(), local_size());
  for (Index k = 0; k < gn_pattern_.nnz(); ++k) {
    exact.add(gn_pattern_.row[static_cast<std::size_t>(k)],
              gn_pattern_.col[static_cast<std::size_t>(k)]);
  }
  rh_pattern_ = SparsityPattern{};
  if (has_residual_hessian()) {
    rh_pattern_ = residual_hessian_sparsity();
    rh_pattern_.validate("least-squares term '" + name() + "' residual Hessian", true);
    for (Index k = 0; k < rh_pattern_.nnz(); ++k) {
      exact.add(rh_pattern_.row[static_cast<std::size_t>(k)],
                rh_pattern_.col[static_cast<std::size_t>(k)]);
    }
  }
  std::vector<Index> pos;
  exact_pattern_ = exact.build(pos);
  gn_to_exact_.assign(pos.begin(), pos.begin() + gn_pattern_.nnz());
  rh_to_exact_.assign(pos.begin() + gn_pattern_.nnz(), pos.end());

  r_.setZero(residual_size_);
  jac_.setZero(jac_pattern_.nnz());
  coeff_.setZero(residual_size_);
  gn_values_.setZero(gn_pattern_.nnz());
  rh_values_.setZero(rh_pattern_.nnz());
  r_point_ = jac_point_ = 0;
}

void LeastSquaresTerm::update(const ConstVectorRef& x, bool need_jacobian) {
  const std::uint64_t id = point_id();
  if (need_jacobian) {
    if (id != 0 && jac_point_ == id && r_point_ == id) return;
    residual_and_jacobian(x, r_, jac_);
    r_point_ = jac_point_ = id;
  } else {
    if (id != 0 && r_point_ == id) return;
    residual(x, r_);
    r_point_ = id;
  }
}

const Vector& LeastSquaresTerm::residual_at(const ConstVectorRef& x) {
  update(x, false);
  return r_;
}

const Vector& LeastSquaresTerm::jacobian_at(const ConstVectorRef& x) {
  update(x, true);
  return jac_;
}

double LeastSquaresTerm::value(const ConstVectorRef& x) {
  update(x, false);
  return weight_ * (residual_weights_.array() * r_.array().square()).sum();
}

void LeastSquaresTerm::gradient(const ConstVectorRef& x, VectorRef grad) {
  update(x, true);
  grad.setZero();
  coeff_.array() = 2.0 * weight_ * residual_weights_.array() * r_.array();  // per row
  for (Index k = 0; k < jac_pattern_.nnz(); ++k) {
    const auto uk = static_cast<std::size_t>(k);
    grad[jac_pattern_.col[uk]] += coeff_[jac_pattern_.row[uk]] * jac_[k];
  }
}

void LeastSquaresTerm::gauss_newton_values(const ConstVectorRef& x, double factor,
                                           VectorRef values) {
  if (is_affine() && gn_cache_weight_ == weight_ && gn_cache_weights_ == residual_weights_) {
    values = factor * gn_cache_;  // constant: J does not depend on x
    return;
  }
  update(x, true);
  const double scale = 2.0 * weight_ * factor;
  if (gn_dense_) {
    jac_dense_.setZero();
    for (Index k = 0; k < jac_pattern_.nnz(); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      jac_dense_(jac_pattern_.row[uk], jac_pattern_.col[uk]) =
          std::sqrt(residual_weights_[jac_pattern_.row[uk]]) * jac_[k];
    }
    gn_dense_matrix_.setZero();
    gn_dense_matrix_.selfadjointView<Eigen::Lower>().rankUpdate(jac_dense_.transpose(), scale);
    for (Index k = 0; k < gn_pattern_.nnz(); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      values[k] = gn_dense_matrix_(gn_pattern_.row[uk], gn_pattern_.col[uk]);
    }
  } else {
    values.setZero();
    for (std::size_t p = 0; p < gn_pair_a_.size(); ++p) {
      const Index a = gn_pair_a_[p], b = gn_pair_b_[p];
      const Index i = jac_pattern_.row[static_cast<std::size_t>(a)];
      values[gn_pair_pos_[p]] += scale * residual_weights_[i] * jac_[a] * jac_[b];
    }
  }
  if (is_affine() && factor != 0.0) {
    gn_cache_ = values / factor;
    gn_cache_weight_ = weight_;
    gn_cache_weights_ = residual_weights_;
  }
}

bool LeastSquaresTerm::add_gauss_newton_dense(const ConstVectorRef& x, double factor, MatrixRef H) {
  if (is_affine()) {
    // Constant: the cached values (computed once per weight), added at their positions.
    if (gn_cache_weight_ != weight_ || gn_cache_weights_ != residual_weights_) {
      gauss_newton_values(x, 1.0, gn_values_);
    }
    if (gn_cache_weight_ == weight_ && gn_cache_weights_ == residual_weights_) {
      for (Index k = 0; k < gn_pattern_.nnz(); ++k) {
        const auto uk = static_cast<std::size_t>(k);
        H(gn_pattern_.row[uk], gn_pattern_.col[uk]) += factor * gn_cache_[k];
      }
      return true;
    }
  }
  update(x, true);
  const double scale = 2.0 * weight_ * factor;
  if (gn_dense_) {
    if (gn_rowwise_) {
      // J scattered as is (entries outside the pattern stay zero), then per row one
      // rank-1 update of the block of H its span covers, weighted by w_i: in place, no
      // gather and no scatter.
      for (Index k = 0; k < jac_pattern_.nnz(); ++k) {
        const auto uk = static_cast<std::size_t>(k);
        jac_dense_(jac_pattern_.row[uk], jac_pattern_.col[uk]) = jac_[k];
      }
      for (Index i = 0; i < residual_size_; ++i) {
        const Index b = row_begin_[static_cast<std::size_t>(i)];
        const Index len = row_end_[static_cast<std::size_t>(i)] - b;
        const double wi = residual_weights_[i];
        if (len <= 0 || wi == 0.0) continue;
        H.block(b, b, len, len)
            .selfadjointView<Eigen::Lower>()
            .rankUpdate(jac_dense_.row(i).segment(b, len).transpose(), scale * wi);
      }
      return true;
    }
    // Rows scaled by sqrt(w_i), then one rank update of H's lower triangle.
    coeff_ = residual_weights_.cwiseSqrt();
    for (Index k = 0; k < jac_pattern_.nnz(); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      jac_dense_(jac_pattern_.row[uk], jac_pattern_.col[uk]) =
          coeff_[jac_pattern_.row[uk]] * jac_[k];
    }
    H.selfadjointView<Eigen::Lower>().rankUpdate(jac_dense_.transpose(), scale);
    return true;
  }
  for (std::size_t p = 0; p < gn_pair_a_.size(); ++p) {
    const Index a = gn_pair_a_[p], b = gn_pair_b_[p];
    const Index i = jac_pattern_.row[static_cast<std::size_t>(a)];
    H(jac_pattern_.col[static_cast<std::size_t>(a)],
      jac_pattern_.col[static_cast<std::size_t>(b)]) +=
        scale * residual_weights_[i] * jac_[a] * jac_[b];
  }
  return true;
}

SparsityPattern LeastSquaresTerm::hessian_sparsity() const {
  return exact_pattern_;
}

void LeastSquaresTerm::hessian_values(const ConstVectorRef& x, double factor, VectorRef values) {
  gauss_newton_values(x, factor, gn_values_);
  values.setZero();
  for (Index k = 0; k < gn_values_.size(); ++k) {
    values[gn_to_exact_[static_cast<std::size_t>(k)]] += gn_values_[k];
  }
  if (!has_residual_hessian() || rh_pattern_.nnz() == 0) return;
  coeff_ = (2.0 * weight_ * factor) * residual_weights_.cwiseProduct(r_);
  residual_hessian_values(x, coeff_, rh_values_);
  for (Index k = 0; k < rh_values_.size(); ++k) {
    values[rh_to_exact_[static_cast<std::size_t>(k)]] += rh_values_[k];
  }
}

}  // namespace ppfc::nlp
