// gpsqp: null-space elimination of the linear equalities on the feasible path
// (variable reduction, docs/gpsqp.md section 11).
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

namespace {
bool is_linear_equality(const nlp::ProblemStructure& s, const QpModel& model, Index r) {
  return model.linear()[uz(r)] && s.g_lower[r] == s.g_upper[r] && finite(s.g_lower[r]);
}
}  // namespace

bool EqualityReduction::update(const nlp::ProblemStructure& s, QpModel& model, const Vector& jac,
                               const GpsqpOptions& o) {
  active_ = false;
  rebuilt_ = false;
  const Index m = model.num_constraints();
  if (o.equality_elimination == GpsqpOptions::EqualityElimination::kNever || !model.all_linear() ||
      model.quasi_newton() || m == 0) {
    return false;
  }
  bool same = built_ && built_jacobian_.size() == jac.size() && built_jacobian_ == jac;
  Index me = 0;
  for (Index r = 0; r < m; ++r) {
    const bool eq = is_linear_equality(s, model, r);
    me += eq ? 1 : 0;
    if (same && (is_equality_[uz(r)] != 0) != eq) same = false;
  }
  if (same) {
    active_ = usable_;
    return active_;
  }
  // Rebuild (allocates: only when the equality rows or the Jacobian values changed).
  built_ = true;
  usable_ = false;
  built_jacobian_ = jac;
  is_equality_.assign(uz(m), 0);
  if (me == 0 || !rebuild(s, model, jac, me)) return false;
  build_reduced_rows(model);
  usable_ = true;
  active_ = true;
  rebuilt_ = true;
  return true;
}

// The basis: B from the pivot columns of a fully pivoted LU of the equality Jacobian,
// Z = P [-B^{-1} N; I] by variable.
bool EqualityReduction::rebuild(const nlp::ProblemStructure& s, QpModel& model, const Vector& jac,
                                Index me) {
  const Index n = model.num_variables();
  const Index m = model.num_constraints();
  const auto& jac_row = model.jacobian_rows();
  const auto& jac_col = model.jacobian_cols();
  std::vector<Index> eq_index(uz(m), -1), eq_list;
  for (Index r = 0; r < m; ++r) {
    if (is_linear_equality(s, model, r)) {
      is_equality_[uz(r)] = 1;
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
  if (rank == 0 || rank >= n) return false;
  basic_.assign(uz(rank), 0);
  for (Index p = 0; p < rank; ++p) basic_[uz(p)] = lu.permutationQ().indices()[p];
  // The independent equality rows: all of them at full row rank, else the pivot columns
  // of a fully pivoted LU of the basic columns' transpose.
  equality_rows_.assign(uz(rank), 0);
  if (rank == me) {
    for (Index p = 0; p < rank; ++p) equality_rows_[uz(p)] = eq_list[uz(p)];
  } else {
    Matrix bt(rank, me);
    for (Index p = 0; p < rank; ++p) bt.row(p) = ae.col(basic_[uz(p)]).transpose();
    Eigen::FullPivLU<Matrix> lr(bt);
    for (Index p = 0; p < rank; ++p) {
      equality_rows_[uz(p)] = eq_list[uz(lr.permutationQ().indices()[p])];
    }
  }
  num_basic_ = rank;
  num_reduced_ = n - rank;
  const Index mb = num_basic_;
  const Index nr = num_reduced_;
  std::vector<Index> pos_of(uz(n), -1);  // basic: p; nonbasic k: -(k + 2)
  for (Index p = 0; p < mb; ++p) pos_of[uz(basic_[uz(p)])] = p;
  std::vector<Index> nonbasic;
  for (Index j = 0; j < n; ++j) {
    if (pos_of[uz(j)] < 0) {
      pos_of[uz(j)] = -(static_cast<Index>(nonbasic.size()) + 2);
      nonbasic.push_back(j);
    }
  }
  Matrix b(mb, mb), nn(mb, nr);
  for (Index p = 0; p < mb; ++p) {
    const Index e = eq_index[uz(equality_rows_[uz(p)])];
    for (Index q = 0; q < mb; ++q) b(p, q) = ae(e, basic_[uz(q)]);
    for (Index k = 0; k < nr; ++k) nn(p, k) = ae(e, nonbasic[uz(k)]);
  }
  Eigen::FullPivLU<Matrix> blu(b);
  if (!blu.isInvertible()) return false;
  basis_inverse_ = blu.inverse();
  const Matrix zb = -basis_inverse_ * nn;  // exact zeros where B^{-1} N is structurally zero
  z_ptr_.assign(uz(n) + 1, 0);
  z_index_.clear();
  std::vector<double> zv;
  reduced_of_.assign(uz(n + m), -1);
  for (Index j = 0; j < n; ++j) {
    const Index p = pos_of[uz(j)];
    reduced_of_[uz(j)] = p < 0 ? -p - 2 : nr + p;
    if (p < 0) {
      z_index_.push_back(-p - 2);
      zv.push_back(1.0);
    } else {
      for (Index k = 0; k < nr; ++k) {
        if (zb(p, k) != 0.0) {
          z_index_.push_back(k);
          zv.push_back(zb(p, k));
        }
      }
    }
    z_ptr_[uz(j) + 1] = static_cast<Index>(z_index_.size());
  }
  z_value_ = Eigen::Map<const Vector>(zv.data(), static_cast<Index>(zv.size()));
  model.load_jacobian(jac);
  return true;
}

// Reduced rows: the basic variables (rows of Z), then the kept rows (A Z); the id maps
// and the workspace.
void EqualityReduction::build_reduced_rows(const QpModel& model) {
  const Index n = model.num_variables();
  const Index m = model.num_constraints();
  const Index mb = num_basic_;
  const Index nr = num_reduced_;
  const RowMatrix& full = model.qp.a;
  kept_rows_.clear();
  for (Index r = 0; r < m; ++r) {
    if (is_equality_[uz(r)] == 0) kept_rows_.push_back(r);
  }
  num_kept_ = static_cast<Index>(kept_rows_.size());
  const Index mi = num_kept_;
  qp.metric = Metric{&factor, nr, 0, 1.0};
  qp.resize(nr, mb + mi);
  RowMatrix& a = qp.a;
  a.rows = mb + mi;
  a.cols = nr;
  a.ptr.assign(1, 0);
  a.idx.clear();
  std::vector<double> av;
  for (Index p = 0; p < mb; ++p) {
    const Index j = basic_[uz(p)];
    for (Index k = z_ptr_[uz(j)]; k < z_ptr_[uz(j) + 1]; ++k) {
      a.idx.push_back(z_index_[uz(k)]);
      av.push_back(z_value_[k]);
    }
    a.ptr.push_back(static_cast<Index>(a.idx.size()));
  }
  Vector acc = Vector::Zero(nr);
  std::vector<char> touched(uz(nr), 0);
  for (Index i : kept_rows_) {
    acc.setZero();
    std::fill(touched.begin(), touched.end(), 0);
    for (Index k = full.ptr[uz(i)]; k < full.ptr[uz(i) + 1]; ++k) {
      const Index j = full.idx[uz(k)];
      const double v = full.val[k];
      for (Index t = z_ptr_[uz(j)]; t < z_ptr_[uz(j) + 1]; ++t) {
        acc[z_index_[uz(t)]] += v * z_value_[t];
        touched[uz(z_index_[uz(t)])] = 1;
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
  original_of_.assign(uz(nr + mb + mi), -1);
  for (Index q = 0; q < mi; ++q) reduced_of_[uz(n + kept_rows_[uz(q)])] = nr + mb + q;
  for (Index id = 0; id < n + m; ++id) {
    if (reduced_of_[uz(id)] >= 0) original_of_[uz(reduced_of_[uz(id)])] = id;
  }
  factor.setup_dense(nr);
  step.setZero(nr);
  particular_.setZero(n);
  equality_residual_.setZero(mb);
  basic_work_.setZero(mb);
  basic_solution_.setZero(mb);
  hd_.setZero(n);
  shifted_grad_.setZero(n);
}

void EqualityReduction::reduce_hessian(const QpModel& model) {
  // M = Z' H Z from the problem's lower-triangle entries and the rows of Z.
  const auto& hess_row = model.hessian_rows();
  const auto& hess_col = model.hessian_cols();
  const Vector& hvals = model.hessian_values();
  const Index nr = num_reduced_;
  Matrix& mm = factor.dense();
  mm.setZero();
  double* md = mm.data();
  for (std::size_t k = 0; k < hess_row.size(); ++k) {
    const double h = hvals[static_cast<Index>(k)];
    if (h == 0.0) continue;
    const Index r = hess_row[k];
    const Index c = hess_col[k];
    for (Index a = z_ptr_[uz(r)]; a < z_ptr_[uz(r) + 1]; ++a) {
      const double ha = h * z_value_[a];
      const Index ia = z_index_[uz(a)];
      for (Index b = z_ptr_[uz(c)]; b < z_ptr_[uz(c) + 1]; ++b) {
        const double v = ha * z_value_[b];
        md[ia + nr * z_index_[uz(b)]] += v;
        if (r != c) md[z_index_[uz(b)] + nr * ia] += v;
      }
    }
  }
}

void EqualityReduction::to_null_space(const Vector& v, Vector& out) const {
  out.setZero();
  for (Index j = 0; j < static_cast<Index>(z_ptr_.size()) - 1; ++j) {
    for (Index k = z_ptr_[uz(j)]; k < z_ptr_[uz(j) + 1]; ++k)
      out[z_index_[uz(k)]] += z_value_[k] * v[j];
  }
}

void EqualityReduction::reduce_qp(const QpModel& model, const Vector& grad) {
  const QpData& full = model.qp;
  const Index n = model.num_variables();
  const Index nr = num_reduced_;
  const Index mb = num_basic_;
  // d_p: basic components with B d_pB = r_E (the equality residuals), nonbasic 0.
  particular_.setZero();
  bool any = false;
  for (Index p = 0; p < mb; ++p) {
    equality_residual_[p] = full.row_lo[equality_rows_[uz(p)]];
    any = any || equality_residual_[p] != 0.0;
  }
  shifted_grad_ = grad;
  if (any) {
    basic_solution_.noalias() = basis_inverse_ * equality_residual_;
    for (Index p = 0; p < mb; ++p) particular_[basic_[uz(p)]] = basic_solution_[p];
    model.hessian_multiply(particular_, hd_);
    shifted_grad_ += hd_;
  }
  to_null_space(shifted_grad_, qp.c);
  for (Index j = 0; j < n; ++j) {
    const Index id = reduced_of_[uz(j)];
    if (id < nr) {
      qp.var_lo[id] = full.var_lo[j];
      qp.var_hi[id] = full.var_hi[j];
    } else {
      qp.row_lo[id - nr] = full.var_lo[j] - particular_[j];
      qp.row_hi[id - nr] = full.var_hi[j] - particular_[j];
    }
  }
  for (Index q = 0; q < num_kept_; ++q) {
    const Index i = kept_rows_[uz(q)];
    const double ad = any ? full.a.dot(i, particular_.data()) : 0.0;
    qp.row_lo[mb + q] = full.row_lo[i] - ad;
    qp.row_hi[mb + q] = full.row_hi[i] - ad;
  }
}

void EqualityReduction::expand(const QpModel& model, const Vector& grad, const Vector& y, Vector& d,
                               Multipliers& out) {
  const Index n = model.num_variables();
  const Index nr = num_reduced_;
  const Index mb = num_basic_;
  // d = Z y + d_p, and the multipliers of the full QP.
  d = particular_;
  for (Index j = 0; j < n; ++j) {
    for (Index k = z_ptr_[uz(j)]; k < z_ptr_[uz(j) + 1]; ++k)
      d[j] += z_value_[k] * step[z_index_[uz(k)]];
  }
  for (Index j = 0; j < n; ++j) {
    const double v = y[reduced_of_[uz(j)]];
    out.z_lower[j] = std::max(0.0, v);
    out.z_upper[j] = std::max(0.0, -v);
  }
  out.lambda.setZero();
  for (Index k = 0; k < num_kept_; ++k) out.lambda[kept_rows_[uz(k)]] = -y[nr + mb + k];
  // Equality multipliers from the basic columns of H d + c + A_I' lam - z_l + z_u
  // + A_E' lam_E = 0.
  model.hessian_multiply(d, hd_);
  hd_ += grad;
  for (Index k = 0; k < num_kept_; ++k) {
    const Index i = kept_rows_[uz(k)];
    model.qp.a.axpy(i, out.lambda[i], hd_.data());
  }
  hd_ += out.z_upper - out.z_lower;
  for (Index p = 0; p < mb; ++p) basic_work_[p] = hd_[basic_[uz(p)]];
  basic_solution_.noalias() = basis_inverse_.transpose() * basic_work_;
  for (Index p = 0; p < mb; ++p) out.lambda[equality_rows_[uz(p)]] = -basic_solution_[p];
}

}  // namespace ppfc::solvers::gpsqp
