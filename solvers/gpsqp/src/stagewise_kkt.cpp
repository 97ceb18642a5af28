// gpsqp's structured path: the block-tridiagonal KKT factorisation (stagewise.hpp).
//
// Unknowns of stage k: y_k = [x_k; w_k] (its variables, then the multipliers w = -y of
// its working rows). Block row k of the KKT system reads
//   E_k y_{k-1}^x + K_k y_k + E_{k+1}' y_{k+1} = r_k,
//   K_k = [H_kk A_kk'; A_kk 0],  E_k = [H_{k,k-1}; A_{k,k-1}]  (columns: x_{k-1} only).
// Eliminating from the last stage, D_{N-1} = K_{N-1} and
//   D_k = K_k - E_{k+1}' D_{k+1}^{-1} E_{k+1}  (only its x-block changes),
// which is the Riccati recursion: D_k is the KKT matrix of stages k..N-1 with x_{k-1}
// fixed. A block is nonsingular when the stage's rows are independent and the Hessian is
// positive definite on the null space of stages k..N-1 (input weights in an OCP).
// Global variables g: [T G; G' K_g] with T the tridiagonal part; Y = T^{-1} G (|g|
// block solves), D_g = K_g - G' Y, then y_g = D_g^{-1} (r_g - G' T^{-1} r_T) and
// y_T = T^{-1} r_T - Y y_g.
//
// A stage's block is singular when its working rows are dependent within the stage
// although not globally: with x_{k-1} fixed the dynamics leave the stage only its inputs,
// so a working state bound beyond them needs the previous stage. Such a block is factored
// with -delta I on its working inequality slots (the penalty form of those rows, which
// the earlier stages then see in their cost-to-go) and solve() refines against the exact
// system; the refinement contracts by ~delta |a|^-2 per step, |a| the (global) coupling
// of the dependent combination, and does not converge for a globally dependent set.
#include <algorithm>
#include <cmath>

#include "stagewise.hpp"

namespace ppfc::solvers::gpsqp {

bool use_structured(const nlp::StageStructure* stages, const nlp::ProblemStructure& s,
                    nlp::HessianMode mode, bool quasi_newton, const GpsqpOptions& o) {
  using LS = GpsqpOptions::LinearSolver;
  if (o.linear_solver != LS::kStructured && o.linear_solver != LS::kAuto) return false;
  const bool possible = stages != nullptr && !quasi_newton && s.all_constraints_linear() &&
                        mode != nlp::HessianMode::kNone;
  if (o.linear_solver == LS::kStructured) {
    if (!possible) {
      throw nlp::ProblemError(
          "linear_solver=structured needs a declared stage structure, linear constraints and "
          "an exact or Gauss-Newton Hessian");
    }
    return true;
  }
  return possible && o.structured_min_stages > 0 && stages->num_stages() >= o.structured_min_stages;
}

void StagewiseKkt::setup(const nlp::StageStructure& st, const nlp::ProblemStructure& s,
                         const std::vector<Index>& hess_row, const std::vector<Index>& hess_col) {
  n_ = s.num_variables;
  const Index m = s.num_constraints;
  const Index ns = st.num_stages();
  stages_.assign(uz(ns), Stage{});
  var_stage_.assign(uz(n_), 0);
  var_local_.assign(uz(n_), 0);
  row_stage_.assign(uz(m), 0);
  equality_.assign(uz(m), 0);
  global_ = Stage{};
  global_.vars = st.global;
  border_ = !st.global.empty();
  const auto ng = static_cast<Index>(st.global.size());
  for (Index l = 0; l < ng; ++l) {
    var_stage_[uz(st.global[uz(l)])] = -1;
    var_local_[uz(st.global[uz(l)])] = l;
  }
  global_.active.reserve(uz(ng));
  global_.h.setZero(ng, ng);
  global_.d.setZero(2 * ng, 2 * ng);
  global_.perm.assign(uz(2 * ng), 0);
  global_.r.setZero(2 * ng);
  global_.z.setZero(2 * ng);
  for (Index k = 0; k < ns; ++k) {
    Stage& g = stages_[uz(k)];
    g.vars = st.variables[uz(k)];
    for (std::size_t l = 0; l < g.vars.size(); ++l) {
      var_stage_[uz(g.vars[l])] = k;
      var_local_[uz(g.vars[l])] = static_cast<Index>(l);
    }
    for (const Index r : st.rows[uz(k)]) row_stage_[uz(r)] = k;
  }
  for (Index r = 0; r < m; ++r) {
    equality_[uz(r)] = s.g_lower[r] == s.g_upper[r] ? 1 : 0;
    if (equality_[uz(r)] != 0) stages_[uz(row_stage_[uz(r)])].eq_rows.push_back(r);
  }
  for (Index k = 0; k < ns; ++k) {
    Stage& g = stages_[uz(k)];
    const Index nv = g.nv();
    const Index nprev = k > 0 ? stages_[uz(k) - 1].nv() : 0;
    const auto rows = static_cast<Index>(st.rows[uz(k)].size());
    const Index cap = nv + rows + nv;  // every row and bound of the stage working
    g.active.reserve(uz(cap));
    g.h.setZero(nv, nv);
    g.hx.setZero(nv, nprev);
    g.d.setZero(cap, cap);
    g.e.setZero(cap, nprev);
    g.x.setZero(cap, nprev);
    g.perm.assign(uz(cap), 0);
    g.r.setZero(cap);
    g.z.setZero(cap);
    g.hg.setZero(nv, ng);
    g.g.setZero(cap, ng);
    g.yg.setZero(cap, ng);
  }
  const std::size_t nnz = hess_row.size();
  hess_row_ = hess_row;
  hess_col_ = hess_col;
  rx_.setZero(n_);
  dx_.setZero(n_);
  rw_.setZero(n_ + m);
  dy_.setZero(n_ + m);
  h_stage_.assign(nnz, 0);
  h_block_.assign(nnz, 0);
  h_r_.assign(nnz, 0);
  h_c_.assign(nnz, 0);
  for (std::size_t e = 0; e < nnz; ++e) {
    Index r = hess_row[e], c = hess_col[e];
    if (var_stage_[uz(r)] < var_stage_[uz(c)]) std::swap(r, c);  // r in the later stage
    h_stage_[e] = var_stage_[uz(r)];
    h_block_[e] = var_stage_[uz(c)] < 0                    ? (var_stage_[uz(r)] < 0 ? 3 : 2)
                  : var_stage_[uz(r)] == var_stage_[uz(c)] ? 0
                                                           : 1;
    h_r_[e] = var_local_[uz(r)];
    h_c_[e] = var_local_[uz(c)];
  }
  dirty_ = ns - 1;
  global_dirty_ = true;
}

Index StagewiseKkt::stage_of_id(Index id) const {
  return id < n_ ? var_stage_[uz(id)] : row_stage_[uz(id - n_)];
}

void StagewiseKkt::load_hessian(const Vector& values) {
  hess_values_ = &values;
  for (Stage& g : stages_) {
    g.h.setZero();
    g.hx.setZero();
    g.hg.setZero();
  }
  global_.h.setZero();
  for (std::size_t e = 0; e < h_stage_.size(); ++e) {
    const double v = values[static_cast<Index>(e)];
    if (h_block_[e] >= 2) {
      Stage& g = stage_or_global(h_stage_[e]);
      if (h_block_[e] == 2) {
        g.hg(h_r_[e], h_c_[e]) += v;
      } else {
        g.h(h_r_[e], h_c_[e]) += v;
        if (h_r_[e] != h_c_[e]) g.h(h_c_[e], h_r_[e]) += v;
      }
      continue;
    }
    Stage& g = stages_[uz(h_stage_[e])];
    if (h_block_[e] == 0) {
      g.h(h_r_[e], h_c_[e]) += v;
      if (h_r_[e] != h_c_[e]) g.h(h_c_[e], h_r_[e]) += v;
    } else {
      g.hx(h_r_[e], h_c_[e]) += v;
    }
  }
  dirty_ = num_stages() - 1;
  global_dirty_ = true;
}

void StagewiseKkt::add(Index id) {
  const Index k = stage_of_id(id);
  stage_or_global(k).active.push_back(id);
  touch(k);
}

void StagewiseKkt::remove(Index id) {
  const Index k = stage_of_id(id);
  auto& a = stage_or_global(k).active;
  a.erase(std::find(a.begin(), a.end(), id));
  touch(k);
}

void StagewiseKkt::clear_working_set() {
  for (Stage& g : stages_) {
    g.active.clear();
    g.delta = 0.0;
  }
  global_.active.clear();
  dirty_ = num_stages() - 1;
  global_dirty_ = true;
}

Index StagewiseKkt::slot_id(const Stage& st, Index i) const {
  const auto ne = static_cast<Index>(st.eq_rows.size());
  return i < ne ? n_ + st.eq_rows[uz(i)] : st.active[uz(i - ne)];
}

void StagewiseKkt::normal_into(const QpData& qp, Index id, Index k, Index slot) {
  Stage& g = stages_[uz(k)];
  if (id < n_) {
    g.d(slot, var_local_[uz(id)]) = 1.0;
    g.d(var_local_[uz(id)], slot) = 1.0;
    return;
  }
  const Index r = id - n_;
  for (Index q = qp.a.ptr[uz(r)]; q < qp.a.ptr[uz(r) + 1]; ++q) {
    const Index c = qp.a.idx[uz(q)];
    const Index l = var_local_[uz(c)];
    if (var_stage_[uz(c)] < 0) {
      g.g(slot, l) += qp.a.val[q];
    } else if (var_stage_[uz(c)] == k) {
      g.d(slot, l) += qp.a.val[q];
      g.d(l, slot) += qp.a.val[q];
    } else {
      g.e(slot, l) += qp.a.val[q];
    }
  }
}

void StagewiseKkt::assemble(Index k, const QpData& qp) {
  Stage& g = stages_[uz(k)];
  const Index b = g.size(), nv = g.nv();
  g.d.topLeftCorner(b, b).setZero();
  g.d.topLeftCorner(nv, nv) = g.h;
  g.e.topRows(b).setZero();
  if (k > 0) g.e.topRows(nv) = g.hx;
  if (border_) {
    g.g.topRows(b).setZero();
    g.g.topRows(nv) = g.hg;
  }
  for (Index i = nv; i < b; ++i) normal_into(qp, slot_id(g, i - nv), k, i);
  const Index first_inequality = nv + static_cast<Index>(g.eq_rows.size());
  for (Index i = first_inequality; i < b && g.delta > 0.0; ++i) g.d(i, i) = -g.delta;
  if (k + 1 < num_stages()) {
    const Stage& next = stages_[uz(k) + 1];
    const Index bn = next.size();
    g.d.topLeftCorner(nv, nv).noalias() -= next.e.topRows(bn).transpose() * next.x.topRows(bn);
  }
}

bool StagewiseKkt::lu(Stage& st) {
  const Index b = st.size();
  auto m = st.d.topLeftCorner(b, b);
  // Singular when a pivot is negligible against its column in the block: the blocks mix
  // scales (cost-to-go 1e12 against input weights 1e-3 in the OCP), so one scale for
  // the whole block would take an ill-conditioned block for a singular one.
  auto column_scale = st.r.head(b);  // workspace (solve() rewrites r)
  for (Index j = 0; j < b; ++j) column_scale[j] = m.col(j).cwiseAbs().maxCoeff();
  for (Index j = 0; j < b; ++j) {
    Index p = j;
    m.col(j).tail(b - j).cwiseAbs().maxCoeff(&p);
    p += j;
    if (!(std::abs(m(p, j)) > 1e-13 * column_scale[j])) return false;
    st.perm[uz(j)] = p;
    if (p != j) m.row(j).swap(m.row(p));
    const Index t = b - j - 1;
    if (t == 0) continue;
    m.col(j).tail(t) /= m(j, j);
    m.bottomRightCorner(t, t).noalias() -= m.col(j).tail(t) * m.row(j).tail(t);
  }
  return true;
}

void StagewiseKkt::lu_solve(const Stage& st, Eigen::Ref<Matrix> v) const {
  const Index b = st.size();
  for (Index j = 0; j < b; ++j) v.row(j).swap(v.row(st.perm[uz(j)]));
  const auto m = st.d.topLeftCorner(b, b);
  m.triangularView<Eigen::UnitLower>().solveInPlace(v);
  m.triangularView<Eigen::Upper>().solveInPlace(v);
}

void StagewiseKkt::factor_border(bool stages_changed) {
  // Y = T^{-1} G by the same two sweeps as solve(), on |g| columns at once (T unchanged:
  // only the global block's working bounds changed, Y stays).
  const Index ns = num_stages(), ng = global_.nv();
  for (Index k = ns - 1; k >= 0 && stages_changed; --k) {
    Stage& g = stages_[uz(k)];
    const Index b = g.size(), nv = g.nv();
    g.yg.topRows(b) = g.g.topRows(b);
    if (k + 1 < ns) {
      const Stage& next = stages_[uz(k) + 1];
      g.yg.topRows(nv).noalias() -=
          next.e.topRows(next.size()).transpose() * next.yg.topRows(next.size());
    }
    lu_solve(g, g.yg.topRows(b));
  }
  for (Index k = 1; k < ns && stages_changed; ++k) {
    Stage& g = stages_[uz(k)];
    const Stage& prev = stages_[uz(k) - 1];
    g.yg.topRows(g.size()).noalias() -= g.x.topRows(g.size()) * prev.yg.topRows(prev.nv());
  }
  // D_g = [H_gg A_g'; A_g 0] - G' Y (A_g: the working bounds of global variables).
  const Index bg = global_.size();
  auto d = global_.d.topLeftCorner(bg, bg);
  d.setZero();
  d.topLeftCorner(ng, ng) = global_.h;
  for (Index i = ng; i < bg; ++i) {
    const Index l = var_local_[uz(global_.active[uz(i - ng)])];
    d(i, l) = d(l, i) = 1.0;
  }
  for (const Stage& g : stages_) {
    d.topLeftCorner(ng, ng).noalias() -= g.g.topRows(g.size()).transpose() * g.yg.topRows(g.size());
  }
}

void StagewiseKkt::lu_solve(const Stage& st, double* v) const {
  const Index b = st.size();
  for (Index j = 0; j < b; ++j) std::swap(v[j], v[st.perm[uz(j)]]);
  Eigen::Map<Vector> x(v, b);
  const auto m = st.d.topLeftCorner(b, b);
  m.triangularView<Eigen::UnitLower>().solveInPlace(x);
  m.triangularView<Eigen::Upper>().solveInPlace(x);
}

bool StagewiseKkt::factor_stage(Index k, const QpData& qp) {
  Stage& g = stages_[uz(k)];
  assemble(k, qp);
  if (!lu(g)) {
    // Dependent within the stage: the penalty form of its inequality rows. delta absolute
    // (the slots' columns are unit bounds and rows): above the pivot test's 1e-13 of a
    // unit column, and small against the cross-stage coupling of the dependent
    // combination, so that the refinement contracts by ~1e-3 per step (section 15).
    if (g.delta > 0.0 || g.active.empty()) return false;
    g.delta = 1e-10;
    assemble(k, qp);
    if (!lu(g)) return false;
  }
  regularised_ += g.delta > 0.0 ? 1 : 0;
  if (k > 0) {
    const Index b = g.size();
    auto x = g.x.topRows(b);
    x = g.e.topRows(b);
    for (Index j = 0; j < b; ++j) x.row(j).swap(x.row(g.perm[uz(j)]));
    const auto m = g.d.topLeftCorner(b, b);
    m.triangularView<Eigen::UnitLower>().solveInPlace(x);
    m.triangularView<Eigen::Upper>().solveInPlace(x);
  }
  return true;
}

bool StagewiseKkt::factor(const QpData& qp) {
  const bool stages_changed = dirty_ >= 0;
  const bool changed = stages_changed || global_dirty_;
  for (Index k = dirty_; k >= 0; --k) {
    if (!factor_stage(k, qp)) return false;  // dirty_ stays: the next factor starts here
    dirty_ = k - 1;
  }
  if (border_ && changed) {
    factor_border(stages_changed);
    if (!lu(global_)) return false;
    global_dirty_ = false;
  }
  ++factorizations_;
  return true;
}

template <class F>
void StagewiseKkt::for_each_working(F&& f) const {
  for (const Stage& g : stages_) {
    for (const Index r : g.eq_rows) f(n_ + r);
    for (const Index id : g.active) f(id);
  }
  for (const Index id : global_.active) f(id);
}

bool StagewiseKkt::solve(const QpData& qp, const std::vector<int>& sigma, Vector& x, Vector& y) {
  bool regularised = false;
  for (const Stage& g : stages_) regularised = regularised || g.delta > 0.0;
  rx_ = -qp.c;
  double scale = 1.0 + rx_.lpNorm<Eigen::Infinity>();
  for_each_working([&](Index id) {
    rw_[id] = sigma[uz(id)] == -1 ? qp.hi(id) : qp.lo(id);  // equalities: lo == hi
    scale = std::max(scale, 1.0 + std::abs(rw_[id]));
  });
  sweep(rx_, rw_, x, y);
  if (!regularised) return true;
  // Iterative refinement on the exact KKT system (the factor is of the regularised one).
  for (int step = 0; step < 8; ++step) {
    if (residual(qp, sigma, x, y) <= 1e-13 * scale) return true;
    sweep(rx_, rw_, dx_, dy_);
    x += dx_;
    y += dy_;
  }
  return residual(qp, sigma, x, y) <= 1e-9 * scale;
}

double StagewiseKkt::residual(const QpData& qp, const std::vector<int>& sigma, const Vector& x,
                              const Vector& y) {
  // rx = -c - H x + A_W' y (y: the multipliers, = -w), rw = b_W - A_W x.
  rx_ = -qp.c;
  const Vector& hv = *hess_values_;
  for (std::size_t e = 0; e < hess_row_.size(); ++e) {
    const Index r = hess_row_[e], c = hess_col_[e];
    const double v = hv[static_cast<Index>(e)];
    rx_[r] -= v * x[c];
    if (r != c) rx_[c] -= v * x[r];
  }
  double worst = 0.0;
  for_each_working([&](Index id) {
    const double b = sigma[uz(id)] == -1 ? qp.hi(id) : qp.lo(id);
    if (id < n_) {
      rx_[id] += y[id];
      rw_[id] = b - x[id];
    } else {
      const Index r = id - n_;
      for (Index q = qp.a.ptr[uz(r)]; q < qp.a.ptr[uz(r) + 1]; ++q) {
        rx_[qp.a.idx[uz(q)]] += qp.a.val[q] * y[id];
      }
      rw_[id] = b - qp.a.dot(r, x.data());
    }
    worst = std::max(worst, std::abs(rw_[id]));
  });
  return std::max(worst, rx_.lpNorm<Eigen::Infinity>());
}

void StagewiseKkt::sweep(const Vector& rx, const Vector& rw, Vector& x, Vector& y) {
  const Index ns = num_stages();
  for (Index k = ns - 1; k >= 0; --k) {
    Stage& g = stages_[uz(k)];
    const Index b = g.size(), nv = g.nv();
    for (Index l = 0; l < nv; ++l) g.r[l] = rx[g.vars[uz(l)]];
    for (Index i = nv; i < b; ++i) g.r[i] = rw[slot_id(g, i - nv)];
    if (k + 1 < ns) {
      const Stage& next = stages_[uz(k) + 1];
      const Index bn = next.size();
      g.r.head(nv).noalias() -= next.e.topRows(bn).transpose() * next.z.head(bn);
    }
    g.z.head(b) = g.r.head(b);
    lu_solve(g, g.z.data());
  }
  for (Index k = 1; k < ns; ++k) {
    Stage& g = stages_[uz(k)];
    const Stage& prev = stages_[uz(k) - 1];
    g.z.head(g.size()).noalias() -= g.x.topRows(g.size()) * prev.z.head(prev.nv());
  }
  y.setZero();
  if (border_) {
    const Index ng = global_.nv(), bg = global_.size();
    for (Index l = 0; l < ng; ++l) global_.z[l] = rx[global_.vars[uz(l)]];
    for (Index i = ng; i < bg; ++i) global_.z[i] = rw[global_.active[uz(i - ng)]];
    for (const Stage& g : stages_) {
      global_.z.head(ng).noalias() -= g.g.topRows(g.size()).transpose() * g.z.head(g.size());
    }
    lu_solve(global_, global_.z.data());
    for (Stage& g : stages_)
      g.z.head(g.size()).noalias() -= g.yg.topRows(g.size()) * global_.z.head(ng);
    for (Index l = 0; l < ng; ++l) x[global_.vars[uz(l)]] = global_.z[l];
    for (Index i = ng; i < bg; ++i) y[global_.active[uz(i - ng)]] = -global_.z[i];
  }
  for (const Stage& g : stages_) {
    const Index b = g.size(), nv = g.nv();
    for (Index l = 0; l < nv; ++l) x[g.vars[uz(l)]] = g.z[l];
    for (Index i = nv; i < b; ++i) y[slot_id(g, i - nv)] = -g.z[i];
  }
}

}  // namespace ppfc::solvers::gpsqp
