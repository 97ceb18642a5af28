// gpsqp: making the QP model strictly convex — augmented-Lagrangian convexification on
// the predicted active set, then the smallest sufficient diagonal shift.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

// H + rho sum_A a a' / |a|^2, with c - rho sum_A a b / |a|^2, leaves the QP solution
// unchanged while A stays active, and makes H positive definite for a large enough rho at
// points satisfying the second-order sufficient conditions (Debreu). The normals are
// scaled to unit length: with raw normals, rows whose gradients differ by orders of
// magnitude (HS106: 2.5e-3 to 5e3) set rho by the largest one and the range tried never
// reaches the small ones' curvature.
bool QpModel::convexify(const ActiveGuess& guess, nlp::SolveCounters& counters) {
  const bool sp = factor.is_sparse();
  if (sp) {
    saved_h_values_ = factor.sparse_values();
    normals_outer_values_.setZero();
  } else {
    saved_h_ = factor.dense();
    normals_outer_.setZero();
  }
  normals_times_bounds_.setZero();
  bool any = false;
  auto accumulate = [&](Index id, int sig) {
    const double b = sig > 0 ? qp.lo(id) : qp.hi(id);
    if (!finite(b)) return;
    any = true;
    if (sp) {
      if (id < n_) {
        normals_outer_values_[diagonal_slot_[uz(id)]] += 1.0;
        normals_times_bounds_[id] += b;
        return;
      }
      const Index r = id - n_;
      double norm2 = 0.0;
      for (Index k = qp.a.ptr[uz(r)]; k < qp.a.ptr[uz(r) + 1]; ++k)
        norm2 += qp.a.val[k] * qp.a.val[k];
      if (norm2 == 0.0) return;
      const double w = 1.0 / norm2;
      for (Index k = outer_ptr_[uz(r)]; k < outer_ptr_[uz(r) + 1]; ++k) {
        normals_outer_values_[outer_slot_[uz(k)]] +=
            w * qp.a.val[outer_a_[uz(k)]] * qp.a.val[outer_b_[uz(k)]];
      }
      qp.a.axpy(r, w * b, normals_times_bounds_.data());
      return;
    }
    normal_.setZero();
    WorkingSet::normal(qp, id, 1, normal_.data());
    const double norm2 = normal_.squaredNorm();
    if (norm2 == 0.0) return;
    normals_outer_.noalias() += (normal_ / norm2) * normal_.transpose();
    normals_times_bounds_ += (b / norm2) * normal_;
  };
  for (Index r = 0; r < m_; ++r) {
    if (qp.row_lo[r] == qp.row_hi[r]) accumulate(n_ + r, 1);
  }
  for (Index c = 0; c < guess.size; ++c) {
    const Index id = guess.ids[uz(c)];
    if (qp.lo(id) != qp.hi(id)) accumulate(id, guess.sigmas[uz(c)]);
  }
  if (!any) return false;
  double hmax = 0.0, amax = 0.0;
  if (sp) {
    for (Index j = 0; j < n_; ++j) {
      hmax = std::max(hmax, std::abs(saved_h_values_[diagonal_slot_[uz(j)]]));
      amax = std::max(amax, normals_outer_values_[diagonal_slot_[uz(j)]]);
    }
  } else {
    hmax = saved_h_.diagonal().cwiseAbs().maxCoeff();
    amax = normals_outer_.diagonal().maxCoeff();
  }
  const double hscale = std::max(1.0, hmax);
  const double ascale = std::max(1e-12, amax);
  for (double rho = hscale / ascale; rho <= 1e6 * hscale / ascale; rho *= 10.0) {
    if (sp) {
      factor.sparse_values() = saved_h_values_ + rho * normals_outer_values_;
    } else {
      factor.dense() = saved_h_ + rho * normals_outer_;
    }
    if (factor.factor(0.0)) {
      qp.c -= rho * normals_times_bounds_;
      counters.convexifications += 1;
      return true;
    }
  }
  if (sp) {
    factor.sparse_values() = saved_h_values_;
  } else {
    factor.dense() = saved_h_;
  }
  return false;
}

double regularize(SpdFactor& f, double last_shift, const GpsqpOptions& o, const char* failure,
                  nlp::SolveCounters& counters, bool refine) {
  const double scale = std::max(1.0, f.max_abs_diagonal());
  double shift = std::max(o.regularization_min * scale, last_shift / 4.0);
  double failed = 0.0;
  while (!f.factor(shift)) {
    failed = shift;
    shift *= 10.0;
    if (shift > o.regularization_max * scale) {
      throw Failure{SolveStatus::kNumericalFailure, failure};
    }
  }
  // Indefinite (exact) Hessians: the factor-of-ten bracket [failed, shift] is narrowed to
  // a factor of 1.33 (four geometric bisections). Along the most negative curvature the
  // model's curvature is shift - |lambda_min|: overshooting by up to ten damped exactly
  // the steps that leave a saddle (HS33 after its escape, HS116: 500 iterations at
  // |d| = 1e-6).
  if (refine && failed > 0.0 && failed > o.regularization_min * scale) {
    for (int i = 0; i < 4; ++i) {
      const double mid = std::sqrt(failed * shift);
      if (f.factor(mid)) {
        shift = mid;
      } else {
        failed = mid;
      }
    }
    if (!f.factor(shift)) throw Failure{SolveStatus::kNumericalFailure, failure};
  }
  counters.regularizations += 1;
  return shift;
}

}  // namespace ppfc::solvers::gpsqp
