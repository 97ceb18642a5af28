// gpsqp: the letter's QP method as a strategy — gradient projection with subspace
// minimisation (Nocedal & Wright, Algorithm 16.5 for bounds, section 18.6 for linear
// constraints), with the projection onto {row_lo <= A d <= row_hi, var_lo <= d <= var_hi}
// done exactly block by block (BlockProjector: in the condensed OCP the rows of one
// joint form one block).
//
// Each iteration: (1) the Cauchy point d_c = P(d - t g) on the projected-gradient arc,
// t by an Armijo arc search that starts at the curvature step g'g / g'Hg and is doubled
// while the model keeps falling (the first minimiser of the piecewise quadratic for
// bounds, approximated for general rows); (2) subspace minimisation: the constraints
// active at d_c are held as equalities and the step to the model's minimiser on that face
// is taken as far as feasibility allows. It stops when the face minimiser is reached and
// every inequality's multiplier has the right sign (a KKT point of the QP).
#include <algorithm>
#include <cmath>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

namespace {
// Gradient-projection iterations before the primal method takes over. The default closed
// loop never needs 5 (3000 periods); a joint pinned in a narrow interval zig-zagged for
// the whole QP cap (1780 iterations of up to 60 projections; 12 s for one period). The HS
// set reaches f* as often with 5 as with 20 + 2n (docs/gpsqp.md section 18).
constexpr int kHandover = 5;
}  // namespace

void GradientProjectionStrategy::setup(const QpData& qp) {
  const Index dim = qp.dim();
  working_set_.setup(dim, dim + qp.rows());
  solver_.setup(dim, qp.rows());
  projector_.setup(qp.a, dim);
  gradient_.setZero(dim);
  trial_.setZero(dim);
  best_.setZero(dim);
  point_.setZero(dim);
  p_.setZero(dim);
  nu_.setZero(dim + 1);
  y_.setZero(dim + qp.rows());
}

void GradientProjectionStrategy::configure(const QpSettings& qp, const QpSettings& projection,
                                           GpsqpOptions::CauchyStep) {
  settings_ = qp;
  projection_settings_ = projection;
}

bool GradientProjectionStrategy::project(const QpData& qp, Vector& d,
                                         nlp::SolveCounters& counters) {
  return projector_.project_origin(qp, d, projection_settings_, counters);
}

bool GradientProjectionStrategy::active(const QpData& qp, const Vector& d, Index id,
                                        int sigma) const {
  const Index dim = qp.dim();
  const double v = id < dim ? d[id] : qp.a.dot(id - dim, d.data());
  const double b = sigma > 0 ? qp.lo(id) : qp.hi(id);
  return finite(b) &&
         std::abs(v - b) <= settings_.feasibility_tolerance * std::max(1.0, std::abs(b));
}

// The working set of the face d lies on: equalities, then every active inequality
// (dependent normals are left out by WorkingSet::add).
void GradientProjectionStrategy::face(const QpData& qp, const Vector& d) {
  WorkingSet& w = working_set_;
  w.clear();
  const double dep = settings_.dependency_tolerance;
  for (Index id = 0; id < qp.num_ids(); ++id) {
    if (qp.lo(id) == qp.hi(id)) w.add(qp, id, 1, dep);
  }
  for (Index id = 0; id < qp.num_ids(); ++id) {
    if (w.state(id) != 0 || qp.lo(id) == qp.hi(id)) continue;
    if (active(qp, d, id, 1)) {
      w.add(qp, id, 1, dep);
    } else if (active(qp, d, id, -1)) {
      w.add(qp, id, -1, dep);
    }
  }
}

// The largest alpha in [0, 1] with d + alpha p feasible for the constraints off the face.
double GradientProjectionStrategy::max_step(const QpData& qp, const Vector& d,
                                            const Vector& p) const {
  const Index dim = qp.dim();
  double alpha = 1.0;
  const double eps = 1e-12 * std::max(1e-300, p.lpNorm<Eigen::Infinity>());
  for (Index j = 0; j < dim; ++j) {
    if (working_set_.state(j) != 0) continue;
    if (p[j] < -eps && finite(qp.var_lo[j])) {
      alpha = std::min(alpha, std::max(0.0, d[j] - qp.var_lo[j]) / -p[j]);
    } else if (p[j] > eps && finite(qp.var_hi[j])) {
      alpha = std::min(alpha, std::max(0.0, qp.var_hi[j] - d[j]) / p[j]);
    }
  }
  for (Index r = 0; r < qp.rows(); ++r) {
    if (working_set_.state(dim + r) != 0) continue;
    const double s = qp.a.dot(r, p.data());
    const double e = eps * std::sqrt(qp.a.row_norm2(r));
    const double v = qp.a.dot(r, d.data());
    if (s < -e && finite(qp.row_lo[r])) {
      alpha = std::min(alpha, std::max(0.0, v - qp.row_lo[r]) / -s);
    } else if (s > e && finite(qp.row_hi[r])) {
      alpha = std::min(alpha, std::max(0.0, qp.row_hi[r] - v) / s);
    }
  }
  return alpha;
}

// d <- the Cauchy point on the arc P(d - t g); false when the arc search found no decrease.
bool GradientProjectionStrategy::cauchy_point(const QpData& qp, Vector& d, QpCounters& qc) {
  const double g2 = gradient_.squaredNorm();
  if (!(g2 > 0.0)) return false;
  qp.metric.multiply(gradient_.data(), trial_.data());
  const double ghg = gradient_.dot(trial_);
  const double t0 = ghg > 0.0 ? g2 / ghg : 1.0;
  const double q0 = solver_.value(qp, d);
  auto arc = [&](double t, Vector& out) {
    point_ = d - t * gradient_;
    return projector_.project(point_, out, projection_settings_, qc);
  };
  auto sufficient = [&](const Vector& x, double q) {
    return q <= q0 + 1e-4 * gradient_.dot(x - d) && (x - d).lpNorm<Eigen::Infinity>() > 0.0;
  };
  double t = t0;
  double best_q = q0;
  bool found = false;
  for (int tries = 0; tries < 30; ++tries) {
    if (!arc(t, trial_)) return false;
    const double q = solver_.value(qp, trial_);
    if (sufficient(trial_, q)) {
      best_ = trial_;
      best_q = q;
      found = true;
      break;
    }
    t *= 0.5;
  }
  if (!found) return false;
  // Longer steps while the model keeps falling (the arc bends at the constraints, so
  // the first minimiser may lie past the unconstrained curvature step).
  if (t >= t0) {
    for (int tries = 0; tries < 30; ++tries) {
      t *= 2.0;
      if (!arc(t, trial_)) break;
      const double q = solver_.value(qp, trial_);
      if (!(q < best_q)) break;
      best_ = trial_;
      best_q = q;
    }
  }
  d = best_;
  return true;
}

QpStatus GradientProjectionStrategy::solve(QpData& qp, const QpStart&, Vector& d,
                                           nlp::SolveCounters& counters) {
  counters.qp_solves += 1;
  d.setZero();
  projector_.refresh(qp);
  QpCounters qc;
  // A feasible start: 0, or its projection.
  bool feasible0 = true;
  for (Index id = 0; id < qp.num_ids() && feasible0; ++id) {
    const double lo = qp.lo(id);
    const double hi = qp.hi(id);
    const double tol = settings_.feasibility_tolerance;
    if (lo > tol * std::max(1.0, std::abs(lo)) || -hi > tol * std::max(1.0, std::abs(hi))) {
      feasible0 = false;
    }
  }
  if (!feasible0) {
    if (!projector_.project_origin(qp, d, projection_settings_, counters)) {
      return QpStatus::kInfeasible;
    }
    face(qp, d);
    working_set_.make_exact(qp, d.data());
  }
  const double cscale = std::max(1.0, qp.c.lpNorm<Eigen::Infinity>());
  const double mtol = std::max(settings_.multiplier_tolerance, 1e-10) * cscale;
  QpStatus status = QpStatus::kIterationLimit;
  for (int it = 0; it < settings_.max_iterations; ++it) {
    if (settings_.deadline > 0.0 && settings_.clock != nullptr &&
        settings_.clock->seconds() > settings_.deadline) {
      status = QpStatus::kTimeBudget;
      break;
    }
    ++qc.iterations;
    qp.metric.multiply(d.data(), gradient_.data());
    gradient_ += qp.c;
    // The face of d: is d its minimiser with multipliers of the right signs (KKT)?
    face(qp, d);
    working_set_.solve(qp, gradient_.data(), p_.data(), nu_.data());
    const double pmax = p_.lpNorm<Eigen::Infinity>();
    bool kkt = !(pmax > 1e-13 * (1.0 + d.lpNorm<Eigen::Infinity>()));
    if (kkt) {
      for (Index pos = 0; pos < working_set_.size(); ++pos) {
        const Index id = working_set_.id(pos);
        if (qp.lo(id) != qp.hi(id) && nu_[pos] < -mtol) kkt = false;
      }
      if (kkt) {
        status = QpStatus::kOptimal;
        break;
      }
    }
    // (1) the Cauchy point; (2) the subspace step on its face. Past kHandover iterations
    // the faces still change (zig-zag between nearly parallel rows: a joint pinned in a
    // narrow interval, HS116), and the primal method finishes from d.
    if (it < kHandover && cauchy_point(qp, d, qc)) {
      counters.cauchy_steps += 1;
      face(qp, d);
      working_set_.make_exact(qp, d.data());  // the projection's rounding, off the face
      qp.metric.multiply(d.data(), gradient_.data());
      gradient_ += qp.c;
      working_set_.solve(qp, gradient_.data(), p_.data(), nu_.data());
    } else {
      // No descent along the arc (or kHandover iterations without a KKT face), yet the face's
      // multipliers say d is not a KKT point: a degenerate face (more active normals than
      // WorkingSet keeps, or a multiplier at rounding level). The primal active-set method
      // finishes from d on that face.
      QpCounters ac;
      status = solver_.primal(qp, d, working_set_, settings_, ac);
      qc.iterations += ac.iterations;
      qc.changes += ac.changes;
      y_ = solver_.y();
      counters.qp_iterations += static_cast<int>(qc.iterations);
      counters.active_set_changes += static_cast<int>(qc.changes);
      return status;
    }
    d += max_step(qp, d, p_) * p_;
    ++qc.changes;
  }
  // Multipliers of the final face (H d + c = sum y_id a_id).
  qp.metric.multiply(d.data(), gradient_.data());
  gradient_ += qp.c;
  face(qp, d);
  working_set_.solve(qp, gradient_.data(), p_.data(), nu_.data());
  y_.setZero();
  for (Index pos = 0; pos < working_set_.size(); ++pos) {
    y_[working_set_.id(pos)] = working_set_.sigma(pos) * nu_[pos];
  }
  counters.qp_iterations += static_cast<int>(qc.iterations);
  counters.active_set_changes += static_cast<int>(qc.changes);
  return status;
}

}  // namespace ppfc::solvers::gpsqp
