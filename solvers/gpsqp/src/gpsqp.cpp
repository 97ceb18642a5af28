// gpsqp: the SQP outer loop (docs/gpsqp.md): QP model, QP start (projection, Cauchy
// step, warm working set), elastic fallback, l1-merit line search with a second-order
// correction, damped BFGS, convergence tests and the result.
#include "ppfc/solvers/gpsqp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "gpsqp_internal.hpp"

namespace ppfc::solvers {

namespace gpsqp {
void check_options(const SolverOptions& so, const GpsqpOptions& o);
}  // namespace gpsqp

using namespace gpsqp;  // NOLINT: internal names of this backend

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
bool finite(double v) {
  return std::abs(v) < kInf;
}

struct Failure {
  SolveStatus status;
  const char* message;
};

}  // namespace

struct GpsqpSolver::Impl {
  // --- frozen structure ----------------------------------------------------------------
  bool ready = false;
  Index n = 0, m = 0;
  nlp::HessianMode mode = nlp::HessianMode::kNone;
  bool quasi_newton = false;
  bool sparse = false;
  bool all_linear = false;
  std::vector<Index> jac_row, jac_col, hess_row, hess_col;
  std::vector<bool> linear;
  GpsqpOptions::LinearSolver requested = GpsqpOptions::LinearSolver::kAuto;

  // --- evaluation buffers ----------------------------------------------------------------
  Vector x, xt, grad, gradt, g, gt, jac, jact, hvals;
  Vector lambda, zl, zu;        // current multipliers (Hessian, result)
  Vector lam_qp, zl_qp, zu_qp;  // from the last QP
  Vector stat;                  // stationarity residual
  double f = 0.0, ft = 0.0;

  // --- QP model ------------------------------------------------------------------------
  SpdFactor factor;
  std::vector<Index> hess_pos;  // problem Hessian entry -> dense index / CSC position
  Matrix bfgs;
  Matrix hsave, aa;          // convexification (dense path)
  Vector ab, hsave_s, aa_s;  // (sparse path: values in the factor's CSC order)
  std::vector<Index> diag_pos, jtj_ptr, jtj_pos, jtj_a, jtj_b;
  Vector bs, sv, yv, rv;
  bool bfgs_scaled = false;
  // Gauss-Newton secant correction (dense path): H_GN + S, S by SR1 updates.
  bool secant = false;          // enabled for this structure
  bool secant_pair = false;     // sv, yv hold the last step and gradient change
  bool secant_applied = false;  // S was added to the matrix being factored
  Matrix sr1;
  Vector sr1_r, svr, yvr;  // (reduced QP: S, s and y live in the null space)
  double last_alpha = 1.0;
  double last_shift = 0.0;

  // --- null-space elimination of the linear equalities (feasible path) ----------------
  // d = Z y + dp with Z = P [-B^{-1} N; I] (variable reduction): the QP runs on y with
  // the reduced Hessian Z'HZ; the bounds of the basic variables and the other rows
  // become rows in y. Rebuilt (allocating) only when the equality rows or the Jacobian
  // values change.
  bool reduce = false;        // this solve runs on the reduced QP
  bool reduce_built = false;  // red_eq / red_jac describe the current reduction
  bool reduce_ok = false;     // the current reduction is usable
  Index nr = 0, mb = 0, mi = 0;
  std::vector<char> red_eq;
  Vector red_jac;
  std::vector<Index> eq_rows, basic, kept_rows;  // eq_rows[p] pairs with basic[p]
  std::vector<Index> red_of, orig_of;            // ids: original (n + m) <-> reduced
  std::vector<Index> zptr, zidx;                 // Z by variable (CSR)
  Vector zval;
  Matrix binv;  // B^{-1} (mb x mb)
  SpdFactor rfactor;
  QpData rqp;
  WorkingSet rws;
  QpSolver rqs;
  BlockProjector rproj;
  Vector dr, rdc, rgq, rzero, dp, re, rvb, rv1, hdv, cf;
  QpData qp, qpe;
  std::vector<Index> jac_to_row, jac_to_row_e;
  WorkingSet ws, wse;
  QpSolver qs, qse;
  BlockProjector proj;
  Index num_blocks = 0;
  Vector d, dc, de, zero, gq, row_lo0, row_hi0;
  std::vector<Index> cand_id;
  std::vector<int> cand_sig;
  Index ncand = 0;
  bool elastic_used = false;

  // --- per-solve state -----------------------------------------------------------------
  nlp::SolveCounters counters;
  const GpsqpOptions* o = nullptr;
  const SolverOptions* so = nullptr;
  Stopwatch clock;
  QpSettings qset;  // the QP steps
  QpSettings pset;  // projections (never capped by max_qp_iterations)

  bool same_structure(const nlp::ProblemStructure& s, nlp::HessianMode md, bool qn,
                      GpsqpOptions::LinearSolver req) const;
  void setup(const nlp::ProblemStructure& s, nlp::HessianMode md, bool qn);
  void build_hessian(nlp::Problem& problem);
  void factor_hessian();
  void build_qp(const nlp::ProblemStructure& s);
  QpStatus solve_qp(bool allow_cauchy);
  QpStatus solve_elastic(double rho);
  void take_multipliers(const Vector& y, Index dim);
  void remember_working_set(const WorkingSet& w, Index dim);
  double violation_l1(const nlp::ProblemStructure& s, const Vector& gv) const;
  double violation_inf(const nlp::ProblemStructure& s, const Vector& xv, const Vector& gv) const;
  void stationarity(const Vector& gr, const Vector& jv, const Vector& lam, const Vector& l,
                    const Vector& u);
  void bfgs_update();
  void build_reduction(const nlp::ProblemStructure& s);
  void reduced_hessian();
  void build_reduced_qp();
  void hess_multiply(const Vector& v, Vector& out) const;
};

// --- structure ---------------------------------------------------------------------------

bool GpsqpSolver::Impl::same_structure(const nlp::ProblemStructure& s, nlp::HessianMode md, bool qn,
                                       GpsqpOptions::LinearSolver req) const {
  if (!ready || s.num_variables != n || s.num_constraints != m || md != mode ||
      qn != quasi_newton || req != requested) {
    return false;
  }
  if (s.jacobian.row != jac_row || s.jacobian.col != jac_col || s.linear_constraint != linear) {
    return false;
  }
  if (!qn) {
    const auto& h = s.hessian(md);
    if (h.row != hess_row || h.col != hess_col) return false;
  }
  return true;
}

void GpsqpSolver::Impl::setup(const nlp::ProblemStructure& s, nlp::HessianMode md, bool qn) {
  ready = false;
  n = s.num_variables;
  m = s.num_constraints;
  mode = md;
  quasi_newton = qn;
  requested = o->linear_solver;
  jac_row = s.jacobian.row;
  jac_col = s.jacobian.col;
  linear = s.linear_constraint;
  all_linear = s.all_constraints_linear();
  const nlp::SparsityPattern* hp = qn ? nullptr : &s.hessian(md);
  hess_row = hp != nullptr ? hp->row : std::vector<Index>{};
  hess_col = hp != nullptr ? hp->col : std::vector<Index>{};

  x.setZero(n);
  xt.setZero(n);
  grad.setZero(n);
  gradt.setZero(n);
  stat.setZero(n);
  g.setZero(m);
  gt.setZero(m);
  jac.setZero(s.jacobian.nnz());
  jact.setZero(s.jacobian.nnz());
  hvals.setZero(hp != nullptr ? hp->nnz() : 0);
  lambda.setZero(m);
  lam_qp.setZero(m);
  zl.setZero(n);
  zu.setZero(n);
  zl_qp.setZero(n);
  zu_qp.setZero(n);

  // Linear algebra path.
  const double nnz_lower = hp != nullptr ? hp->nnz() : 0.0;
  const double full_lower = 0.5 * static_cast<double>(n) * (static_cast<double>(n) + 1.0);
  switch (o->linear_solver) {
    case GpsqpOptions::LinearSolver::kDense:
      sparse = false;
      break;
    case GpsqpOptions::LinearSolver::kSparse:
      sparse = true;
      break;
    case GpsqpOptions::LinearSolver::kAuto:
      sparse = !qn && n >= o->sparse_threshold && nnz_lower <= o->sparse_max_density * full_lower;
      break;
  }
  hess_pos.assign(hess_row.size(), 0);
  if (sparse) {
    // CSC lower pattern = problem pattern + the whole diagonal + the pattern of J'J (for
    // the convexification of factor_hessian()).
    std::vector<std::vector<Index>> colrows(uz(n));
    for (Index j = 0; j < n; ++j) colrows[uz(j)].push_back(j);
    for (std::size_t k = 0; k < hess_row.size(); ++k) {
      colrows[uz(hess_col[k])].push_back(hess_row[k]);
    }
    std::vector<std::vector<Index>> row_cols(uz(m));
    for (std::size_t k = 0; k < jac_row.size(); ++k) row_cols[uz(jac_row[k])].push_back(jac_col[k]);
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
    for (std::size_t k = 0; k < hess_row.size(); ++k) hess_pos[k] = pos(hess_row[k], hess_col[k]);
    diag_pos.assign(uz(n), 0);
    for (Index j = 0; j < n; ++j) diag_pos[uz(j)] = pos(j, j);
    // For row r (its CSR entries a, b with col_a >= col_b): position of a_a a_b.
    jtj_ptr.assign(uz(m) + 1, 0);
    jtj_pos.clear();
    jtj_a.clear();
    jtj_b.clear();
    {
      std::vector<Index> count(uz(m) + 1, 0);
      for (Index r : jac_row) ++count[uz(r) + 1];
      for (Index r = 0; r < m; ++r) count[uz(r) + 1] += count[uz(r)];
      for (Index r = 0; r < m; ++r) {
        const auto& rc = row_cols[uz(r)];  // in CSC (column) order = CSR order below
        for (std::size_t ia = 0; ia < rc.size(); ++ia) {
          for (std::size_t ib = 0; ib <= ia; ++ib) {
            jtj_pos.push_back(pos(std::max(rc[ia], rc[ib]), std::min(rc[ia], rc[ib])));
            jtj_a.push_back(count[uz(r)] + static_cast<Index>(ia));
            jtj_b.push_back(count[uz(r)] + static_cast<Index>(ib));
          }
        }
        jtj_ptr[uz(r) + 1] = static_cast<Index>(jtj_pos.size());
      }
    }
    const auto nnz = static_cast<Index>(ri.size());
    hsave_s.setZero(nnz);
    aa_s.setZero(nnz);
    ab.setZero(n);
    factor.setup_sparse(n, std::move(cp), std::move(ri));
  } else {
    factor.setup_dense(n);
    hsave.setZero(n, n);
    aa.setZero(n, n);
    ab.setZero(n);
    for (std::size_t k = 0; k < hess_row.size(); ++k) {
      hess_pos[k] = hess_row[k] + n * hess_col[k];
    }
  }
  if (qn) {
    bfgs.setIdentity(n, n);
    bs.setZero(n);
    rv.setZero(n);
  }
  sv.setZero(n);
  yv.setZero(n);
  // Dense S: on the dense path, or in the null space of the reduced QP (sized there).
  secant = o->gauss_newton_secant && !qn && md == nlp::HessianMode::kGaussNewton;
  sr1.setZero(secant && !sparse ? n : 0, secant && !sparse ? n : 0);
  sr1_r.setZero(secant && !sparse ? n : 0);
  secant_pair = false;

  // QP: constraint rows in CSR.
  qp.metric = Metric{&factor, n, 0, 1.0};
  qp.resize(n, m);
  std::vector<Index> count(uz(m) + 1, 0);
  for (Index r : jac_row) ++count[uz(r) + 1];
  for (Index r = 0; r < m; ++r) count[uz(r) + 1] += count[uz(r)];
  qp.a.rows = m;
  qp.a.cols = n;
  qp.a.ptr = count;
  qp.a.idx.assign(jac_row.size(), 0);
  qp.a.val.setZero(static_cast<Index>(jac_row.size()));
  jac_to_row.assign(jac_row.size(), 0);
  {
    std::vector<Index> next(count.begin(), count.end() - 1);
    for (std::size_t k = 0; k < jac_row.size(); ++k) {
      const Index pos = next[uz(jac_row[k])]++;
      qp.a.idx[uz(pos)] = jac_col[k];
      jac_to_row[k] = pos;
    }
  }
  ws.setup(n, n + m);
  qs.setup(n, m);
  proj.setup(qp.a, n);
  num_blocks = proj.num_blocks();
  d.setZero(n);
  dc.setZero(n);
  zero.setZero(n);
  gq.setZero(n);
  row_lo0.setZero(m);
  row_hi0.setZero(m);
  cand_id.assign(uz(n + m), 0);
  cand_sig.assign(uz(n + m), 0);
  ncand = 0;

  // Elastic QP: variables [d; v; w], rows J d + v - w.
  const Index ne = n + 2 * m;
  qpe.metric = Metric{&factor, n, 2 * m, o->elastic_regularization};
  qpe.resize(ne, m);
  qpe.a.rows = m;
  qpe.a.cols = ne;
  qpe.a.ptr.assign(uz(m) + 1, 0);
  for (Index r = 0; r < m; ++r) qpe.a.ptr[uz(r) + 1] = qp.a.ptr[uz(r) + 1] + 2 * (r + 1);
  qpe.a.idx.assign(jac_row.size() + 2 * uz(m), 0);
  qpe.a.val.setZero(static_cast<Index>(qpe.a.idx.size()));
  for (Index r = 0; r < m; ++r) {
    Index pos = qpe.a.ptr[uz(r)];
    for (Index k = qp.a.ptr[uz(r)]; k < qp.a.ptr[uz(r) + 1]; ++k)
      qpe.a.idx[uz(pos++)] = qp.a.idx[uz(k)];
    qpe.a.idx[uz(pos)] = n + r;
    qpe.a.val[pos++] = 1.0;
    qpe.a.idx[uz(pos)] = n + m + r;
    qpe.a.val[pos] = -1.0;
  }
  jac_to_row_e.assign(jac_row.size(), 0);
  for (std::size_t k = 0; k < jac_row.size(); ++k) {
    const Index r = jac_row[k];
    jac_to_row_e[k] = jac_to_row[k] + 2 * r;
  }
  wse.setup(ne, ne + m);
  qse.setup(ne, m);
  de.setZero(ne);
  last_shift = 0.0;
  bfgs_scaled = false;
  ready = true;
}

// --- QP model ----------------------------------------------------------------------------

void GpsqpSolver::Impl::build_hessian(nlp::Problem& problem) {
  if (quasi_newton) {
    factor.dense() = bfgs;
    return;
  }
  const bool dense = !reduce && !factor.is_sparse();
  // Dense path: the problem writes the dense matrix itself when it can (no value array,
  // no scatter); otherwise the values are scattered below.
  const bool dense_done = dense && problem.hessian_dense(mode, x, 1.0, lambda, factor.dense());
  if (!dense_done) problem.hessian_values(mode, x, 1.0, lambda, hvals);
  if (reduce) {
    reduced_hessian();
    return;
  }
  if (factor.is_sparse()) {
    Vector& hv = factor.sparse_values();
    hv.setZero();
    for (std::size_t k = 0; k < hess_pos.size(); ++k)
      hv[hess_pos[k]] += hvals[static_cast<Index>(k)];
  } else {
    Matrix& h = factor.dense();
    if (!dense_done) {
      h.setZero();
      double* hd = h.data();
      for (std::size_t k = 0; k < hess_pos.size(); ++k) {
        const double v = hvals[static_cast<Index>(k)];
        hd[hess_pos[k]] += v;
        if (hess_row[k] != hess_col[k]) hd[hess_col[k] + n * hess_row[k]] += v;
      }
    }
    secant_applied = false;
    if (secant && sr1.rows() == n) {
      // SR1 on the correction: (H_GN(x) + S+) s = y for the last step s and gradient
      // change y, skipped when the update would be ill-defined.
      if (secant_pair) {
        sr1_r = yv;
        sr1_r.noalias() -= h * sv;
        sr1_r.noalias() -= sr1 * sv;
        const double den = sr1_r.dot(sv);
        if (std::abs(den) > 1e-8 * sr1_r.norm() * sv.norm() && den != 0.0) {
          sr1.noalias() += (sr1_r / den) * sr1_r.transpose();
        }
        secant_pair = false;
      }
      h += sr1;
      secant_applied = true;
    }
  }
}

void GpsqpSolver::Impl::factor_hessian() {
  if (reduce) {
    // Z'HZ: positive semidefinite for Gauss-Newton, so a failure means singular (shift);
    // for exact Hessians a shift also repairs an indefinite reduced Hessian.
    if (rfactor.factor(0.0)) {
      last_shift = 0.0;
      return;
    }
    if (secant_applied) {
      rfactor.dense() -= sr1;
      sr1.setZero();
      secant_applied = false;
      if (rfactor.factor(0.0)) {
        last_shift = 0.0;
        return;
      }
    }
    const double scale = std::max(1.0, rfactor.max_abs_diagonal());
    double shift = std::max(o->regularization_min * scale, last_shift / 4.0);
    while (!rfactor.factor(shift)) {
      shift *= 10.0;
      if (shift > o->regularization_max * scale) {
        throw Failure{SolveStatus::kNumericalFailure,
                      "the reduced QP Hessian could not be made positive definite"};
      }
    }
    last_shift = shift;
    counters.regularizations += 1;
    return;
  }
  if (factor.factor(0.0)) {
    last_shift = 0.0;
    return;
  }
  if (secant_applied) {
    // H_GN + S is not positive definite: forget S and use the Gauss-Newton matrix.
    factor.dense() -= sr1;
    sr1.setZero();
    secant_applied = false;
    if (factor.factor(0.0)) {
      last_shift = 0.0;
      return;
    }
  }
  // Not positive definite. First, augmented-Lagrangian convexification on the predicted
  // active set A (equalities and the previous working set): H + rho sum_A a a', with
  // c - rho sum_A a b, leaves the QP solution unchanged while A stays active, and makes
  // H positive definite for a large enough rho at points satisfying the second-order
  // sufficient conditions (Debreu). Exact Hessians only. Then, if still needed, a
  // diagonal shift.
  // Gauss-Newton (and BFGS) matrices are positive semidefinite by construction: a failed
  // factor means singular, not indefinite, and a small shift is the right repair.
  if (mode == nlp::HessianMode::kExact && !quasi_newton && (ncand > 0 || m > 0)) {
    const bool sp = factor.is_sparse();
    if (sp) {
      hsave_s = factor.sparse_values();
      aa_s.setZero();
    } else {
      hsave = factor.dense();
      aa.setZero();
    }
    ab.setZero();
    bool any = false;
    auto accumulate = [&](Index id, int sig) {
      const double b = sig > 0 ? qp.lo(id) : qp.hi(id);
      if (!finite(b)) return;
      any = true;
      if (sp) {
        if (id < n) {
          aa_s[diag_pos[uz(id)]] += 1.0;
          ab[id] += b;
          return;
        }
        const Index r = id - n;
        for (Index k = jtj_ptr[uz(r)]; k < jtj_ptr[uz(r) + 1]; ++k) {
          aa_s[jtj_pos[uz(k)]] += qp.a.val[jtj_a[uz(k)]] * qp.a.val[jtj_b[uz(k)]];
        }
        qp.a.axpy(r, b, ab.data());
        return;
      }
      gq.setZero();
      WorkingSet::normal(qp, id, 1, gq.data());
      aa.noalias() += gq * gq.transpose();
      ab += b * gq;
    };
    for (Index r = 0; r < m; ++r) {
      if (qp.row_lo[r] == qp.row_hi[r]) accumulate(n + r, 1);
    }
    for (Index c = 0; c < ncand; ++c) {
      const Index id = cand_id[uz(c)];
      if (qp.lo(id) != qp.hi(id)) accumulate(id, cand_sig[uz(c)]);
    }
    if (any) {
      double hmax = 0.0, amax = 0.0;
      if (sp) {
        for (Index j = 0; j < n; ++j) {
          hmax = std::max(hmax, std::abs(hsave_s[diag_pos[uz(j)]]));
          amax = std::max(amax, aa_s[diag_pos[uz(j)]]);
        }
      } else {
        hmax = hsave.diagonal().cwiseAbs().maxCoeff();
        amax = aa.diagonal().maxCoeff();
      }
      const double hscale = std::max(1.0, hmax);
      const double ascale = std::max(1e-12, amax);
      for (double rho = hscale / ascale; rho <= 1e6 * hscale / ascale; rho *= 10.0) {
        if (sp) {
          factor.sparse_values() = hsave_s + rho * aa_s;
        } else {
          factor.dense() = hsave + rho * aa;
        }
        if (factor.factor(0.0)) {
          qp.c -= rho * ab;
          last_shift = 0.0;
          counters.convexifications += 1;
          return;
        }
      }
      if (sp) {
        factor.sparse_values() = hsave_s;
      } else {
        factor.dense() = hsave;
      }
    }
  }
  const double scale = std::max(1.0, factor.max_abs_diagonal());
  double shift = std::max(o->regularization_min * scale, last_shift / 4.0);
  while (!factor.factor(shift)) {
    shift *= 10.0;
    if (shift > o->regularization_max * scale) {
      throw Failure{SolveStatus::kNumericalFailure,
                    "the QP Hessian could not be made positive definite"};
    }
  }
  last_shift = shift;
  counters.regularizations += 1;
}

void GpsqpSolver::Impl::build_qp(const nlp::ProblemStructure& s) {
  qp.c = grad;
  for (std::size_t k = 0; k < jac_to_row.size(); ++k) {
    qp.a.val[jac_to_row[k]] = jac[static_cast<Index>(k)];
  }
  for (Index r = 0; r < m; ++r) {
    qp.row_lo[r] = finite(s.g_lower[r]) ? s.g_lower[r] - g[r] : -kInf;
    qp.row_hi[r] = finite(s.g_upper[r]) ? s.g_upper[r] - g[r] : kInf;
  }
  for (Index j = 0; j < n; ++j) {
    qp.var_lo[j] = finite(s.x_lower[j]) ? std::min(0.0, s.x_lower[j] - x[j]) : -kInf;
    qp.var_hi[j] = finite(s.x_upper[j]) ? std::max(0.0, s.x_upper[j] - x[j]) : kInf;
  }
  if (reduce) build_reduced_qp();
}

// --- null-space elimination ------------------------------------------------------------

void GpsqpSolver::Impl::build_reduction(const nlp::ProblemStructure& s) {
  reduce = false;
  if (o->equality_elimination == GpsqpOptions::EqualityElimination::kNever || !all_linear ||
      quasi_newton || m == 0) {
    return;
  }
  bool same = reduce_built && red_jac.size() == jac.size() && red_jac == jac;
  Index me = 0;
  for (Index r = 0; r < m; ++r) {
    const bool eq = linear[uz(r)] && s.g_lower[r] == s.g_upper[r] && finite(s.g_lower[r]);
    me += eq ? 1 : 0;
    if (same && (red_eq[uz(r)] != 0) != eq) same = false;
  }
  if (same) {
    reduce = reduce_ok;
    return;
  }
  // Rebuild (allocates: only when the equality rows or the Jacobian values changed).
  reduce_built = true;
  reduce_ok = false;
  red_jac = jac;
  red_eq.assign(uz(m), 0);
  if (me == 0) return;
  std::vector<Index> eq_index(uz(m), -1), eq_list;
  for (Index r = 0; r < m; ++r) {
    if (linear[uz(r)] && s.g_lower[r] == s.g_upper[r] && finite(s.g_lower[r])) {
      red_eq[uz(r)] = 1;
      eq_index[uz(r)] = static_cast<Index>(eq_list.size());
      eq_list.push_back(r);
    }
  }
  Matrix ae = Matrix::Zero(me, n);
  for (std::size_t k = 0; k < jac_row.size(); ++k) {
    const Index e = eq_index[uz(jac_row[k])];
    if (e >= 0) ae(e, jac_col[k]) = jac[static_cast<Index>(k)];
  }
  Eigen::FullPivLU<Matrix> lu(ae);
  const Index rank = lu.rank();
  if (rank == 0 || rank >= n) return;
  basic.assign(uz(rank), 0);
  for (Index p = 0; p < rank; ++p) basic[uz(p)] = lu.permutationQ().indices()[p];
  // The independent equality rows: all of them at full row rank, else the pivot columns
  // of a fully pivoted LU of the basic columns' transpose.
  eq_rows.assign(uz(rank), 0);
  if (rank == me) {
    for (Index p = 0; p < rank; ++p) eq_rows[uz(p)] = eq_list[uz(p)];
  } else {
    Matrix bt(rank, me);
    for (Index p = 0; p < rank; ++p) bt.row(p) = ae.col(basic[uz(p)]).transpose();
    Eigen::FullPivLU<Matrix> lr(bt);
    for (Index p = 0; p < rank; ++p) eq_rows[uz(p)] = eq_list[uz(lr.permutationQ().indices()[p])];
  }
  mb = rank;
  nr = n - rank;
  std::vector<Index> pos_of(uz(n), -1);  // basic: p; nonbasic: -(k + 2)
  for (Index p = 0; p < mb; ++p) pos_of[uz(basic[uz(p)])] = p;
  std::vector<Index> nonbasic;
  for (Index j = 0; j < n; ++j) {
    if (pos_of[uz(j)] < 0) {
      pos_of[uz(j)] = -(static_cast<Index>(nonbasic.size()) + 2);
      nonbasic.push_back(j);
    }
  }
  Matrix b(mb, mb), nn(mb, nr);
  for (Index p = 0; p < mb; ++p) {
    const Index e = eq_index[uz(eq_rows[uz(p)])];
    for (Index q = 0; q < mb; ++q) b(p, q) = ae(e, basic[uz(q)]);
    for (Index k = 0; k < nr; ++k) nn(p, k) = ae(e, nonbasic[uz(k)]);
  }
  Eigen::FullPivLU<Matrix> blu(b);
  if (!blu.isInvertible()) return;
  binv = blu.inverse();
  const Matrix zb = -binv * nn;  // exact zeros where B^{-1} N is structurally zero
  zptr.assign(uz(n) + 1, 0);
  zidx.clear();
  std::vector<double> zv;
  for (Index j = 0; j < n; ++j) {
    const Index p = pos_of[uz(j)];
    if (p < 0) {
      zidx.push_back(-p - 2);
      zv.push_back(1.0);
    } else {
      for (Index k = 0; k < nr; ++k) {
        if (zb(p, k) != 0.0) {
          zidx.push_back(k);
          zv.push_back(zb(p, k));
        }
      }
    }
    zptr[uz(j) + 1] = static_cast<Index>(zidx.size());
  }
  zval = Eigen::Map<const Vector>(zv.data(), static_cast<Index>(zv.size()));
  kept_rows.clear();
  for (Index r = 0; r < m; ++r) {
    if (red_eq[uz(r)] == 0) kept_rows.push_back(r);
  }
  mi = static_cast<Index>(kept_rows.size());
  // Reduced rows: the basic variables (rows of Z), then the kept rows (A Z).
  rqp.metric = Metric{&rfactor, nr, 0, 1.0};
  rqp.resize(nr, mb + mi);
  RowMatrix& a = rqp.a;
  a.rows = mb + mi;
  a.cols = nr;
  a.ptr.assign(1, 0);
  a.idx.clear();
  std::vector<double> av;
  for (Index p = 0; p < mb; ++p) {
    const Index j = basic[uz(p)];
    for (Index k = zptr[uz(j)]; k < zptr[uz(j) + 1]; ++k) {
      a.idx.push_back(zidx[uz(k)]);
      av.push_back(zval[k]);
    }
    a.ptr.push_back(static_cast<Index>(a.idx.size()));
  }
  for (std::size_t k = 0; k < jac_to_row.size(); ++k) {
    qp.a.val[jac_to_row[k]] = jac[static_cast<Index>(k)];
  }
  Vector acc = Vector::Zero(nr);
  std::vector<char> touched(uz(nr), 0);
  for (Index i : kept_rows) {
    acc.setZero();
    std::fill(touched.begin(), touched.end(), 0);
    for (Index k = qp.a.ptr[uz(i)]; k < qp.a.ptr[uz(i) + 1]; ++k) {
      const Index j = qp.a.idx[uz(k)];
      const double v = qp.a.val[k];
      for (Index t = zptr[uz(j)]; t < zptr[uz(j) + 1]; ++t) {
        acc[zidx[uz(t)]] += v * zval[t];
        touched[uz(zidx[uz(t)])] = 1;
      }
    }
    for (Index k = 0; k < nr; ++k) {
      if (touched[uz(k)] != 0 && acc[k] != 0.0) {
        a.idx.push_back(k);
        av.push_back(acc[k]);
      }
    }
    a.ptr.push_back(static_cast<Index>(a.idx.size()));
  }
  a.val = Eigen::Map<const Vector>(av.data(), static_cast<Index>(av.size()));
  red_of.assign(uz(n + m), -1);
  orig_of.assign(uz(nr + mb + mi), -1);
  for (Index j = 0; j < n; ++j) {
    const Index p = pos_of[uz(j)];
    red_of[uz(j)] = p < 0 ? -p - 2 : nr + p;
  }
  for (Index q = 0; q < mi; ++q) red_of[uz(n + kept_rows[uz(q)])] = nr + mb + q;
  for (Index id = 0; id < n + m; ++id) {
    if (red_of[uz(id)] >= 0) orig_of[uz(red_of[uz(id)])] = id;
  }
  rfactor.setup_dense(nr);
  rws.setup(nr, nr + mb + mi);
  rqs.setup(nr, mb + mi);
  rproj.setup(rqp.a, nr);
  dr.setZero(nr);
  rdc.setZero(nr);
  rgq.setZero(nr);
  rzero.setZero(nr);
  dp.setZero(n);
  re.setZero(mb);
  rvb.setZero(mb);
  rv1.setZero(mb);
  hdv.setZero(n);
  cf.setZero(n);
  reduce_ok = true;
  reduce = true;
}

void GpsqpSolver::Impl::hess_multiply(const Vector& v, Vector& out) const {
  out.setZero();
  for (std::size_t k = 0; k < hess_row.size(); ++k) {
    const Index r = hess_row[k];
    const Index c = hess_col[k];
    const double h = hvals[static_cast<Index>(k)];
    out[r] += h * v[c];
    if (r != c) out[c] += h * v[r];
  }
}

void GpsqpSolver::Impl::reduced_hessian() {
  // M = Z' H Z from the problem's lower-triangle entries and the rows of Z.
  Matrix& mm = rfactor.dense();
  mm.setZero();
  double* md = mm.data();
  for (std::size_t k = 0; k < hess_row.size(); ++k) {
    const double h = hvals[static_cast<Index>(k)];
    if (h == 0.0) continue;
    const Index r = hess_row[k];
    const Index c = hess_col[k];
    for (Index a = zptr[uz(r)]; a < zptr[uz(r) + 1]; ++a) {
      const double ha = h * zval[a];
      const Index ia = zidx[uz(a)];
      for (Index b = zptr[uz(c)]; b < zptr[uz(c) + 1]; ++b) {
        const double v = ha * zval[b];
        md[ia + nr * zidx[uz(b)]] += v;
        if (r != c) md[zidx[uz(b)] + nr * ia] += v;
      }
    }
  }
  secant_applied = false;
  if (!secant || sr1.rows() != nr) return;
  if (secant_pair) {
    // The same SR1 correction in the null space: s_r = alpha y (the last reduced step),
    // y_r = Z' (change of the Lagrangian gradient).
    svr = last_alpha * dr;
    yvr.setZero();
    for (Index j = 0; j < n; ++j) {
      for (Index k = zptr[uz(j)]; k < zptr[uz(j) + 1]; ++k) yvr[zidx[uz(k)]] += zval[k] * yv[j];
    }
    sr1_r = yvr;
    sr1_r.noalias() -= mm * svr;
    sr1_r.noalias() -= sr1 * svr;
    const double den = sr1_r.dot(svr);
    if (std::abs(den) > 1e-8 * sr1_r.norm() * svr.norm() && den != 0.0) {
      sr1.noalias() += (sr1_r / den) * sr1_r.transpose();
    }
    secant_pair = false;
  }
  mm += sr1;
  secant_applied = true;
}

void GpsqpSolver::Impl::build_reduced_qp() {
  // dp: basic components with B dp_B = r_E (the equality residuals), nonbasic 0.
  dp.setZero();
  bool any = false;
  for (Index p = 0; p < mb; ++p) {
    re[p] = qp.row_lo[eq_rows[uz(p)]];
    any = any || re[p] != 0.0;
  }
  cf = grad;
  if (any) {
    rv1.noalias() = binv * re;
    for (Index p = 0; p < mb; ++p) dp[basic[uz(p)]] = rv1[p];
    hess_multiply(dp, hdv);
    cf += hdv;
  }
  rqp.c.setZero();
  for (Index j = 0; j < n; ++j) {
    for (Index k = zptr[uz(j)]; k < zptr[uz(j) + 1]; ++k) rqp.c[zidx[uz(k)]] += zval[k] * cf[j];
  }
  for (Index j = 0; j < n; ++j) {
    const Index id = red_of[uz(j)];
    if (id < nr) {
      rqp.var_lo[id] = qp.var_lo[j];
      rqp.var_hi[id] = qp.var_hi[j];
    } else {
      rqp.row_lo[id - nr] = qp.var_lo[j] - dp[j];
      rqp.row_hi[id - nr] = qp.var_hi[j] - dp[j];
    }
  }
  for (Index q = 0; q < mi; ++q) {
    const Index i = kept_rows[uz(q)];
    const double ad = any ? qp.a.dot(i, dp.data()) : 0.0;
    rqp.row_lo[mb + q] = qp.row_lo[i] - ad;
    rqp.row_hi[mb + q] = qp.row_hi[i] - ad;
  }
}

void GpsqpSolver::Impl::remember_working_set(const WorkingSet& w, Index dim) {
  ncand = 0;
  for (Index pos = 0; pos < w.size(); ++pos) {
    const Index id = w.id(pos);
    Index mapped = -1;
    if (id < n) {
      mapped = id;
    } else if (id >= dim) {
      mapped = n + (id - dim);
    }
    if (mapped < 0) continue;  // an elastic slack bound
    cand_id[uz(ncand)] = mapped;
    cand_sig[uz(ncand)] = w.sigma(pos);
    ++ncand;
  }
}

void GpsqpSolver::Impl::take_multipliers(const Vector& y, Index dim) {
  for (Index j = 0; j < n; ++j) {
    zl_qp[j] = std::max(0.0, y[j]);
    zu_qp[j] = std::max(0.0, -y[j]);
  }
  for (Index r = 0; r < m; ++r) lam_qp[r] = -y[dim + r];
}

QpStatus GpsqpSolver::Impl::solve_qp(bool allow_cauchy) {
  counters.qp_solves += 1;
  const double ftol = o->feasibility_tolerance;
  // The QP in the full space, or in the null space of the equalities (reduce).
  QpData& q = reduce ? rqp : qp;
  WorkingSet& w = reduce ? rws : ws;
  QpSolver& sol = reduce ? rqs : qs;
  BlockProjector& pr = reduce ? rproj : proj;
  Vector& dd = reduce ? dr : d;
  Vector& dcc = reduce ? rdc : dc;
  Vector& gg = reduce ? rgq : gq;
  const Vector& z0 = reduce ? rzero : zero;
  const Index nq = q.dim();
  const Index mq = q.rows();
  // A feasible start: d = 0, or its projection onto the linearised feasible set.
  dd.setZero();
  bool feasible0 = true;
  for (Index r = 0; r < mq && feasible0; ++r) {
    const double lo = q.row_lo[r];
    const double hi = q.row_hi[r];
    if (lo > ftol * std::max(1.0, std::abs(lo)) || -hi > ftol * std::max(1.0, std::abs(hi))) {
      feasible0 = false;
    }
  }
  bool refreshed = false;
  QpCounters qc;
  if (!feasible0) {
    pr.refresh(q);
    refreshed = true;
    counters.projections += 1;
    const bool ok = pr.project(z0, dd, pset, qc);
    counters.qp_iterations += static_cast<int>(qc.iterations);
    qc = QpCounters{};
    if (!ok) return QpStatus::kInfeasible;
  }
  auto active = [&](Index id, int sig) {
    const double v = id < nq ? dd[id] : q.a.dot(id - nq, dd.data());
    const double b = sig > 0 ? q.lo(id) : q.hi(id);
    return finite(b) && std::abs(v - b) <= ftol * std::max(1.0, std::abs(b));
  };
  auto add_start_set = [&](bool all_active) {
    w.clear();
    for (Index id = 0; id < nq + mq; ++id) {
      if (q.lo(id) == q.hi(id)) w.add(q, id, 1, o->dependency_tolerance);
    }
    for (Index c = 0; c < ncand; ++c) {
      const Index id = reduce ? red_of[uz(cand_id[uz(c)])] : cand_id[uz(c)];
      if (id < 0) continue;  // an eliminated equality
      if (w.state(id) == 0 && active(id, cand_sig[uz(c)])) {
        w.add(q, id, cand_sig[uz(c)], o->dependency_tolerance);
      }
    }
    if (all_active) {
      for (Index id = 0; id < nq + mq; ++id) {
        if (w.state(id) != 0) continue;
        if (active(id, 1)) {
          w.add(q, id, 1, o->dependency_tolerance);
        } else if (active(id, -1)) {
          w.add(q, id, -1, o->dependency_tolerance);
        }
      }
    }
  };
  const bool cauchy =
      allow_cauchy && (o->cauchy_step == GpsqpOptions::CauchyStep::kAlways ||
                       (o->cauchy_step == GpsqpOptions::CauchyStep::kAuto && ncand == 0));
  if (cauchy) {
    // Projected-gradient step d_c = P(d - t g), t from the curvature along g, with
    // backtracking on sufficient decrease of the QP objective.
    q.metric.multiply(dd.data(), gg.data());
    gg += q.c;
    const double g2 = gg.squaredNorm();
    if (g2 > 0.0) {
      q.metric.multiply(gg.data(), dcc.data());
      const double ghg = gg.dot(dcc);
      double t = ghg > 0.0 ? g2 / ghg : 1.0;
      if (!refreshed) pr.refresh(q);
      const double q0 = sol.value(q, dd);
      for (int tries = 0; tries < 4; ++tries) {
        Vector& y0 = sol.scratch();
        y0 = dd - t * gg;
        if (!pr.project(y0, dcc, pset, qc)) break;
        const double q1 = sol.value(q, dcc);
        if (q1 < q0 + 1e-4 * gg.dot(dcc - dd)) {
          dd = dcc;
          counters.cauchy_steps += 1;
          break;
        }
        t *= 0.25;
      }
      counters.qp_iterations += static_cast<int>(qc.iterations);
      qc = QpCounters{};
    }
  }
  add_start_set(cauchy || ncand == 0);
  const QpStatus st = sol.primal(q, dd, w, qset, qc);
  counters.qp_iterations += static_cast<int>(qc.iterations);
  counters.active_set_changes += static_cast<int>(qc.changes);
  if (reduce) {
    // d = Z y + dp, and the multipliers of the full QP.
    d = dp;
    for (Index j = 0; j < n; ++j) {
      for (Index k = zptr[uz(j)]; k < zptr[uz(j) + 1]; ++k) d[j] += zval[k] * dr[zidx[uz(k)]];
    }
    const Vector& y = rqs.y();
    for (Index j = 0; j < n; ++j) {
      const double v = y[red_of[uz(j)]];
      zl_qp[j] = std::max(0.0, v);
      zu_qp[j] = std::max(0.0, -v);
    }
    lam_qp.setZero();
    for (Index k = 0; k < mi; ++k) lam_qp[kept_rows[uz(k)]] = -y[nr + mb + k];
    // Equality multipliers from the basic columns of H d + c + A_I' lam - z_l + z_u
    // + A_E' lam_E = 0.
    hess_multiply(d, hdv);
    hdv += grad;
    for (Index k = 0; k < mi; ++k) {
      const Index i = kept_rows[uz(k)];
      qp.a.axpy(i, lam_qp[i], hdv.data());
    }
    hdv += zu_qp - zl_qp;
    for (Index p = 0; p < mb; ++p) rvb[p] = hdv[basic[uz(p)]];
    rv1.noalias() = binv.transpose() * rvb;
    for (Index p = 0; p < mb; ++p) lam_qp[eq_rows[uz(p)]] = -rv1[p];
    ncand = 0;
    for (Index pos = 0; pos < rws.size(); ++pos) {
      cand_id[uz(ncand)] = orig_of[uz(rws.id(pos))];
      cand_sig[uz(ncand)] = rws.sigma(pos);
      ++ncand;
    }
    return st;
  }
  take_multipliers(qs.y(), n);
  remember_working_set(ws, n);
  return st;
}

QpStatus GpsqpSolver::Impl::solve_elastic(double rho) {
  counters.elastic_qps += 1;
  const Index ne = n + 2 * m;
  for (std::size_t k = 0; k < jac_to_row_e.size(); ++k) {
    qpe.a.val[jac_to_row_e[k]] = jac[static_cast<Index>(k)];
  }
  qpe.c.head(n) = qp.c;
  qpe.c.tail(2 * m).setConstant(rho);
  qpe.var_lo.head(n) = qp.var_lo;
  qpe.var_hi.head(n) = qp.var_hi;
  qpe.var_lo.tail(2 * m).setZero();
  qpe.var_hi.tail(2 * m).setConstant(kInf);
  qpe.row_lo = qp.row_lo;
  qpe.row_hi = qp.row_hi;
  de.setZero();
  for (Index r = 0; r < m; ++r) {
    if (qp.row_lo[r] > 0.0) de[n + r] = qp.row_lo[r];
    if (qp.row_hi[r] < 0.0) de[n + m + r] = -qp.row_hi[r];
  }
  wse.clear();
  const double ftol = o->feasibility_tolerance;
  for (Index id = 0; id < ne + m; ++id) {
    const double lo = qpe.lo(id);
    const double hi = qpe.hi(id);
    const double v = id < ne ? de[id] : qpe.a.dot(id - ne, de.data());
    if (lo == hi) {
      wse.add(qpe, id, 1, o->dependency_tolerance);
    } else if (finite(lo) && std::abs(v - lo) <= ftol * std::max(1.0, std::abs(lo))) {
      wse.add(qpe, id, 1, o->dependency_tolerance);
    } else if (finite(hi) && std::abs(v - hi) <= ftol * std::max(1.0, std::abs(hi))) {
      wse.add(qpe, id, -1, o->dependency_tolerance);
    }
  }
  QpCounters qc;
  const QpStatus st = qse.primal(qpe, de, wse, qset, qc);
  counters.qp_iterations += static_cast<int>(qc.iterations);
  counters.active_set_changes += static_cast<int>(qc.changes);
  d = de.head(n);
  take_multipliers(qse.y(), ne);
  remember_working_set(wse, ne);
  return st;
}

// --- merit, KKT, BFGS --------------------------------------------------------------------

double GpsqpSolver::Impl::violation_l1(const nlp::ProblemStructure& s, const Vector& gv) const {
  double v = 0.0;
  // Violations at the level of rounding errors (1e-14 relative) do not count: a penalty
  // times evaluation noise would otherwise swamp the decrease near a solution.
  for (Index r = 0; r < m; ++r) {
    const double viol = std::max({0.0, s.g_lower[r] - gv[r], gv[r] - s.g_upper[r]});
    if (viol > 1e-14 * (1.0 + std::abs(gv[r]))) v += viol;
  }
  return v;
}

double GpsqpSolver::Impl::violation_inf(const nlp::ProblemStructure& s, const Vector& xv,
                                        const Vector& gv) const {
  double v = 0.0;
  for (Index j = 0; j < n; ++j) v = std::max({v, s.x_lower[j] - xv[j], xv[j] - s.x_upper[j]});
  for (Index r = 0; r < m; ++r) v = std::max({v, s.g_lower[r] - gv[r], gv[r] - s.g_upper[r]});
  return v;
}

void GpsqpSolver::Impl::stationarity(const Vector& gr, const Vector& jv, const Vector& lam,
                                     const Vector& l, const Vector& u) {
  stat = gr;
  for (std::size_t k = 0; k < jac_row.size(); ++k) {
    stat[jac_col[k]] += lam[jac_row[k]] * jv[static_cast<Index>(k)];
  }
  stat += u - l;
}

void GpsqpSolver::Impl::bfgs_update() {
  // s = x_new - x, y = grad L(x_new, lambda_qp) - grad L(x, lambda_qp).
  const double sy = sv.dot(yv);
  if (!bfgs_scaled) {
    const double yy = yv.squaredNorm();
    if (sy > 0.0 && yy > 0.0) {
      bfgs.setIdentity();
      bfgs *= yy / sy;
      bfgs_scaled = true;
    }
  }
  bs.noalias() = bfgs * sv;
  const double sbs = sv.dot(bs);
  if (!(sbs > 0.0)) return;
  double theta = 1.0;
  if (sy < o->bfgs_damping * sbs) theta = (1.0 - o->bfgs_damping) * sbs / (sbs - sy);
  rv = theta * yv + (1.0 - theta) * bs;
  const double sr = sv.dot(rv);
  if (!(sr > 0.0)) return;
  bfgs.noalias() -= (bs / sbs) * bs.transpose();
  bfgs.noalias() += (rv / sr) * rv.transpose();
}

// --- the solver ----------------------------------------------------------------------------

GpsqpSolver::GpsqpSolver(const SolverOptions& options, const GpsqpOptions& extra)
    : options_(options), extra_(extra), impl_(std::make_unique<Impl>()) {
  try {
    check_options(options_, extra_);
  } catch (const std::exception& e) {
    option_error_ = e.what();
  }
}

GpsqpSolver::~GpsqpSolver() = default;

void GpsqpSolver::solve(nlp::Problem& problem, SolveResult& result, StartPoint start) {
  Impl& im = *impl_;
  im.clock = Stopwatch();
  im.o = &extra_;
  im.so = &options_;
  im.counters = {};
  result.iterations = 0;
  auto finish = [&](SolveStatus st, const char* msg) {
    result.status = st;
    // Capacity for every message of this backend, so that re-solves never allocate.
    if (result.message.capacity() < 128) result.message.reserve(128);
    result.message = msg;
    result.wall_time = im.clock.seconds();
    result.counters = im.counters;
  };
  if (!option_error_.empty()) {
    result.status = SolveStatus::kInvalidOption;
    result.message = option_error_;
    result.wall_time = im.clock.seconds();
    return;
  }
  try {
    const nlp::ProblemStructure& s = problem.structure();
    nlp::HessianMode mode;
    try {
      mode = resolve_hessian(options_.hessian, s);
    } catch (const nlp::ProblemError& e) {
      result.status = SolveStatus::kInvalidOption;
      result.message = std::string("gpsqp: ") + e.what();
      result.wall_time = im.clock.seconds();
      return;
    }
    const bool qn = mode == nlp::HessianMode::kNone;
    if (qn && extra_.linear_solver == GpsqpOptions::LinearSolver::kSparse) {
      result.status = SolveStatus::kInvalidOption;
      result.message =
          "gpsqp: the quasi-Newton (BFGS) matrix is dense; linear_solver=sparse "
          "needs an exact or Gauss-Newton Hessian";
      result.wall_time = im.clock.seconds();
      return;
    }
    if (!im.same_structure(s, mode, qn, extra_.linear_solver)) {
      nlp::validate_structure(s);
      im.setup(s, mode, qn);
    } else {
      // Bounds may have changed since the last solve: check them cheaply.
      for (Index j = 0; j < im.n; ++j) {
        if (!(s.x_lower[j] <= s.x_upper[j]) || s.x_lower[j] == kInf || s.x_upper[j] == -kInf) {
          throw nlp::ProblemError("variable bounds are invalid");
        }
      }
      for (Index r = 0; r < im.m; ++r) {
        if (!(s.g_lower[r] <= s.g_upper[r]) || s.g_lower[r] == kInf || s.g_upper[r] == -kInf) {
          throw nlp::ProblemError("constraint bounds are invalid");
        }
      }
    }
    const Index n = im.n;
    const Index m = im.m;
    im.counters.sparse_linear_algebra = im.factor.is_sparse() ? 1 : 0;
    im.counters.constraint_blocks = static_cast<int>(im.num_blocks);
    im.qset.max_iterations = extra_.max_qp_iterations > 0 ? extra_.max_qp_iterations
                                                          : 10 * static_cast<int>(n + m) + 100;
    im.qset.bland_after = extra_.bland_after;
    im.qset.feasibility_tolerance = extra_.feasibility_tolerance;
    im.qset.dependency_tolerance = extra_.dependency_tolerance;
    im.qset.multiplier_tolerance = extra_.multiplier_tolerance;
    im.qset.clock = &im.clock;
    im.qset.deadline = options_.time_budget;
    im.pset = im.qset;
    im.pset.max_iterations = 10 * static_cast<int>(n + m) + 100;
    im.pset.deadline = 0.0;

    // Start point and multipliers. The BFGS matrix is kept only for a primal-dual warm
    // start (the curvature seen by the previous solve); otherwise it restarts.
    im.last_shift = 0.0;
    if (qn && start != StartPoint::kPrimalDual) {
      im.bfgs.setIdentity();
      im.bfgs_scaled = false;
    }
    im.ncand = 0;
    if (im.secant) {
      im.sr1.setZero();
      im.secant_pair = false;
    }
    im.lambda.setZero();
    im.zl.setZero();
    im.zu.setZero();
    if (start == StartPoint::kProblemInitial) {
      im.x = s.x_initial;
    } else {
      if (result.x.size() != n) {
        throw nlp::ProblemError("warm start: result.x has the wrong size");
      }
      im.x = result.x;
      if (start == StartPoint::kPrimalDual) {
        if (result.lambda.size() != m || result.z_lower.size() != n || result.z_upper.size() != n) {
          throw nlp::ProblemError("warm start: the multipliers have the wrong sizes");
        }
        im.lambda = result.lambda;
        im.zl = result.z_lower;
        im.zu = result.z_upper;
        for (Index j = 0; j < n; ++j) {
          if (im.zl[j] > 0.0) {
            im.cand_id[uz(im.ncand)] = j;
            im.cand_sig[uz(im.ncand++)] = 1;
          } else if (im.zu[j] > 0.0) {
            im.cand_id[uz(im.ncand)] = j;
            im.cand_sig[uz(im.ncand++)] = -1;
          }
        }
        for (Index r = 0; r < m; ++r) {
          if (im.lambda[r] != 0.0) {
            im.cand_id[uz(im.ncand)] = n + r;
            im.cand_sig[uz(im.ncand++)] = im.lambda[r] > 0.0 ? -1 : 1;
          }
        }
      }
    }
    if (!im.x.allFinite()) throw nlp::ProblemError("the start point is not finite");
    for (Index j = 0; j < n; ++j) im.x[j] = std::clamp(im.x[j], s.x_lower[j], s.x_upper[j]);

    // Evaluate at the start.
    im.f = problem.objective(im.x);
    problem.gradient(im.x, im.grad);
    if (m > 0) {
      problem.constraints(im.x, im.g);
      problem.jacobian_values(im.x, im.jac);
    }
    const double tol = options_.tolerance;
    const bool feasible_path = im.all_linear;
    const double ftol_path = std::max(extra_.feasibility_tolerance, 0.0);

    // Feasible path: project an infeasible start onto the linear feasible set first.
    if (feasible_path && m > 0 && im.violation_inf(s, im.x, im.g) > ftol_path) {
      im.build_qp(s);
      im.proj.refresh(im.qp);
      QpCounters qc;
      im.counters.projections += 1;
      const bool ok = im.proj.project(im.zero, im.d, im.pset, qc);
      im.counters.qp_iterations += static_cast<int>(qc.iterations);
      if (!ok) {
        result.x = im.x;
        result.lambda.setZero(m);
        result.z_lower.setZero(n);
        result.z_upper.setZero(n);
        result.g = im.g;
        result.objective = im.f;
        result.constraint_violation = im.violation_inf(s, im.x, im.g);
        result.kkt_residual = 0.0;
        finish(SolveStatus::kInfeasible, "the linear constraints are inconsistent");
        return;
      }
      im.x += im.d;
      for (Index j = 0; j < n; ++j) im.x[j] = std::clamp(im.x[j], s.x_lower[j], s.x_upper[j]);
      im.f = problem.objective(im.x);
      problem.gradient(im.x, im.grad);
      problem.constraints(im.x, im.g);
      problem.jacobian_values(im.x, im.jac);
    }

    im.build_reduction(s);
    im.counters.eliminated_equalities = im.reduce ? static_cast<int>(im.mb) : 0;
    if (im.secant) {
      const Index ns = im.reduce ? im.nr : (im.factor.is_sparse() ? 0 : n);
      if (im.sr1.rows() != ns) {  // allocates only when the reduction appears or goes
        im.sr1.setZero(ns, ns);
        im.sr1_r.setZero(ns);
        im.svr.setZero(ns);
        im.yvr.setZero(ns);
      }
      im.sr1.setZero();
      im.secant_pair = false;
    }

    double penalty = feasible_path ? 0.0 : extra_.penalty_initial;
    SolveStatus status = SolveStatus::kMaxIterations;
    const char* message = "iteration limit reached";
    int acceptable_count = 0;
    int infeasible_count = 0;  // consecutive elastic iterations without progress
    double best_viol = kInf;
    double kkt = kInf;
    bool have_kkt = false;
    int iter = 0;
    for (;; ++iter) {
      if (iter >= options_.max_iterations) break;
      if (options_.time_budget > 0.0 && im.clock.seconds() > options_.time_budget) {
        status = SolveStatus::kTimeBudget;
        message = "time budget reached";
        break;
      }
      // QP model at x.
      im.build_hessian(problem);
      im.build_qp(s);
      im.factor_hessian();
      QpStatus qst = im.solve_qp(true);
      bool elastic = false;
      if (qst == QpStatus::kInfeasible) {
        if (feasible_path) {
          status = SolveStatus::kInfeasible;
          message = "the linear constraints are inconsistent";
          break;
        }
        const double rho =
            std::max(extra_.elastic_penalty, 10.0 * im.lambda.lpNorm<Eigen::Infinity>());
        qst = im.solve_elastic(rho);
        elastic = true;
      }
      if (qst == QpStatus::kNumerical) {
        status = SolveStatus::kNumericalFailure;
        message = "the QP method broke down (dependent working set)";
        break;
      }
      const bool qp_budget = qst == QpStatus::kTimeBudget;

      // Line search on the l1 merit function (on f alone on the feasible path).
      const double viol0 = im.violation_l1(s, im.g);
      double lin_viol = 0.0;
      if (elastic) {
        for (Index r = 0; r < m; ++r) {
          const double ad = im.qp.a.dot(r, im.d.data());
          lin_viol += std::max({0.0, im.qp.row_lo[r] - ad, ad - im.qp.row_hi[r]});
        }
      }
      if (!feasible_path) {
        penalty = std::max(penalty, 1.1 * im.lam_qp.lpNorm<Eigen::Infinity>() + 1e-6);
      }
      const double phi0 = im.f + penalty * viol0;
      double dphi = im.grad.dot(im.d) - penalty * (viol0 - lin_viol);
      dphi = std::min(dphi, 0.0);
      const double dnorm = im.d.lpNorm<Eigen::Infinity>();
      double alpha = 1.0;
      bool accepted = false;
      bool tried_soc = false;
      for (;;) {
        im.xt = im.x + alpha * im.d;
        for (Index j = 0; j < n; ++j) im.xt[j] = std::clamp(im.xt[j], s.x_lower[j], s.x_upper[j]);
        im.ft = problem.objective(im.xt);
        if (m > 0) problem.constraints(im.xt, im.gt);
        const double phi = im.ft + penalty * im.violation_l1(s, im.gt);
        // Armijo, relaxed by 10 eps |phi| for rounding errors (as Ipopt's line search).
        const double noise = 10.0 * std::numeric_limits<double>::epsilon() * std::abs(phi0);
        if (options_.print_level > 1) {
          std::printf("  ls alpha=%.3e phi-phi0=%.6e dphi=%.6e |d|=%.3e\n", alpha, phi - phi0, dphi,
                      dnorm);
        }
        if (phi <= phi0 + extra_.armijo * alpha * dphi + noise || dnorm == 0.0) {
          accepted = true;
          break;
        }
        // Feasible path, full step: when both the predicted and the actual change of f
        // are below 1e-11 |f|, the test compares evaluation noise (cancellation in the
        // residuals makes it far larger than eps |f|; seen on the multiple-shooting OCP,
        // where the line search then stalled). The step is taken, and convergence is
        // judged by the KKT test.
        const double tiny = 1e-11 * std::max(1.0, std::abs(phi0));
        if (feasible_path && alpha == 1.0 && -dphi <= tiny && phi - phi0 <= tiny) {
          accepted = true;
          break;
        }
        if (alpha == 1.0 && !tried_soc && !feasible_path && extra_.second_order_correction &&
            !elastic) {
          // Second-order correction: shift the linearised constraints by the curvature
          // seen along d and solve the QP once more from the same model.
          tried_soc = true;
          im.row_lo0 = im.qp.row_lo;
          im.row_hi0 = im.qp.row_hi;
          for (Index r = 0; r < m; ++r) {
            const double ad = im.qp.a.dot(r, im.d.data());
            const double shift = im.gt[r] - im.g[r] - ad;
            im.qp.row_lo[r] -= shift;
            im.qp.row_hi[r] -= shift;
          }
          im.dc = im.d;
          im.zl.swap(im.zl_qp);  // keep the QP multipliers of the main step
          im.zu.swap(im.zu_qp);
          im.lambda.swap(im.lam_qp);
          const QpStatus sst = im.solve_qp(false);
          im.counters.second_order_corrections += 1;
          bool soc_ok = false;
          if (sst == QpStatus::kOptimal) {
            im.xt = im.x + im.d;
            for (Index j = 0; j < n; ++j) {
              im.xt[j] = std::clamp(im.xt[j], s.x_lower[j], s.x_upper[j]);
            }
            im.ft = problem.objective(im.xt);
            if (m > 0) problem.constraints(im.xt, im.gt);
            const double phi_s = im.ft + penalty * im.violation_l1(s, im.gt);
            soc_ok = phi_s <= phi0 + extra_.armijo * dphi;
          }
          // Restore the main step's multipliers (the SOC QP's are discarded).
          im.zl.swap(im.zl_qp);
          im.zu.swap(im.zu_qp);
          im.lambda.swap(im.lam_qp);
          im.qp.row_lo = im.row_lo0;
          im.qp.row_hi = im.row_hi0;
          if (soc_ok) {
            accepted = true;
            break;
          }
          im.d = im.dc;
        }
        alpha *= extra_.backtrack;
        im.counters.line_search_backtracks += 1;
        if (alpha < extra_.min_step) break;
      }
      if (!accepted) {
        status = SolveStatus::kNumericalFailure;
        message = "the line search failed";
        break;
      }
      // Accept: derivatives at the new point.
      problem.gradient(im.xt, im.gradt);
      if (m > 0) {
        // Affine constraints have a constant Jacobian: the one from the start is kept.
        if (feasible_path) {
          im.jact = im.jac;
        } else {
          problem.jacobian_values(im.xt, im.jact);
        }
      }
      if (im.secant) {
        im.sv = im.xt - im.x;
        if (feasible_path) {
          im.yv = im.gradt - im.grad;  // the same constant J' lambda cancels
        } else {
          im.stationarity(im.gradt, im.jact, im.lam_qp, im.zero, im.zero);
          im.yv = im.stat;
          im.stationarity(im.grad, im.jac, im.lam_qp, im.zero, im.zero);
          im.yv -= im.stat;
        }
        im.secant_pair = true;
        im.last_alpha = alpha;
      }
      if (im.quasi_newton) {
        im.sv = im.xt - im.x;
        im.stationarity(im.gradt, im.jact, im.lam_qp, im.zero, im.zero);
        im.yv = im.stat;
        im.stationarity(im.grad, im.jac, im.lam_qp, im.zero, im.zero);
        im.yv -= im.stat;
        im.bfgs_update();
      }
      im.x.swap(im.xt);
      im.grad.swap(im.gradt);
      im.g.swap(im.gt);
      im.jac.swap(im.jact);
      im.f = im.ft;
      im.lambda = im.lam_qp;
      im.zl = im.zl_qp;
      im.zu = im.zu_qp;
      result.iterations = iter + 1;

      // Convergence test at the new point with the QP multipliers.
      im.stationarity(im.grad, im.jac, im.lambda, im.zl, im.zu);
      const double dual_inf = n > 0 ? im.stat.lpNorm<Eigen::Infinity>() : 0.0;
      double compl_inf = 0.0;
      for (Index r = 0; r < m; ++r) {
        if (im.lambda[r] > 0.0 && finite(s.g_upper[r])) {
          compl_inf = std::max(compl_inf, im.lambda[r] * std::abs(s.g_upper[r] - im.g[r]));
        } else if (im.lambda[r] < 0.0 && finite(s.g_lower[r])) {
          compl_inf = std::max(compl_inf, -im.lambda[r] * std::abs(im.g[r] - s.g_lower[r]));
        }
      }
      for (Index j = 0; j < n; ++j) {
        if (im.zl[j] > 0.0) compl_inf = std::max(compl_inf, im.zl[j] * (im.x[j] - s.x_lower[j]));
        if (im.zu[j] > 0.0) compl_inf = std::max(compl_inf, im.zu[j] * (s.x_upper[j] - im.x[j]));
      }
      const double mult_sum = im.lambda.lpNorm<1>() + im.zl.lpNorm<1>() + im.zu.lpNorm<1>();
      const double sd = std::max(100.0, mult_sum / std::max<double>(1.0, m + 2.0 * n)) / 100.0;
      const double viol = im.violation_inf(s, im.x, im.g);
      kkt = dual_inf;
      have_kkt = true;
      if (options_.print_level > 0) {
        std::printf("gpsqp %3d f=% .10e viol=%.2e dual=%.2e compl=%.2e alpha=%.2e%s\n", iter, im.f,
                    viol, dual_inf, compl_inf, alpha, elastic ? " elastic" : "");
      }
      if (qp_budget) {
        status = SolveStatus::kTimeBudget;
        message = "time budget reached inside the QP";
        break;
      }
      if (dual_inf <= tol * sd && compl_inf <= tol * sd && viol <= tol && !elastic) {
        status = SolveStatus::kConverged;
        message = "converged";
        break;
      }
      const bool acc = dual_inf <= extra_.acceptable_tolerance * sd &&
                       compl_inf <= extra_.acceptable_tolerance * sd &&
                       viol <= extra_.acceptable_tolerance;
      acceptable_count = acc ? acceptable_count + 1 : 0;
      const bool stalled = alpha * dnorm <= 1e-15 * (1.0 + im.x.lpNorm<Eigen::Infinity>());
      if (acc && (acceptable_count >= extra_.acceptable_iterations || stalled)) {
        status = SolveStatus::kAcceptable;
        message = "acceptable point (progress stalled below the tolerance)";
        break;
      }
      // Local infeasibility: elastic QPs for 10 iterations without a 1e-6 relative
      // decrease of the l1 violation, at a point stationary for the violation (the
      // gradient of sum_i viol_i(x), projected on the bounds, below 1e-4).
      const double viol1 = im.violation_l1(s, im.g);
      if (elastic && viol > extra_.acceptable_tolerance && viol1 > best_viol * (1.0 - 1e-6)) {
        ++infeasible_count;
      } else {
        infeasible_count = 0;
      }
      best_viol = std::min(best_viol, viol1);
      if (infeasible_count >= 10 || (elastic && stalled && viol > extra_.acceptable_tolerance)) {
        im.gq.setZero();
        for (std::size_t k = 0; k < im.jac_row.size(); ++k) {
          const Index r = im.jac_row[k];
          const double sg = im.g[r] > s.g_upper[r] ? 1.0 : (im.g[r] < s.g_lower[r] ? -1.0 : 0.0);
          im.gq[im.jac_col[k]] += sg * im.jac[static_cast<Index>(k)];
        }
        double tv = 0.0;
        for (Index j = 0; j < n; ++j) {
          const double gj = im.gq[j];
          const bool blocked =
              (gj > 0.0 && im.x[j] <= s.x_lower[j]) || (gj < 0.0 && im.x[j] >= s.x_upper[j]);
          if (!blocked) tv = std::max(tv, std::abs(gj));
        }
        if (tv <= 1e-4 || stalled) {
          status = SolveStatus::kInfeasible;
          message =
              "the constraints appear locally infeasible (a stationary point of the "
              "constraint violation)";
          break;
        }
      }
    }
    // Result at x.
    result.x = im.x;
    result.objective = im.f;
    result.g = im.g;
    result.lambda = im.lambda;
    result.z_lower = im.zl;
    result.z_upper = im.zu;
    result.constraint_violation = im.violation_inf(s, im.x, im.g);
    if (!have_kkt) {
      im.stationarity(im.grad, im.jac, im.lambda, im.zl, im.zu);
      kkt = n > 0 ? im.stat.lpNorm<Eigen::Infinity>() : 0.0;
    }
    result.kkt_residual = kkt;
    finish(status, message);
  } catch (const Failure& fl) {
    finish(fl.status, fl.message);
  } catch (const nlp::EvaluationError& e) {
    result.status = SolveStatus::kEvaluationError;
    result.message = std::string("gpsqp: ") + e.what();
    result.wall_time = im.clock.seconds();
  } catch (const nlp::ProblemError& e) {
    im.ready = false;
    result.status = SolveStatus::kInvalidProblem;
    result.message = std::string("gpsqp: ") + e.what();
    result.wall_time = im.clock.seconds();
  } catch (const std::exception& e) {
    im.ready = false;
    result.status = SolveStatus::kNumericalFailure;
    result.message = std::string("gpsqp: ") + e.what();
    result.wall_time = im.clock.seconds();
  } catch (...) {
    im.ready = false;
    result.status = SolveStatus::kNumericalFailure;
    result.message = "gpsqp: unknown exception";
    result.wall_time = im.clock.seconds();
  }
}

std::unique_ptr<Solver> make_gpsqp_solver(const SolverOptions& options) {
  GpsqpOptions extra;
  std::string error;
  try {
    extra = parse_gpsqp_options(options);
  } catch (const std::invalid_argument& e) {
    error = e.what();
  }
  auto solver = std::make_unique<GpsqpSolver>(options, extra);
  if (!error.empty()) solver->option_error_ = error;
  return solver;
}

}  // namespace ppfc::solvers

// Registration with nlp::make_solver; the symbol is kept by consumers' linkers
// (solvers/CMakeLists.txt).
extern "C" {
extern const bool ppfc_gpsqp_registered;
const bool ppfc_gpsqp_registered =
    ppfc::nlp::register_solver("gpsqp", &ppfc::solvers::make_gpsqp_solver);
}
