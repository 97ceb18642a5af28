// gpsqp: globalisation — the l1 merit function, the backtracking line search with one
// second-order correction, and the elastic QP of inconsistent linearisations.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

// --- elastic QP ------------------------------------------------------------------------------

void ElasticQp::setup(const QpModel& model, const GpsqpOptions& o) {
  const Index n = model.num_variables();
  const Index m = model.num_constraints();
  const RowMatrix& a = model.qp.a;
  const Index ne = n + 2 * m;
  qp_.metric = Metric{&model.factor, n, 2 * m, o.elastic_regularization};
  qp_.resize(ne, m);
  qp_.a.rows = m;
  qp_.a.cols = ne;
  qp_.a.ptr.assign(uz(m) + 1, 0);
  for (Index r = 0; r < m; ++r) qp_.a.ptr[uz(r) + 1] = a.ptr[uz(r) + 1] + 2 * (r + 1);
  qp_.a.idx.assign(a.idx.size() + 2 * uz(m), 0);
  qp_.a.val.setZero(static_cast<Index>(qp_.a.idx.size()));
  // Row r of the elastic A: the row of J, then +1 at v_r and -1 at w_r.
  for (Index r = 0; r < m; ++r) {
    Index pos = qp_.a.ptr[uz(r)];
    for (Index k = a.ptr[uz(r)]; k < a.ptr[uz(r) + 1]; ++k) qp_.a.idx[uz(pos++)] = a.idx[uz(k)];
    qp_.a.idx[uz(pos)] = n + r;
    qp_.a.val[pos++] = 1.0;
    qp_.a.idx[uz(pos)] = n + m + r;
    qp_.a.val[pos] = -1.0;
  }
  // Jacobian entry k: its CSR position in J (as in model.qp.a), shifted by the 2 r slack
  // entries of the rows above.
  const auto& jac_row = model.jacobian_rows();
  jac_to_row_.assign(jac_row.size(), 0);
  std::vector<Index> next(a.ptr.begin(), a.ptr.end() - 1);
  for (std::size_t k = 0; k < jac_row.size(); ++k) {
    const Index r = jac_row[k];
    jac_to_row_[k] = next[uz(r)]++ + 2 * r;
  }
  working_set_.setup(ne, ne + m);
  solver_.setup(ne, m);
  d_.setZero(ne);
}

QpStatus ElasticQp::solve(const QpModel& model, const Vector& jac, double rho, const QpSettings& s,
                          const GpsqpOptions& o, Vector& d, nlp::SolveCounters& counters) {
  counters.elastic_qps += 1;
  const QpData& qp = model.qp;
  const Index n = model.num_variables();
  const Index m = model.num_constraints();
  const Index ne = n + 2 * m;
  for (std::size_t k = 0; k < jac_to_row_.size(); ++k) {
    qp_.a.val[jac_to_row_[k]] = jac[static_cast<Index>(k)];
  }
  qp_.c.head(n) = qp.c;
  qp_.c.tail(2 * m).setConstant(rho);
  qp_.var_lo.head(n) = qp.var_lo;
  qp_.var_hi.head(n) = qp.var_hi;
  qp_.var_lo.tail(2 * m).setZero();
  qp_.var_hi.tail(2 * m).setConstant(kInf);
  qp_.row_lo = qp.row_lo;
  qp_.row_hi = qp.row_hi;
  // Start: d = 0 with the slacks that make every row feasible, all active constraints.
  d_.setZero();
  for (Index r = 0; r < m; ++r) {
    if (qp.row_lo[r] > 0.0) d_[n + r] = qp.row_lo[r];
    if (qp.row_hi[r] < 0.0) d_[n + m + r] = -qp.row_hi[r];
  }
  working_set_.clear();
  const double ftol = o.feasibility_tolerance;
  for (Index id = 0; id < ne + m; ++id) {
    const double lo = qp_.lo(id);
    const double hi = qp_.hi(id);
    const double v = id < ne ? d_[id] : qp_.a.dot(id - ne, d_.data());
    if (lo == hi) {
      working_set_.add(qp_, id, 1, o.dependency_tolerance);
    } else if (finite(lo) && std::abs(v - lo) <= ftol * std::max(1.0, std::abs(lo))) {
      working_set_.add(qp_, id, 1, o.dependency_tolerance);
    } else if (finite(hi) && std::abs(v - hi) <= ftol * std::max(1.0, std::abs(hi))) {
      working_set_.add(qp_, id, -1, o.dependency_tolerance);
    }
  }
  QpCounters qc;
  const QpStatus st = solver_.primal(qp_, d_, working_set_, s, qc);
  counters.qp_iterations += static_cast<int>(qc.iterations);
  counters.active_set_changes += static_cast<int>(qc.changes);
  d = d_.head(n);
  return st;
}

// --- merit and line search ----------------------------------------------------------------

void Globalization::setup(Index n, Index m) {
  penalties_.setZero(m);
  saved_row_lo_.setZero(m);
  saved_row_hi_.setZero(m);
  saved_step_.setZero(n);
}

void Globalization::start(bool feasible_path, const GpsqpOptions& o) {
  o_ = &o;
  feasible_path_ = feasible_path;
  penalties_.setConstant(feasible_path ? 0.0 : o.penalty_initial);
}

double Globalization::row_violation(const nlp::ProblemStructure& s, const Vector& g, Index r) {
  // Violations at the level of rounding errors (1e-14 relative) do not count: a penalty
  // times evaluation noise would otherwise swamp the decrease near a solution.
  const double viol = std::max({0.0, s.g_lower[r] - g[r], g[r] - s.g_upper[r]});
  return viol > 1e-14 * (1.0 + std::abs(g[r])) ? viol : 0.0;
}

double Globalization::violation_l1(const nlp::ProblemStructure& s, const Vector& g) {
  double v = 0.0;
  for (Index r = 0; r < s.num_constraints; ++r) v += row_violation(s, g, r);
  return v;
}

double Globalization::weighted_violation(const nlp::ProblemStructure& s, const Vector& g) const {
  double v = 0.0;
  for (Index r = 0; r < s.num_constraints; ++r) v += penalties_[r] * row_violation(s, g, r);
  return v;
}

// The merit decreases along the QP step when w_i >= |lambda_i| for every row.
void Globalization::update_penalties(const Vector& qp_lambda) {
  if (!o_->row_penalties) {
    const double need = 1.1 * qp_lambda.lpNorm<Eigen::Infinity>() + 1e-6;
    for (Index r = 0; r < penalties_.size(); ++r) penalties_[r] = std::max(penalties_[r], need);
    return;
  }
  for (Index r = 0; r < penalties_.size(); ++r) {
    const double need = 1.1 * std::abs(qp_lambda[r]) + 1e-6;
    penalties_[r] = std::max(need, 0.5 * (penalties_[r] + need));
  }
}

void Globalization::evaluate_trial(Evaluator& eval, const nlp::ProblemStructure& s,
                                   const Iterate& at, const Vector& d, double alpha,
                                   Iterate& trial) {
  trial.x = at.x + alpha * d;
  for (Index j = 0; j < s.num_variables; ++j) {
    trial.x[j] = std::clamp(trial.x[j], s.x_lower[j], s.x_upper[j]);
  }
  trial.f = eval.objective(trial.x);
  if (s.num_constraints > 0) eval.constraints(trial.x, trial.g);
}

LineSearchResult Globalization::search(Evaluator& eval, const nlp::ProblemStructure& s,
                                       QpModel& model, const Iterate& at, Iterate& trial, Vector& d,
                                       const Vector& qp_lambda, bool elastic,
                                       CorrectionQp& correction, nlp::SolveCounters& counters,
                                       const nlp::SolverOptions& log) {
  const GpsqpOptions& o = *o_;
  const QpData& qp = model.qp;
  if (!feasible_path_) update_penalties(qp_lambda);
  const double viol0 = weighted_violation(s, at.g);
  double lin_viol = 0.0;
  if (elastic) {
    for (Index r = 0; r < s.num_constraints; ++r) {
      const double ad = qp.a.dot(r, d.data());
      lin_viol += penalties_[r] * std::max({0.0, qp.row_lo[r] - ad, ad - qp.row_hi[r]});
    }
  }
  const double phi0 = at.f + viol0;
  double dphi = at.grad.dot(d) - (viol0 - lin_viol);
  dphi = std::min(dphi, 0.0);
  step_norm_ = d.lpNorm<Eigen::Infinity>();
  // Feasible path: the QP step also restores the rows' rounding-level violations (the
  // KKT solve leaves ~1e-13), and f pays lambda' A d for it. With large multipliers
  // that dwarfs the optimality part -d' H d near a solution (hp 256 on the multiple-
  // shooting OCP: |lambda| 840 over 3584 rows, f rose by 3e-10 per full step and the
  // search stalled with the dual residual at 1e-4). The Armijo test on the Lagrangian
  // f + lambda' g, whose slope along d is g'd + lambda' A d, separates the two; it is
  // computed at the first failed test only (the closed loop's solves rarely get there).
  double lambda_ad = std::numeric_limits<double>::quiet_NaN(), dlag = 0.0;
  LineSearchResult res;
  bool tried_soc = false;
  for (;;) {
    evaluate_trial(eval, s, at, d, res.alpha, trial);
    const double phi = trial.f + weighted_violation(s, trial.g);
    // Armijo, relaxed by 10 eps |phi| for rounding errors (as Ipopt's line search).
    const double noise = 10.0 * std::numeric_limits<double>::epsilon() * std::abs(phi0);
    if (log.print_level > 1) {
      nlp::log_printf(log, "  ls alpha=%.3e phi-phi0=%.6e dphi=%.6e |d|=%.3e\n", res.alpha,
                      phi - phi0, dphi, step_norm_);
    }
    if (phi <= phi0 + o.armijo * res.alpha * dphi + noise || step_norm_ == 0.0) break;
    // Feasible path, full step: when both the predicted and the actual change of f are
    // below 1e-11 |f|, the test compares evaluation noise (cancellation in the residuals
    // makes it far larger than eps |f|; seen on the multiple-shooting OCP, where the line
    // search then stalled). The step is taken, and convergence is judged by the KKT test.
    const double tiny = 1e-11 * std::max(1.0, std::abs(phi0));
    if (feasible_path_ && res.alpha == 1.0 && -dphi <= tiny && phi - phi0 <= tiny) break;
    if (feasible_path_ && std::isnan(lambda_ad)) {
      lambda_ad = 0.0;
      for (Index r = 0; r < s.num_constraints; ++r) {
        lambda_ad += qp_lambda[r] * qp.a.dot(r, d.data());
      }
      dlag = std::min(at.grad.dot(d) + lambda_ad, 0.0);
    }
    // Only a restoration at the rounding level of f: beyond it, lambda' g would trade
    // violation (within the tolerance) against f.
    if (feasible_path_ && std::abs(lambda_ad) <= 1e-8 * std::max(1.0, std::abs(phi0)) &&
        lagrangian_decrease(s, at, trial, qp_lambda, res.alpha * dlag)) {
      break;
    }
    if (res.alpha == 1.0 && !tried_soc && !feasible_path_ && o.second_order_correction &&
        !elastic) {
      tried_soc = true;
      if (second_order_correction(eval, s, model, at, trial, d, phi0, dphi, correction, counters)) {
        break;
      }
    }
    res.alpha *= o.backtrack;
    counters.line_search_backtracks += 1;
    if (res.alpha < o.min_step) return res;
  }
  res.accepted = true;
  return res;
}

bool Globalization::lagrangian_decrease(const nlp::ProblemStructure& s, const Iterate& at,
                                        const Iterate& trial, const Vector& lambda,
                                        double dlag) const {
  // Only within the feasibility tolerance, where the feasible path's iterates stay.
  double lag = trial.f - at.f;
  for (Index r = 0; r < s.num_constraints; ++r) {
    const double viol = std::max({0.0, s.g_lower[r] - trial.g[r], trial.g[r] - s.g_upper[r]});
    if (viol > o_->feasibility_tolerance * (1.0 + std::abs(trial.g[r]))) return false;
    lag += lambda[r] * (trial.g[r] - at.g[r]);
  }
  const double noise = 10.0 * std::numeric_limits<double>::epsilon() * std::abs(at.f);
  return lag <= o_->armijo * dlag + noise;
}

// Shifts the linearised constraints by the curvature seen along d and solves the QP once
// more from the same model; the corrected full step is accepted on sufficient decrease.
bool Globalization::second_order_correction(Evaluator& eval, const nlp::ProblemStructure& s,
                                            QpModel& model, const Iterate& at, Iterate& trial,
                                            Vector& d, double phi0, double dphi,
                                            CorrectionQp& correction,
                                            nlp::SolveCounters& counters) {
  QpData& qp = model.qp;
  saved_row_lo_ = qp.row_lo;
  saved_row_hi_ = qp.row_hi;
  for (Index r = 0; r < s.num_constraints; ++r) {
    const double ad = qp.a.dot(r, d.data());
    const double shift = trial.g[r] - at.g[r] - ad;
    qp.row_lo[r] -= shift;
    qp.row_hi[r] -= shift;
  }
  saved_step_ = d;
  const QpStatus st = correction.solve_correction();
  counters.second_order_corrections += 1;
  bool ok = false;
  if (st == QpStatus::kOptimal) {
    evaluate_trial(eval, s, at, d, 1.0, trial);
    const double phi = trial.f + weighted_violation(s, trial.g);
    ok = phi <= phi0 + o_->armijo * dphi;
  }
  qp.row_lo = saved_row_lo_;
  qp.row_hi = saved_row_hi_;
  if (!ok) d = saved_step_;
  return ok;
}

}  // namespace ppfc::solvers::gpsqp
