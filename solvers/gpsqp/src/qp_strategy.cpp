// gpsqp: the QP strategy of the SQP iteration — a feasible start (projection), an
// optional projected-gradient (Cauchy) step, then the primal active-set method.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

void ActiveSetStrategy::setup(const QpData& qp) {
  const Index dim = qp.dim();
  working_set_.setup(dim, dim + qp.rows());
  solver_.setup(dim, qp.rows());
  projector_.setup(qp.a, dim);
  gradient_.setZero(dim);
  cauchy_point_.setZero(dim);
}

void ActiveSetStrategy::configure(const QpSettings& qp, const QpSettings& projection,
                                  GpsqpOptions::CauchyStep cauchy) {
  settings_ = qp;
  projection_settings_ = projection;
  cauchy_ = cauchy;
}

bool ActiveSetStrategy::project(const QpData& qp, Vector& d, nlp::SolveCounters& counters) {
  return projector_.project_origin(qp, d, projection_settings_, counters);
}

QpStatus ActiveSetStrategy::solve(QpData& qp, const QpStart& start, Vector& d,
                                  nlp::SolveCounters& counters) {
  counters.qp_solves += 1;
  const double ftol = settings_.feasibility_tolerance;
  // A feasible start: d = 0, or its projection onto the linearised feasible set.
  d.setZero();
  bool feasible0 = true;
  for (Index r = 0; r < qp.rows() && feasible0; ++r) {
    const double lo = qp.row_lo[r];
    const double hi = qp.row_hi[r];
    if (lo > ftol * std::max(1.0, std::abs(lo)) || -hi > ftol * std::max(1.0, std::abs(hi))) {
      feasible0 = false;
    }
  }
  if (!feasible0 && !project(qp, d, counters)) return QpStatus::kInfeasible;
  const bool cauchy =
      start.allow_cauchy && (cauchy_ == GpsqpOptions::CauchyStep::kAlways ||
                             (cauchy_ == GpsqpOptions::CauchyStep::kAuto && !start.warm));
  if (cauchy) cauchy_step(qp, d, !feasible0, counters);
  start_working_set(qp, d, start.guess, cauchy || !start.warm);
  QpCounters qc;
  const QpStatus st = solver_.primal(qp, d, working_set_, settings_, qc);
  counters.qp_iterations += static_cast<int>(qc.iterations);
  counters.active_set_changes += static_cast<int>(qc.changes);
  return st;
}

// Projected-gradient step d_c = P(d - t g), t from the curvature along g, with
// backtracking on sufficient decrease of the QP objective.
bool ActiveSetStrategy::cauchy_step(const QpData& qp, Vector& d, bool refreshed,
                                    nlp::SolveCounters& counters) {
  qp.metric.multiply(d.data(), gradient_.data());
  gradient_ += qp.c;
  const double g2 = gradient_.squaredNorm();
  if (!(g2 > 0.0)) return false;
  qp.metric.multiply(gradient_.data(), cauchy_point_.data());
  const double ghg = gradient_.dot(cauchy_point_);
  double t = ghg > 0.0 ? g2 / ghg : 1.0;
  if (!refreshed) projector_.refresh(qp);
  const double q0 = solver_.value(qp, d);
  QpCounters qc;
  bool taken = false;
  for (int tries = 0; tries < 4; ++tries) {
    Vector& y0 = solver_.scratch();
    y0 = d - t * gradient_;
    if (!projector_.project(y0, cauchy_point_, projection_settings_, qc)) break;
    const double q1 = solver_.value(qp, cauchy_point_);
    if (q1 < q0 + 1e-4 * gradient_.dot(cauchy_point_ - d)) {
      d = cauchy_point_;
      counters.cauchy_steps += 1;
      taken = true;
      break;
    }
    t *= 0.25;
  }
  counters.qp_iterations += static_cast<int>(qc.iterations);
  return taken;
}

// Equalities, then the guessed constraints active at d, then (all_active) every other
// constraint active at d.
void ActiveSetStrategy::start_working_set(const QpData& qp, const Vector& d,
                                          const ActiveGuess& guess, bool all_active) {
  const double ftol = settings_.feasibility_tolerance;
  const double dep = settings_.dependency_tolerance;
  const Index nq = qp.dim();
  const Index mq = qp.rows();
  auto active = [&](Index id, int sig) {
    const double v = id < nq ? d[id] : qp.a.dot(id - nq, d.data());
    const double b = sig > 0 ? qp.lo(id) : qp.hi(id);
    return finite(b) && std::abs(v - b) <= ftol * std::max(1.0, std::abs(b));
  };
  WorkingSet& w = working_set_;
  w.clear();
  for (Index id = 0; id < nq + mq; ++id) {
    if (qp.lo(id) == qp.hi(id)) w.add(qp, id, 1, dep);
  }
  for (Index c = 0; c < guess.size; ++c) {
    const Index id = guess.ids[uz(c)];
    if (w.state(id) == 0 && active(id, guess.sigmas[uz(c)]))
      w.add(qp, id, guess.sigmas[uz(c)], dep);
  }
  if (!all_active) return;
  for (Index id = 0; id < nq + mq; ++id) {
    if (w.state(id) != 0) continue;
    if (active(id, 1)) {
      w.add(qp, id, 1, dep);
    } else if (active(id, -1)) {
      w.add(qp, id, -1, dep);
    }
  }
}

}  // namespace ppfc::solvers::gpsqp
