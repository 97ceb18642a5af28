// gpsqp: the QP model at an iterate — frozen structure, Hessian assembly, linearised
// constraints — and the counted, timed problem callbacks.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

// --- evaluations ---------------------------------------------------------------------------

double Evaluator::objective(const Vector& x) {
  PhaseTimers::Scope t(timers_, &nlp::SolveTimers::evaluation);
  counters_.function_evaluations += 1;
  return problem_.objective(x);
}

void Evaluator::constraints(const Vector& x, Vector& g) {
  PhaseTimers::Scope t(timers_, &nlp::SolveTimers::evaluation);
  counters_.function_evaluations += 1;
  problem_.constraints(x, g);
}

void Evaluator::gradient(const Vector& x, Vector& grad) {
  PhaseTimers::Scope t(timers_, &nlp::SolveTimers::evaluation);
  counters_.derivative_evaluations += 1;
  problem_.gradient(x, grad);
}

void Evaluator::jacobian(const Vector& x, Vector& jac) {
  PhaseTimers::Scope t(timers_, &nlp::SolveTimers::evaluation);
  counters_.derivative_evaluations += 1;
  problem_.jacobian_values(x, jac);
}

bool Evaluator::hessian_dense(nlp::HessianMode mode, const Vector& x, const Vector& lambda,
                              Matrix& h) {
  PhaseTimers::Scope t(timers_, &nlp::SolveTimers::evaluation);
  const bool done = problem_.hessian_dense(mode, x, 1.0, lambda, h);
  if (done) counters_.derivative_evaluations += 1;
  return done;
}

void Evaluator::hessian_values(nlp::HessianMode mode, const Vector& x, const Vector& lambda,
                               Vector& values) {
  PhaseTimers::Scope t(timers_, &nlp::SolveTimers::evaluation);
  counters_.derivative_evaluations += 1;
  problem_.hessian_values(mode, x, 1.0, lambda, values);
}

// --- iterates --------------------------------------------------------------------------------

void Iterate::resize(Index n, Index m, Index jacobian_nnz) {
  x.setZero(n);
  grad.setZero(n);
  g.setZero(m);
  jac.setZero(jacobian_nnz);
}

void Iterate::swap(Iterate& other) {
  x.swap(other.x);
  grad.swap(other.grad);
  g.swap(other.g);
  jac.swap(other.jac);
  std::swap(f, other.f);
}

void Multipliers::resize(Index n, Index m) {
  lambda.setZero(m);
  z_lower.setZero(n);
  z_upper.setZero(n);
}

void Multipliers::set_zero() {
  lambda.setZero();
  z_lower.setZero();
  z_upper.setZero();
}

void Multipliers::swap(Multipliers& other) {
  lambda.swap(other.lambda);
  z_lower.swap(other.z_lower);
  z_upper.swap(other.z_upper);
}

void read_warm_multipliers(const nlp::SolveResult& result, Index n, Index m,
                           Multipliers& multipliers, ActiveGuess& guess) {
  if (result.lambda.size() != m || result.z_lower.size() != n || result.z_upper.size() != n) {
    throw nlp::ProblemError("warm start: the multipliers have the wrong sizes");
  }
  multipliers.lambda = result.lambda;
  multipliers.z_lower = result.z_lower;
  multipliers.z_upper = result.z_upper;
  for (Index j = 0; j < n; ++j) {
    if (multipliers.z_lower[j] > 0.0) {
      guess.push(j, 1);
    } else if (multipliers.z_upper[j] > 0.0) {
      guess.push(j, -1);
    }
  }
  for (Index r = 0; r < m; ++r) {
    if (multipliers.lambda[r] != 0.0) guess.push(n + r, multipliers.lambda[r] > 0.0 ? -1 : 1);
  }
}

void ActiveGuess::reserve(Index capacity) {
  ids.assign(uz(capacity), 0);
  sigmas.assign(uz(capacity), 0);
  size = 0;
}

// --- structure -------------------------------------------------------------------------------

void check_bounds(const nlp::ProblemStructure& s) {
  for (Index j = 0; j < s.num_variables; ++j) {
    if (!(s.x_lower[j] <= s.x_upper[j]) || s.x_lower[j] == kInf || s.x_upper[j] == -kInf) {
      throw nlp::ProblemError("variable bounds are invalid");
    }
  }
  for (Index r = 0; r < s.num_constraints; ++r) {
    if (!(s.g_lower[r] <= s.g_upper[r]) || s.g_lower[r] == kInf || s.g_upper[r] == -kInf) {
      throw nlp::ProblemError("constraint bounds are invalid");
    }
  }
}

bool QpModel::same_structure(const nlp::ProblemStructure& s, nlp::HessianMode mode,
                             bool quasi_newton, GpsqpOptions::LinearSolver requested) const {
  if (!ready_ || s.num_variables != n_ || s.num_constraints != m_ || mode != mode_ ||
      quasi_newton != quasi_newton_ || requested != requested_) {
    return false;
  }
  if (s.jacobian.row != jac_row_ || s.jacobian.col != jac_col_ || s.linear_constraint != linear_) {
    return false;
  }
  if (!quasi_newton) {
    const auto& h = s.hessian(mode);
    if (h.row != hess_row_ || h.col != hess_col_) return false;
  }
  return true;
}

void QpModel::setup(const nlp::ProblemStructure& s, nlp::HessianMode mode, bool quasi_newton,
                    const GpsqpOptions& o, bool structured) {
  ready_ = false;
  n_ = s.num_variables;
  m_ = s.num_constraints;
  mode_ = mode;
  quasi_newton_ = quasi_newton;
  requested_ = o.linear_solver;
  jac_row_ = s.jacobian.row;
  jac_col_ = s.jacobian.col;
  linear_ = s.linear_constraint;
  all_linear_ = s.all_constraints_linear();
  const nlp::SparsityPattern* hp = quasi_newton ? nullptr : &s.hessian(mode);
  hess_row_ = hp != nullptr ? hp->row : std::vector<Index>{};
  hess_col_ = hp != nullptr ? hp->col : std::vector<Index>{};
  hessian_values_.setZero(hp != nullptr ? hp->nnz() : 0);

  // Linear algebra path.
  const double nnz_lower = hp != nullptr ? hp->nnz() : 0.0;
  const double full_lower = 0.5 * static_cast<double>(n_) * (static_cast<double>(n_) + 1.0);
  bool sparse = false;
  switch (o.linear_solver) {
    case GpsqpOptions::LinearSolver::kDense:
      sparse = false;
      break;
    case GpsqpOptions::LinearSolver::kSparse:
    case GpsqpOptions::LinearSolver::kStructured:
      sparse = true;
      break;
    case GpsqpOptions::LinearSolver::kAuto:
      sparse = structured || (!quasi_newton && n_ >= o.sparse_threshold &&
                              nnz_lower <= o.sparse_max_density * full_lower);
      break;
  }
  hessian_slot_.assign(hess_row_.size(), 0);
  if (sparse) {
    setup_sparse_pattern();
  } else {
    factor.setup_dense(n_);
    saved_h_.setZero(n_, n_);
    normals_outer_.setZero(n_, n_);
    normals_times_bounds_.setZero(n_);
    for (std::size_t k = 0; k < hess_row_.size(); ++k) {
      hessian_slot_[k] = hess_row_[k] + n_ * hess_col_[k];
    }
  }
  normal_.setZero(n_);
  setup_rows();
  ready_ = true;
}

void QpModel::setup_sparse_pattern() {
  // CSC lower pattern = problem pattern + the whole diagonal + the pattern of J'J (for
  // the convexification).
  const Index n = n_;
  const Index m = m_;
  std::vector<std::vector<Index>> colrows(uz(n));
  for (Index j = 0; j < n; ++j) colrows[uz(j)].push_back(j);
  for (std::size_t k = 0; k < hess_row_.size(); ++k) {
    colrows[uz(hess_col_[k])].push_back(hess_row_[k]);
  }
  std::vector<std::vector<Index>> row_cols(uz(m));
  for (std::size_t k = 0; k < jac_row_.size(); ++k)
    row_cols[uz(jac_row_[k])].push_back(jac_col_[k]);
  for (const auto& rc : row_cols) {
    for (Index a : rc) {
      for (Index b : rc) {
        if (a >= b) colrows[uz(b)].push_back(a);
      }
    }
  }
  std::vector<Index> cp(uz(n) + 1, 0), ri;
  for (Index j = 0; j < n; ++j) {
    auto& c = colrows[uz(j)];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    ri.insert(ri.end(), c.begin(), c.end());
    cp[uz(j) + 1] = static_cast<Index>(ri.size());
  }
  auto pos = [&](Index r, Index c) {
    const auto first = ri.begin() + cp[uz(c)];
    const auto last = ri.begin() + cp[uz(c) + 1];
    return static_cast<Index>(std::lower_bound(first, last, r) - ri.begin());
  };
  for (std::size_t k = 0; k < hess_row_.size(); ++k) {
    hessian_slot_[k] = pos(hess_row_[k], hess_col_[k]);
  }
  diagonal_slot_.assign(uz(n), 0);
  for (Index j = 0; j < n; ++j) diagonal_slot_[uz(j)] = pos(j, j);
  // For row r (its CSR entries a, b with col_a >= col_b): position of a_a a_b.
  outer_ptr_.assign(uz(m) + 1, 0);
  outer_slot_.clear();
  outer_a_.clear();
  outer_b_.clear();
  std::vector<Index> count(uz(m) + 1, 0);
  for (Index r : jac_row_) ++count[uz(r) + 1];
  for (Index r = 0; r < m; ++r) count[uz(r) + 1] += count[uz(r)];
  for (Index r = 0; r < m; ++r) {
    const auto& rc = row_cols[uz(r)];  // in CSC (column) order = CSR order of qp.a
    for (std::size_t ia = 0; ia < rc.size(); ++ia) {
      for (std::size_t ib = 0; ib <= ia; ++ib) {
        outer_slot_.push_back(pos(std::max(rc[ia], rc[ib]), std::min(rc[ia], rc[ib])));
        outer_a_.push_back(count[uz(r)] + static_cast<Index>(ia));
        outer_b_.push_back(count[uz(r)] + static_cast<Index>(ib));
      }
    }
    outer_ptr_[uz(r) + 1] = static_cast<Index>(outer_slot_.size());
  }
  const auto nnz = static_cast<Index>(ri.size());
  saved_h_values_.setZero(nnz);
  normals_outer_values_.setZero(nnz);
  normals_times_bounds_.setZero(n);
  factor.setup_sparse(n, std::move(cp), std::move(ri));
}

void QpModel::setup_rows() {
  // QP: constraint rows in CSR.
  qp.metric = Metric{&factor, n_, 0, 1.0};
  qp.resize(n_, m_);
  std::vector<Index> count(uz(m_) + 1, 0);
  for (Index r : jac_row_) ++count[uz(r) + 1];
  for (Index r = 0; r < m_; ++r) count[uz(r) + 1] += count[uz(r)];
  qp.a.rows = m_;
  qp.a.cols = n_;
  qp.a.ptr = count;
  qp.a.idx.assign(jac_row_.size(), 0);
  qp.a.val.setZero(static_cast<Index>(jac_row_.size()));
  jac_to_row_.assign(jac_row_.size(), 0);
  std::vector<Index> next(count.begin(), count.end() - 1);
  for (std::size_t k = 0; k < jac_row_.size(); ++k) {
    const Index pos = next[uz(jac_row_[k])]++;
    qp.a.idx[uz(pos)] = jac_col_[k];
    jac_to_row_[k] = pos;
  }
}

// --- Hessian ---------------------------------------------------------------------------------

void QpModel::evaluate_hessian(Evaluator& eval, const Vector& x, const Vector& lambda,
                               bool dense_target) {
  // Dense path: the problem writes the dense matrix itself when it can (no value array,
  // no scatter); otherwise the values are scattered by scatter_hessian().
  dense_done_ = dense_target && eval.hessian_dense(mode_, x, lambda, factor.dense());
  if (!dense_done_) eval.hessian_values(mode_, x, lambda, hessian_values_);
}

void QpModel::scatter_hessian() {
  if (factor.is_sparse()) {
    Vector& hv = factor.sparse_values();
    hv.setZero();
    for (std::size_t k = 0; k < hessian_slot_.size(); ++k) {
      hv[hessian_slot_[k]] += hessian_values_[static_cast<Index>(k)];
    }
    return;
  }
  if (dense_done_) return;
  Matrix& h = factor.dense();
  h.setZero();
  double* hd = h.data();
  for (std::size_t k = 0; k < hessian_slot_.size(); ++k) {
    const double v = hessian_values_[static_cast<Index>(k)];
    hd[hessian_slot_[k]] += v;
    if (hess_row_[k] != hess_col_[k]) hd[hess_col_[k] + n_ * hess_row_[k]] += v;
  }
}

void QpModel::hessian_multiply(const Vector& v, Vector& out) const {
  out.setZero();
  for (std::size_t k = 0; k < hess_row_.size(); ++k) {
    const Index r = hess_row_[k];
    const Index c = hess_col_[k];
    const double h = hessian_values_[static_cast<Index>(k)];
    out[r] += h * v[c];
    if (r != c) out[c] += h * v[r];
  }
}

// --- linearisation ---------------------------------------------------------------------------

void QpModel::load_jacobian(const Vector& jac) {
  for (std::size_t k = 0; k < jac_to_row_.size(); ++k) {
    qp.a.val[jac_to_row_[k]] = jac[static_cast<Index>(k)];
  }
}

void QpModel::linearize(const nlp::ProblemStructure& s, const Iterate& at) {
  qp.c = at.grad;
  load_jacobian(at.jac);
  for (Index r = 0; r < m_; ++r) {
    qp.row_lo[r] = finite(s.g_lower[r]) ? s.g_lower[r] - at.g[r] : -kInf;
    qp.row_hi[r] = finite(s.g_upper[r]) ? s.g_upper[r] - at.g[r] : kInf;
  }
  for (Index j = 0; j < n_; ++j) {
    qp.var_lo[j] = finite(s.x_lower[j]) ? std::min(0.0, s.x_lower[j] - at.x[j]) : -kInf;
    qp.var_hi[j] = finite(s.x_upper[j]) ? std::max(0.0, s.x_upper[j] - at.x[j]) : kInf;
  }
}

void QpModel::stationarity(const Vector& grad, const Vector& jac, const Vector& lambda,
                           const Vector& lower, const Vector& upper, Vector& out) const {
  out = grad;
  for (std::size_t k = 0; k < jac_row_.size(); ++k) {
    out[jac_col_[k]] += lambda[jac_row_[k]] * jac[static_cast<Index>(k)];
  }
  out += upper - lower;
}

}  // namespace ppfc::solvers::gpsqp
