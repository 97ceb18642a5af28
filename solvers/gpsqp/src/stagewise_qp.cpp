// gpsqp's structured path: the primal active-set method on the stage-wise KKT system
// (stagewise.hpp). Each iteration solves the equality QP on the working set from the
// block factorisation (O(N)); a change at stage j re-factors stages j..0 only. The
// rules (ratio test, Dantzig then Bland, multiplier test) are those of QpSolver::primal
// (docs/gpsqp.md section 2), so both paths reach the same solution.
#include <algorithm>
#include <cmath>

#include "stagewise.hpp"

namespace ppfc::solvers::gpsqp {

void StagewiseStrategy::setup_stages(const nlp::StageStructure& st, const nlp::ProblemStructure& s,
                                     const QpModel& model) {
  model_ = &model;
  kkt_.setup(st, s, model.hessian_rows(), model.hessian_cols());
}

void StagewiseStrategy::setup(const QpData& qp) {
  const Index dim = qp.dim();
  projector_.setup(qp.a, dim);
  sigma_.assign(uz(dim + qp.rows()), 0);
  active_.clear();
  active_.reserve(uz(dim + qp.rows()));
  y_.setZero(dim + qp.rows());
  x_.setZero(dim);
  p_.setZero(dim);
}

void StagewiseStrategy::configure(const QpSettings& qp, const QpSettings& projection,
                                  GpsqpOptions::CauchyStep) {
  settings_ = qp;
  projection_settings_ = projection;
}

bool StagewiseStrategy::project(const QpData& qp, Vector& d, nlp::SolveCounters& counters) {
  return projector_.project_origin(qp, d, projection_settings_, counters);
}

double StagewiseStrategy::activity(const QpData& qp, Index id, const double* v) const {
  return id < qp.dim() ? v[id] : qp.a.dot(id - qp.dim(), v);
}

bool StagewiseStrategy::start_working_set(const QpData& qp, const Vector& d,
                                          const ActiveGuess& guess) {
  const Index n = qp.dim();
  for (const Index id : active_) sigma_[uz(id)] = 0;
  active_.clear();
  kkt_.clear_working_set();
  for (Index r = 0; r < qp.rows(); ++r) {
    if (!kkt_.is_equality_row(r)) continue;
    if (qp.row_lo[r] != qp.row_hi[r]) return false;  // the declared equalities changed
    sigma_[uz(n + r)] = 2;
  }
  for (Index c = 0; c < guess.size; ++c) {
    const Index id = guess.ids[uz(c)];
    const int sg = guess.sigmas[uz(c)];
    if (sigma_[uz(id)] != 0) continue;
    const double bound = sg > 0 ? qp.lo(id) : qp.hi(id);
    if (!finite(bound) || std::abs(activity(qp, id, d.data()) - bound) > tol(bound)) continue;
    sigma_[uz(id)] = sg;
    active_.push_back(id);
    kkt_.add(id);
  }
  if (kkt_.factor(qp)) return true;
  for (const Index id : active_) sigma_[uz(id)] = 0;  // dependent guesses: start cold
  active_.clear();
  kkt_.clear_working_set();
  return kkt_.factor(qp);
}

QpStatus StagewiseStrategy::solve(QpData& qp, const QpStart& start, Vector& d,
                                  nlp::SolveCounters& counters) {
  counters.qp_solves += 1;
  kkt_.load_hessian(model_->hessian_values());
  d.setZero();
  bool feasible0 = true;
  for (Index r = 0; r < qp.rows() && feasible0; ++r) {
    feasible0 = qp.row_lo[r] <= tol(qp.row_lo[r]) && -qp.row_hi[r] <= tol(qp.row_hi[r]);
  }
  if (!feasible0 && !project(qp, d, counters)) return QpStatus::kInfeasible;
  if (!start_working_set(qp, d, start.guess)) return QpStatus::kNumerical;
  QpCounters qc;
  const QpStatus st = iterate(qp, d, qc);
  counters.qp_iterations += static_cast<int>(qc.iterations);
  counters.active_set_changes += static_cast<int>(qc.changes);
  return st;
}

QpStatus StagewiseStrategy::iterate(const QpData& qp, Vector& d, QpCounters& qc) {
  const Index n = qp.dim();
  const double mtol =
      settings_.multiplier_tolerance * std::max(1.0, qp.c.lpNorm<Eigen::Infinity>());
  bool at_minimiser = false;  // d is the working set's minimiser, y_ its multipliers
  Index last_added = -1;      // the constraint added by the previous iteration
  int zero_steps = 0;
  for (int it = 0; it < settings_.max_iterations; ++it) {
    ++qc.iterations;
    if (settings_.clock != nullptr && settings_.deadline > 0.0 &&
        settings_.clock->seconds() > settings_.deadline) {
      return QpStatus::kTimeBudget;
    }
    if (!at_minimiser) {
      if (!kkt_.factor(qp) || !kkt_.solve(qp, sigma_, x_, y_)) {
        // A blocking constraint dependent on the working set globally (a stage-wise
        // dependence alone is regularised and refined by the factorisation): stop at the
        // feasible d reached so far, a descent step, as at the iteration cap.
        if (last_added < 0) return QpStatus::kNumerical;
        sigma_[uz(last_added)] = 0;
        active_.pop_back();
        kkt_.remove(last_added);
        if (!kkt_.factor(qp) || !kkt_.solve(qp, sigma_, x_, y_)) return QpStatus::kNumerical;
        return QpStatus::kIterationLimit;  // y_: the last regular working set's multipliers
      }
      last_added = -1;
      p_ = x_ - d;
      at_minimiser = p_.lpNorm<Eigen::Infinity>() <= 1e-13 * (1.0 + d.lpNorm<Eigen::Infinity>());
    }
    if (at_minimiser) {
      // Multiplier test: drop the most negative (Dantzig) or, after zero steps, the
      // smallest id with a negative multiplier (Bland).
      const bool bland = zero_steps >= settings_.bland_after;
      Index drop = -1;
      double worst = -mtol;
      for (const Index id : active_) {
        const double v = sigma_[uz(id)] * y_[id];
        if (v >= -mtol) continue;
        if (bland ? (drop < 0 || id < drop) : v < worst) {
          drop = id;
          worst = v;
        }
      }
      if (drop < 0) return QpStatus::kOptimal;
      sigma_[uz(drop)] = 0;
      active_.erase(std::find(active_.begin(), active_.end(), drop));
      kkt_.remove(drop);
      ++qc.changes;
      at_minimiser = false;
      continue;
    }
    // Ratio test along p over the constraints outside the working set.
    const double pnorm = p_.norm();
    double alpha = 1.0;
    Index block = -1;
    int block_sigma = 0;
    for (Index id = 0; id < qp.num_ids(); ++id) {
      if (sigma_[uz(id)] != 0) continue;
      const double ap = activity(qp, id, p_.data());
      const double anorm = id < n ? 1.0 : std::sqrt(qp.a.row_norm2(id - n));
      if (std::abs(ap) <= 1e-12 * pnorm * anorm) continue;
      const double bound = ap < 0.0 ? qp.lo(id) : qp.hi(id);
      if (!finite(bound)) continue;
      const double ratio = std::max(0.0, (bound - activity(qp, id, d.data())) / ap);
      if (ratio < alpha) {
        alpha = ratio;
        block = id;
        block_sigma = ap < 0.0 ? 1 : -1;
      }
    }
    d += alpha * p_;
    if (block < 0) {
      d = x_;
      at_minimiser = true;
      zero_steps = 0;
      continue;
    }
    zero_steps = alpha > 0.0 ? 0 : zero_steps + 1;
    sigma_[uz(block)] = block_sigma;
    active_.push_back(block);
    kkt_.add(block);
    last_added = block;
    ++qc.changes;
  }
  return QpStatus::kIterationLimit;
}

}  // namespace ppfc::solvers::gpsqp
