// gpsqp: the SPD factor of the QP Hessian (dense Eigen LLT or sparse CHOLMOD) and the
// QP metric built on it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "gpsqp_internal.hpp"

namespace ppfc::solvers::gpsqp {

namespace {
// Smallest accepted ratio of squared pivots: a factor closer to singular than this is
// treated as not positive definite (and regularised by the caller).
constexpr double kPivotRatio = 1e-14;
// Largest dense size factored by the unblocked algorithm.
constexpr Index kUnblockedMax = 128;
}  // namespace

SpdFactor::~SpdFactor() {
  if (cc_started_) {
    if (factor_ != nullptr) cholmod_free_factor(&factor_, &cc_);
    cholmod_finish(&cc_);
  }
}

void SpdFactor::setup_dense(Index n) {
  sparse_ = false;
  n_ = n;
  h_.setZero(n, n);
  hs_.setZero(n, n);
  h_factored_.setZero(n, n);
  shift_w_.setOnes(n);
  tmp_.setZero(n);
  factor_ok_ = false;
}

void SpdFactor::setup_sparse(Index n, std::vector<Index> col_ptr, std::vector<Index> row) {
  sparse_ = true;
  n_ = n;
  cp_ = std::move(col_ptr);
  ri_ = std::move(row);
  shift_w_.setOnes(n);
  diag_.assign(uz(n), -1);
  for (Index j = 0; j < n; ++j) {
    for (Index k = cp_[uz(j)]; k < cp_[uz(j) + 1]; ++k) {
      if (ri_[uz(k)] == j) diag_[uz(j)] = k;
    }
    if (diag_[uz(j)] < 0) throw std::logic_error("gpsqp: sparse Hessian pattern lacks a diagonal");
  }
  const Index nnz = cp_[uz(n)];
  hv_.setZero(nnz);
  hs_values_.setZero(nnz);
  hv_factored_.setZero(nnz);
  tmp_.setZero(n);
  if (!cc_started_) {
    cholmod_start(&cc_);
    cc_started_ = true;
  }
  if (factor_ != nullptr) cholmod_free_factor(&factor_, &cc_);
  cc_.print = 0;
  cc_.error_handler = nullptr;
  cc_.supernodal = CHOLMOD_SIMPLICIAL;
  cc_.final_ll = 1;
  cholmod_sparse a = shifted_view();
  factor_ = cholmod_analyze(&a, &cc_);
  if (factor_ == nullptr) throw std::runtime_error("gpsqp: CHOLMOD analysis failed");
  // A first factorisation of the identity sizes the numeric factor once.
  for (Index j = 0; j < n; ++j) hv_[diag_[uz(j)]] = 1.0;
  factor(0.0);
  hv_.setZero();
  factor_ok_ = false;
}

cholmod_sparse SpdFactor::shifted_view() {
  cholmod_sparse a{};
  a.nrow = a.ncol = static_cast<std::size_t>(n_);
  a.nzmax = static_cast<std::size_t>(cp_[uz(n_)]);
  a.p = cp_.data();
  a.i = ri_.data();
  a.x = hs_values_.data();
  a.stype = -1;  // lower triangle
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  return a;
}

double SpdFactor::max_abs_diagonal() const {
  double m = 0.0;
  if (sparse_) {
    for (Index j = 0; j < n_; ++j) m = std::max(m, std::abs(hv_[diag_[uz(j)]]));
  } else if (n_ > 0) {
    m = h_.diagonal().cwiseAbs().maxCoeff();
  }
  return m;
}

void SpdFactor::set_shift_metric(const Vector& x, bool relative) {
  bool changed = false;
  for (Index j = 0; j < n_; ++j) {
    const double w = relative ? 1.0 / std::max(1.0, x[j] * x[j]) : 1.0;
    changed = changed || w != shift_w_[j];
    shift_w_[j] = w;
  }
  // An unchanged metric keeps the factor for reuse (re-solves of one QP).
  if (changed) factor_ok_ = false;
}

bool SpdFactor::factor(double shift) {
  if (factor_ok_ && shift == shift_ && (sparse_ ? hv_ == hv_factored_ : h_ == h_factored_)) {
    ++reused_;
    return true;
  }
  shift_ = shift;
  ++factorizations_;
  if (!sparse_) {
    h_factored_ = h_;
    hs_ = h_;
    hs_.diagonal() += shift * shift_w_;
    // In place, L in the lower triangle of hs_. Small matrices use the unblocked column
    // algorithm (gemv updates): at n = 56 Eigen's blocked LLT spent most of its time in
    // the overhead of small matrix products. Larger ones use the blocked algorithm.
    using Llt = Eigen::internal::llt_inplace<double, Eigen::Lower>;
    factor_ok_ = (n_ <= kUnblockedMax ? Llt::unblocked(hs_) : Llt::blocked(hs_)) < 0;
    if (factor_ok_ && n_ > 0) {
      const auto dg = hs_.diagonal().cwiseAbs2();
      factor_ok_ = dg.minCoeff() > kPivotRatio * dg.maxCoeff();
    }
    return factor_ok_;
  }
  hv_factored_ = hv_;
  hs_values_ = hv_;
  for (Index j = 0; j < n_; ++j) hs_values_[diag_[uz(j)]] += shift * shift_w_[j];
  cholmod_sparse a = shifted_view();
  const int ok = cholmod_factorize(&a, factor_, &cc_);
  factor_ok_ = ok != 0 && cc_.status == CHOLMOD_OK &&
               factor_->minor == static_cast<std::size_t>(n_) && factor_->is_super == 0;
  if (factor_ok_ && n_ > 0) {
    const auto* lp = static_cast<const int*>(factor_->p);
    const auto* lx = static_cast<const double*>(factor_->x);
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (Index j = 0; j < n_; ++j) {
      const double v = lx[lp[j]];
      const double piv = factor_->is_ll != 0 ? v * v : v;
      lo = std::min(lo, piv);
      hi = std::max(hi, piv);
    }
    factor_ok_ = lo > kPivotRatio * hi;
  }
  return factor_ok_;
}

namespace {

// The arrays of CHOLMOD's simplicial factor L (int indices, double values): the
// permutation, column pointers, row indices, column counts and values.
struct SimplicialView {
  const int *perm, *p, *i, *nz;
  const double* x;
};
SimplicialView simplicial_view(const cholmod_factor& f) {
  return {static_cast<const int*>(f.Perm), static_cast<const int*>(f.p),
          static_cast<const int*>(f.i), static_cast<const int*>(f.nz),
          static_cast<const double*>(f.x)};
}

}  // namespace

void SpdFactor::lsolve(double* v) const {
  if (!sparse_) {
    Eigen::Map<Vector> m(v, n_);
    hs_.triangularView<Eigen::Lower>().solveInPlace(m);
    return;
  }
  const auto [perm, lp, li, lnz, lx] = simplicial_view(*factor_);
  double* y = tmp_.data();
  for (Index i = 0; i < n_; ++i) y[i] = v[perm[i]];
  const bool ll = factor_->is_ll != 0;
  for (Index j = 0; j < n_; ++j) {
    const int p0 = lp[j];
    const int p1 = p0 + lnz[j];
    double yj = y[j];
    if (yj == 0.0) continue;  // sparse right-hand sides (constraint normals)
    if (ll) yj /= lx[p0];
    y[j] = yj;
    for (int k = p0 + 1; k < p1; ++k) y[li[k]] -= lx[k] * yj;
  }
  if (!ll) {
    for (Index j = 0; j < n_; ++j) y[j] /= std::sqrt(lx[lp[j]]);
  }
  for (Index i = 0; i < n_; ++i) v[i] = y[i];
}

void SpdFactor::ltsolve(double* v) const {
  if (!sparse_) {
    Eigen::Map<Vector> m(v, n_);
    hs_.triangularView<Eigen::Lower>().transpose().solveInPlace(m);
    return;
  }
  const auto [perm, lp, li, lnz, lx] = simplicial_view(*factor_);
  double* y = tmp_.data();
  for (Index i = 0; i < n_; ++i) y[i] = v[i];
  const bool ll = factor_->is_ll != 0;
  if (!ll) {
    for (Index j = 0; j < n_; ++j) y[j] /= std::sqrt(lx[lp[j]]);
  }
  for (Index j = n_ - 1; j >= 0; --j) {
    const int p0 = lp[j];
    const int p1 = p0 + lnz[j];
    double s = y[j];
    for (int k = p0 + 1; k < p1; ++k) s -= lx[k] * y[li[k]];
    y[j] = ll ? s / lx[p0] : s;
  }
  for (Index i = 0; i < n_; ++i) v[perm[i]] = y[i];
}

void SpdFactor::multiply(const double* x, double* y) const {
  Eigen::Map<const Vector> xm(x, n_);
  Eigen::Map<Vector> ym(y, n_);
  if (!sparse_) {
    ym.noalias() = h_ * xm;
    ym += shift_ * shift_w_.cwiseProduct(xm);
    return;
  }
  ym = shift_ * shift_w_.cwiseProduct(xm);
  for (Index j = 0; j < n_; ++j) {
    for (Index k = cp_[uz(j)]; k < cp_[uz(j) + 1]; ++k) {
      const Index i = ri_[uz(k)];
      ym[i] += hv_[k] * xm[j];
      if (i != j) ym[j] += hv_[k] * xm[i];
    }
  }
}

void Metric::lsolve(double* v) const {
  if (factor != nullptr) factor->lsolve(v);
  const double s = 1.0 / std::sqrt(tail_diag);
  for (Index i = base; i < base + tail; ++i) v[i] *= s;
}

void Metric::ltsolve(double* v) const {
  if (factor != nullptr) factor->ltsolve(v);
  const double s = 1.0 / std::sqrt(tail_diag);
  for (Index i = base; i < base + tail; ++i) v[i] *= s;
}

void Metric::multiply(const double* x, double* y) const {
  if (factor != nullptr) {
    factor->multiply(x, y);
  } else {
    for (Index i = 0; i < base; ++i) y[i] = x[i];
  }
  for (Index i = base; i < base + tail; ++i) y[i] = tail_diag * x[i];
}

void QpData::resize(Index dim, Index rows) {
  c.setZero(dim);
  var_lo.setZero(dim);
  var_hi.setZero(dim);
  row_lo.setZero(rows);
  row_hi.setZero(rows);
}

}  // namespace ppfc::solvers::gpsqp
