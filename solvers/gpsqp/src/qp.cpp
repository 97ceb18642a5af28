// gpsqp: the range-space working set, the primal active-set QP method (Rosen projection
// in the Hessian metric, ratio test, multiplier drops, Bland's rule when degenerate),
// the dual Goldfarb-Idnani method (phase 1 / projections) and the block projector.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "gpsqp_internal.hpp"

namespace ppfc::solvers::gpsqp {

// --- WorkingSet ------------------------------------------------------------------------

void WorkingSet::setup(Index dim, Index num_ids) {
  dim_ = dim;
  k_ = 0;
  cap_ = std::max<Index>(1, std::min<Index>(dim, 64));
  q_.setZero(dim, cap_);
  r_.setZero(cap_, cap_);
  v_.setZero(dim);
  w_.setZero(dim);
  t_.setZero(dim);
  ids_.assign(uz(dim), -1);
  sig_.assign(uz(dim), 0);
  state_.assign(uz(num_ids), 0);
}

void WorkingSet::grow() {
  const Index cap = std::min<Index>(dim_, 2 * cap_);
  q_.conservativeResize(Eigen::NoChange, cap);
  r_.conservativeResize(cap, cap);
  cap_ = cap;
}

void WorkingSet::clear() {
  for (Index pos = 0; pos < k_; ++pos) state_[uz(ids_[uz(pos)])] = 0;
  k_ = 0;
}

void WorkingSet::normal(const QpData& qp, Index id, int sigma, double* out) {
  const Index dim = qp.dim();
  std::fill(out, out + dim, 0.0);
  if (id < dim) {
    out[id] = sigma;
  } else {
    qp.a.axpy(id - dim, sigma, out);
  }
}

bool WorkingSet::add(const QpData& qp, Index id, int sigma, double dependency_tolerance) {
  if (k_ >= dim_) return false;
  if (k_ == cap_) grow();
  normal(qp, id, sigma, v_.data());
  qp.metric.lsolve(v_.data());
  const double nv = v_.norm();
  if (!(nv > 0.0)) return false;
  // Gram-Schmidt, twice.
  auto qk = q_.leftCols(k_);
  auto t = t_.head(k_);
  auto t2 = w_.head(k_);
  t.noalias() = qk.transpose() * v_;
  v_.noalias() -= qk * t;
  t2.noalias() = qk.transpose() * v_;
  v_.noalias() -= qk * t2;
  t += t2;
  const double rho = v_.norm();
  if (!(rho > dependency_tolerance * nv)) return false;
  q_.col(k_) = v_ / rho;
  r_.col(k_).head(k_) = t;
  r_(k_, k_) = rho;
  ids_[uz(k_)] = id;
  sig_[uz(k_)] = sigma;
  state_[uz(id)] = sigma;
  ++k_;
  return true;
}

void WorkingSet::drop(Index pos) {
  state_[uz(ids_[uz(pos)])] = 0;
  for (Index j = pos; j + 1 < k_; ++j) {
    r_.col(j).head(j + 2) = r_.col(j + 1).head(j + 2);
    ids_[uz(j)] = ids_[uz(j) + 1];
    sig_[uz(j)] = sig_[uz(j) + 1];
  }
  // R is now upper Hessenberg from column pos: Givens rotations restore it.
  for (Index j = pos; j + 1 < k_; ++j) {
    const double a = r_(j, j);
    const double b = r_(j + 1, j);
    const double h = std::hypot(a, b);
    if (h == 0.0) continue;
    const double c = a / h;
    const double s = b / h;
    for (Index col = j; col + 1 < k_; ++col) {
      const double x = r_(j, col);
      const double y = r_(j + 1, col);
      r_(j, col) = c * x + s * y;
      r_(j + 1, col) = -s * x + c * y;
    }
    r_(j + 1, j) = 0.0;
    for (Index i = 0; i < dim_; ++i) {
      const double x = q_(i, j);
      const double y = q_(i, j + 1);
      q_(i, j) = c * x + s * y;
      q_(i, j + 1) = -s * x + c * y;
    }
  }
  --k_;
}

void WorkingSet::solve(const QpData& qp, const double* g, double* p, double* nu) {
  Eigen::Map<const Vector> gm(g, dim_);
  Eigen::Map<Vector> pm(p, dim_);
  w_ = gm;
  qp.metric.lsolve(w_.data());
  auto qk = q_.leftCols(k_);
  auto t = t_.head(k_);
  t.noalias() = qk.transpose() * w_;
  pm.noalias() = qk * t;
  pm -= w_;
  qp.metric.ltsolve(p);
  if (k_ > 0) {
    Eigen::Map<Vector> num(nu, k_);
    num = t;
    r_.topLeftCorner(k_, k_).triangularView<Eigen::Upper>().solveInPlace(num);
  }
}

void WorkingSet::solve_w(const QpData& qp, const double* w, double* p, double* nu, double* y) {
  Eigen::Map<const Vector> wm(w, dim_);
  Eigen::Map<Vector> ym(y, dim_);
  Eigen::Map<Vector> pm(p, dim_);
  auto qk = q_.leftCols(k_);
  auto t = t_.head(k_);
  t.noalias() = qk.transpose() * wm;
  ym.noalias() = qk * t;
  ym -= wm;
  pm = ym;
  qp.metric.ltsolve(p);
  if (k_ > 0) {
    Eigen::Map<Vector> num(nu, k_);
    num = t;
    r_.topLeftCorner(k_, k_).triangularView<Eigen::Upper>().solveInPlace(num);
  }
}

double WorkingSet::bound_gap(const QpData& qp, const double* d, Index pos, double* bound) const {
  const Index id = ids_[uz(pos)];
  const Index dim = qp.dim();
  const double value = id < dim ? d[id] : qp.a.dot(id - dim, d);
  *bound = sig_[uz(pos)] > 0 ? qp.lo(id) : qp.hi(id);
  return *bound - value;
}

void WorkingSet::make_exact(const QpData& qp, double* d) {
  if (k_ == 0) return;
  auto r = t_.head(k_);
  double bound = 0.0;
  for (Index pos = 0; pos < k_; ++pos) r[pos] = sig_[uz(pos)] * bound_gap(qp, d, pos, &bound);
  r_.topLeftCorner(k_, k_).triangularView<Eigen::Upper>().transpose().solveInPlace(r);
  v_.noalias() = q_.leftCols(k_) * r;
  qp.metric.ltsolve(v_.data());
  Eigen::Map<Vector>(d, qp.dim()) += v_;
}

double WorkingSet::max_residual(const QpData& qp, const double* d) const {
  double worst = 0.0, bound = 0.0;
  for (Index pos = 0; pos < k_; ++pos) {
    const double gap = bound_gap(qp, d, pos, &bound);
    worst = std::max(worst, std::abs(gap) / std::max(1.0, std::abs(bound)));
  }
  return worst;
}

// --- QpSolver ------------------------------------------------------------------------

namespace {
// Relative residual of the working constraints above which an exit corrects d (1e-9, the
// feasibility tolerance, left HS116 with BFGS stalled; 1e-13 solves it).
constexpr double kWorkingSetDrift = 1e-13;
}  // namespace

void QpSolver::setup(Index dim, Index rows) {
  g_.setZero(dim);
  p_.setZero(dim);
  n_.setZero(dim);
  hd_.setZero(dim);
  w_.setZero(dim);
  yw_.setZero(dim);
  nu_.setZero(dim + 1);
  ad_.setZero(rows);
  ap_.setZero(rows);
  y_.setZero(dim + rows);
  dependent_.assign(uz(dim + rows), 0);
  dependent_ids_.assign(uz(dim + rows), 0);
  dependent_ids_.clear();
}

void QpSolver::clear_dependent() {
  for (Index id : dependent_ids_) dependent_[uz(id)] = 0;
  dependent_ids_.clear();
}

double QpSolver::tol(const QpData&, Index, double bound) const {
  return ftol_ * std::max(1.0, std::abs(bound));
}

void QpSolver::fill_multipliers(const WorkingSet& ws) {
  y_.setZero();
  for (Index pos = 0; pos < ws.size(); ++pos) y_[ws.id(pos)] = ws.sigma(pos) * nu_[pos];
}

double QpSolver::value(const QpData& qp, const Vector& d) {
  qp.metric.multiply(d.data(), hd_.data());
  return 0.5 * d.dot(hd_) + qp.c.dot(d);
}

QpStatus QpSolver::primal(const QpData& qp, Vector& d, WorkingSet& ws, const QpSettings& s,
                          QpCounters& counters) {
  ftol_ = s.feasibility_tolerance;
  const Index dim = qp.dim();
  const Index nr = qp.rows();
  for (Index r = 0; r < nr; ++r) ad_[r] = qp.a.dot(r, d.data());
  const double cscale = std::max(1.0, qp.c.lpNorm<Eigen::Infinity>());
  const double mtol = s.multiplier_tolerance * cscale;
  clear_dependent();
  int degenerate = 0;
  bool have_nu = false;
  // w = L^{-1} P (H d + c), updated along the steps and recomputed now and then.
  auto exact_w = [&]() {
    qp.metric.multiply(d.data(), w_.data());
    w_ += qp.c;
    qp.metric.lsolve(w_.data());
  };
  exact_w();
  auto refresh_nu = [&]() {
    exact_w();
    ws.solve_w(qp, w_.data(), p_.data(), nu_.data(), yw_.data());
    fill_multipliers(ws);
  };
  // Every exit: d back onto its working set first. The steps keep it there only to the
  // range-space solve's rounding, which accumulates with |d|: HS116's first QP (|d| = 377,
  // rows from 1e-2 to 1e2) ended "optimal" 1e-2 outside a working row, 0.08 above the
  // optimum; corrected, both QP methods agree to the last digit (docs/gpsqp.md section
  // 19). The check costs O(k nnz); `nu_current`: nu_ are the multipliers at d already.
  auto finish = [&](QpStatus status, bool nu_current) {
    if (ws.max_residual(qp, d.data()) > kWorkingSetDrift) {
      ws.make_exact(qp, d.data());
      refresh_nu();
    } else if (nu_current) {
      fill_multipliers(ws);
    } else {
      refresh_nu();
    }
    return status;
  };
  for (int it = 0;; ++it) {
    if (it >= s.max_iterations) return finish(QpStatus::kIterationLimit, false);
    if (s.deadline > 0.0 && s.clock != nullptr && s.clock->seconds() > s.deadline) {
      return finish(QpStatus::kTimeBudget, false);
    }
    bool stationary = have_nu;
    double pmax = 0.0;
    if (!have_nu) {
      if (it > 0 && it % 32 == 0) exact_w();
      ws.solve_w(qp, w_.data(), p_.data(), nu_.data(), yw_.data());
      ++counters.iterations;
      pmax = p_.lpNorm<Eigen::Infinity>();
      const double dmax = d.lpNorm<Eigen::Infinity>();
      stationary = !(pmax > 1e-13 * (1.0 + dmax));
    }
    have_nu = false;
    if (stationary) {
      const bool bland = degenerate >= s.bland_after;
      Index drop = -1;
      double best = -mtol;
      for (Index pos = 0; pos < ws.size(); ++pos) {
        const Index id = ws.id(pos);
        if (qp.lo(id) == qp.hi(id)) continue;  // equalities stay
        if (bland) {
          if (nu_[pos] < -mtol && (drop < 0 || id < ws.id(drop))) drop = pos;
        } else if (nu_[pos] < best) {
          best = nu_[pos];
          drop = pos;
        }
      }
      if (drop < 0) return finish(QpStatus::kOptimal, true);
      ws.drop(drop);
      clear_dependent();
      ++counters.changes;
      continue;
    }
    // Ratio test along p over the constraints not in the working set.
    double alpha = 1.0;
    Index block = -1;
    int bsig = 0;
    const double eps = 1e-12 * pmax;
    for (Index j = 0; j < dim; ++j) {
      if (ws.state(j) != 0 || dependent_[uz(j)] != 0) continue;
      const double sj = p_[j];
      if (sj < -eps && finite(qp.var_lo[j])) {
        const double a = std::max(0.0, d[j] - qp.var_lo[j]) / -sj;
        if (a < alpha) {
          alpha = a;
          block = j;
          bsig = 1;
        }
      } else if (sj > eps && finite(qp.var_hi[j])) {
        const double a = std::max(0.0, qp.var_hi[j] - d[j]) / sj;
        if (a < alpha) {
          alpha = a;
          block = j;
          bsig = -1;
        }
      }
    }
    for (Index r = 0; r < nr; ++r) {
      ap_[r] = qp.a.dot(r, p_.data());
      if (ws.state(dim + r) != 0 || dependent_[uz(dim + r)] != 0) continue;
      const double sr = ap_[r];
      const double e = eps * std::sqrt(qp.a.row_norm2(r));
      if (sr < -e && finite(qp.row_lo[r])) {
        const double a = std::max(0.0, ad_[r] - qp.row_lo[r]) / -sr;
        if (a < alpha) {
          alpha = a;
          block = dim + r;
          bsig = 1;
        }
      } else if (sr > e && finite(qp.row_hi[r])) {
        const double a = std::max(0.0, qp.row_hi[r] - ad_[r]) / sr;
        if (a < alpha) {
          alpha = a;
          block = dim + r;
          bsig = -1;
        }
      }
    }
    d += alpha * p_;
    ad_ += alpha * ap_;
    w_ += alpha * yw_;
    degenerate = alpha > 0.0 ? 0 : degenerate + 1;
    if (block >= 0) {
      if (!ws.add(qp, block, bsig, s.dependency_tolerance)) {
        // The blocker's normal lies in the span of the working set's (to
        // dependency_tolerance in the metric), so p, in their null space, moves along it:
        // its slope here is rounding, at most dependency_tolerance relative. Adding it
        // would make the set singular; it is skipped until a drop changes the set (at a
        // degenerate vertex, such as HS108's hexagon, several active rows are dependent).
        if (ws.state(block) != 0 || dependent_[uz(block)] != 0) {
          refresh_nu();
          return QpStatus::kNumerical;
        }
        dependent_[uz(block)] = 1;
        dependent_ids_.push_back(block);
        continue;
      }
      ++counters.changes;
    } else {
      have_nu = true;  // full step: nu_ are the multipliers at the new d
    }
  }
}

QpStatus QpSolver::dual(const QpData& qp, Vector& d, WorkingSet& ws, const QpSettings& s,
                        QpCounters& counters) {
  ftol_ = s.feasibility_tolerance;
  const Index dim = qp.dim();
  const Index nr = qp.rows();
  ws.clear();
  g_ = qp.c;
  qp.metric.lsolve(g_.data());
  qp.metric.ltsolve(g_.data());
  d = -g_;
  for (Index r = 0; r < nr; ++r) ad_[r] = qp.a.dot(r, d.data());
  auto value_of = [&](Index id) { return id < dim ? d[id] : ad_[id - dim]; };
  int it = 0;
  for (;;) {
    // Most violated constraint not in the working set.
    Index pick = -1;
    int psig = 0;
    double worst = 0.0;
    for (Index id = 0; id < dim + nr; ++id) {
      if (ws.state(id) != 0) continue;
      const double lo = qp.lo(id);
      const double hi = qp.hi(id);
      const double v = value_of(id);
      const double scale = id < dim ? 1.0 : std::sqrt(qp.a.row_norm2(id - dim));
      if (!(scale > 0.0)) {
        // A zero row: its bounds must contain 0.
        if ((finite(lo) && lo - v > tol(qp, id, lo)) || (finite(hi) && v - hi > tol(qp, id, hi))) {
          fill_multipliers(ws);
          return QpStatus::kInfeasible;
        }
        continue;
      }
      if (finite(lo) && lo - v > tol(qp, id, lo) && (lo - v) / scale > worst) {
        worst = (lo - v) / scale;
        pick = id;
        psig = 1;
      } else if (finite(hi) && v - hi > tol(qp, id, hi) && (v - hi) / scale > worst) {
        worst = (v - hi) / scale;
        pick = id;
        psig = -1;
      }
    }
    if (pick < 0) {
      fill_multipliers(ws);
      return QpStatus::kOptimal;
    }
    double u_p = 0.0;
    for (;;) {
      if (++it > s.max_iterations) {
        fill_multipliers(ws);
        return QpStatus::kIterationLimit;
      }
      ++counters.iterations;
      const Index k = ws.size();
      WorkingSet::normal(qp, pick, psig, n_.data());
      g_ = -n_;
      // p_ = z (primal direction), hd_ = -r (dual direction).
      ws.solve(qp, g_.data(), p_.data(), hd_.data());
      double t1 = kInf;
      Index kdrop = -1;
      for (Index pos = 0; pos < k; ++pos) {
        const Index id = ws.id(pos);
        if (qp.lo(id) == qp.hi(id)) continue;
        const double r = -hd_[pos];
        if (r > 1e-14) {
          const double ratio = nu_[pos] / r;
          if (ratio < t1) {
            t1 = ratio;
            kdrop = pos;
          }
        }
      }
      // z'n = |(I - QQ')L^{-1}n|^2: (numerically) zero when n depends on the set.
      const double zn = p_.dot(n_);
      const double wn = ws.last_w_norm2();
      double t2 = kInf;
      if (zn > s.dependency_tolerance * s.dependency_tolerance * wn && zn > 0.0) {
        const double v = value_of(pick);
        const double viol = psig > 0 ? qp.lo(pick) - v : v - qp.hi(pick);
        t2 = std::max(0.0, viol) / zn;
      }
      const double t = std::min(t1, t2);
      if (!(t < kInf)) {
        fill_multipliers(ws);
        return QpStatus::kInfeasible;
      }
      if (t2 < kInf) {
        d += t * p_;
        for (Index r = 0; r < nr; ++r) ad_[r] += t * qp.a.dot(r, p_.data());
      }
      for (Index pos = 0; pos < k; ++pos) nu_[pos] += t * hd_[pos];
      u_p += t;
      if (t2 <= t1) {
        if (!ws.add(qp, pick, psig, s.dependency_tolerance)) {
          fill_multipliers(ws);
          return QpStatus::kNumerical;
        }
        nu_[k] = u_p;
        ++counters.changes;
        break;
      }
      ws.drop(kdrop);
      for (Index pos = kdrop; pos + 1 < k; ++pos) nu_[pos] = nu_[pos + 1];
      ++counters.changes;
    }
  }
}

// --- BlockProjector ------------------------------------------------------------------

namespace {
Index find_root(std::vector<Index>& parent, Index i) {
  while (parent[uz(i)] != i) {
    parent[uz(i)] = parent[uz(parent[uz(i)])];
    i = parent[uz(i)];
  }
  return i;
}
}  // namespace

void BlockProjector::setup(const RowMatrix& pattern, Index dim) {
  blocks_.clear();
  free_vars_.clear();
  std::vector<Index> parent(uz(dim));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<bool> used(uz(dim), false);
  for (Index r = 0; r < pattern.rows; ++r) {
    const Index k0 = pattern.ptr[uz(r)];
    const Index k1 = pattern.ptr[uz(r) + 1];
    for (Index k = k0; k < k1; ++k) {
      used[uz(pattern.idx[uz(k)])] = true;
      const Index a = find_root(parent, pattern.idx[uz(k0)]);
      const Index b = find_root(parent, pattern.idx[uz(k)]);
      if (a != b) parent[uz(b)] = a;
    }
  }
  std::vector<Index> block_of_root(uz(dim), -1);
  std::vector<Index> local(uz(dim), -1);
  for (Index j = 0; j < dim; ++j) {
    if (!used[uz(j)]) {
      free_vars_.push_back(j);
      continue;
    }
    const Index root = find_root(parent, j);
    if (block_of_root[uz(root)] < 0) {
      block_of_root[uz(root)] = static_cast<Index>(blocks_.size());
      blocks_.emplace_back();
    }
    Block& b = blocks_[uz(block_of_root[uz(root)])];
    local[uz(j)] = static_cast<Index>(b.vars.size());
    b.vars.push_back(j);
  }
  // Rows with no entries are checked against their bounds in a block of their own.
  Index empty_block = -1;
  for (Index r = 0; r < pattern.rows; ++r) {
    const Index k0 = pattern.ptr[uz(r)];
    if (k0 == pattern.ptr[uz(r) + 1]) {
      if (empty_block < 0) {
        empty_block = static_cast<Index>(blocks_.size());
        blocks_.emplace_back();
      }
      blocks_[uz(empty_block)].rows.push_back(r);
      continue;
    }
    blocks_[uz(block_of_root[uz(find_root(parent, pattern.idx[uz(k0)]))])].rows.push_back(r);
  }
  for (Block& b : blocks_) {
    const auto nv = static_cast<Index>(b.vars.size());
    const auto nrb = static_cast<Index>(b.rows.size());
    b.qp.metric = Metric{nullptr, nv, 0, 1.0};
    b.qp.resize(nv, nrb);
    RowMatrix& a = b.qp.a;
    a.rows = nrb;
    a.cols = nv;
    a.ptr.assign(1, 0);
    a.idx.clear();
    for (Index r : b.rows) {
      for (Index k = pattern.ptr[uz(r)]; k < pattern.ptr[uz(r) + 1]; ++k) {
        a.idx.push_back(local[uz(pattern.idx[uz(k)])]);
      }
      a.ptr.push_back(static_cast<Index>(a.idx.size()));
    }
    a.val.setZero(static_cast<Index>(a.idx.size()));
    b.ws.setup(nv, nv + nrb);
    b.solver.setup(nv, nrb);
    b.d.setZero(nv);
  }
  var_lo_.setZero(dim);
  var_hi_.setZero(dim);
  zero_.setZero(dim);
}

bool BlockProjector::project_origin(const QpData& qp, Vector& d, const QpSettings& s,
                                    nlp::SolveCounters& counters) {
  refresh(qp);
  QpCounters qc;
  counters.projections += 1;
  const bool ok = project(zero_, d, s, qc);
  counters.qp_iterations += static_cast<int>(qc.iterations);
  return ok;
}

void BlockProjector::refresh(const QpData& qp) {
  var_lo_ = qp.var_lo.head(var_lo_.size());
  var_hi_ = qp.var_hi.head(var_hi_.size());
  for (Block& b : blocks_) {
    Index pos = 0;
    for (std::size_t i = 0; i < b.rows.size(); ++i) {
      const Index r = b.rows[i];
      for (Index k = qp.a.ptr[uz(r)]; k < qp.a.ptr[uz(r) + 1]; ++k) b.qp.a.val[pos++] = qp.a.val[k];
      b.qp.row_lo[static_cast<Index>(i)] = qp.row_lo[r];
      b.qp.row_hi[static_cast<Index>(i)] = qp.row_hi[r];
    }
    for (std::size_t i = 0; i < b.vars.size(); ++i) {
      b.qp.var_lo[static_cast<Index>(i)] = qp.var_lo[b.vars[i]];
      b.qp.var_hi[static_cast<Index>(i)] = qp.var_hi[b.vars[i]];
    }
  }
}

bool BlockProjector::project(const Vector& y0, Vector& out, const QpSettings& s,
                             QpCounters& counters) {
  bool ok = true;
  for (Index j : free_vars_) out[j] = std::clamp(y0[j], var_lo_[j], var_hi_[j]);
  for (Block& b : blocks_) {
    for (std::size_t i = 0; i < b.vars.size(); ++i) b.qp.c[static_cast<Index>(i)] = -y0[b.vars[i]];
    const QpStatus st = b.solver.dual(b.qp, b.d, b.ws, s, counters);
    if (st != QpStatus::kOptimal) ok = false;
    for (std::size_t i = 0; i < b.vars.size(); ++i) out[b.vars[i]] = b.d[static_cast<Index>(i)];
  }
  return ok;
}

}  // namespace ppfc::solvers::gpsqp
