// gpsqp: Hessian updates from the steps of a solve — the symmetric rank-one secant
// correction of a Gauss-Newton matrix and the damped BFGS matrix.
#include <cmath>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

void HessianUpdate::setup(Index n, bool quasi_newton, bool secant, bool sparse) {
  quasi_newton_ = quasi_newton;
  secant_ = secant;
  if (quasi_newton) {
    bfgs_.setIdentity(n, n);
    bs_.setZero(n);
    damped_y_.setZero(n);
  }
  s_.setZero(n);
  y_.setZero(n);
  // Dense S: on the dense path, or in the null space of the reduced QP (sized there).
  const Index ns = secant && !sparse ? n : 0;
  correction_.setZero(ns, ns);
  residual_.setZero(ns);
  has_pair_ = false;
  bfgs_scaled_ = false;
}

void HessianUpdate::restart_bfgs(bool keep_bfgs) {
  // The BFGS matrix is kept only for a primal-dual warm start (the curvature seen by the
  // previous solve); otherwise it restarts.
  if (quasi_newton_ && !keep_bfgs) {
    bfgs_.setIdentity();
    bfgs_scaled_ = false;
  }
  if (secant_) {
    correction_.setZero();
    has_pair_ = false;
  }
}

void HessianUpdate::restart_secant(Index secant_dim) {
  if (!secant_) return;
  if (correction_.rows() != secant_dim) {  // allocates only when the reduction appears or goes
    correction_.setZero(secant_dim, secant_dim);
    residual_.setZero(secant_dim);
    reduced_s_.setZero(secant_dim);
    reduced_y_.setZero(secant_dim);
  }
  correction_.setZero();
  has_pair_ = false;
}

void HessianUpdate::record(double alpha) {
  if (secant_) {
    has_pair_ = true;
    last_alpha_ = alpha;
  }
  if (quasi_newton_) bfgs_update();
}

void HessianUpdate::apply_secant(Matrix& h, const Vector& s, const Vector& y) {
  applied_ = false;
  if (!secant_ || correction_.rows() != h.rows()) return;
  if (has_pair_) {
    // SR1 on the correction: (H_GN(x) + S+) s = y for the last step s and gradient
    // change y, skipped when the update would be ill-defined.
    residual_ = y;
    residual_.noalias() -= h * s;
    residual_.noalias() -= correction_ * s;
    const double den = residual_.dot(s);
    if (std::abs(den) > 1e-8 * residual_.norm() * s.norm() && den != 0.0) {
      correction_.noalias() += (residual_ / den) * residual_.transpose();
    }
    has_pair_ = false;
  }
  h += correction_;
  applied_ = true;
}

void HessianUpdate::apply_secant_reduced(Matrix& h, const EqualityReduction& reduction) {
  applied_ = false;
  if (!secant_ || correction_.rows() != h.rows()) return;
  if (has_pair_) {
    // The same SR1 correction in the null space: s_r = alpha y (the last reduced step),
    // y_r = Z' (change of the Lagrangian gradient).
    reduced_s_ = last_alpha_ * reduction.step;
    reduction.to_null_space(y_, reduced_y_);
  }
  apply_secant(h, reduced_s_, reduced_y_);
}

bool HessianUpdate::drop_secant(Matrix& h) {
  if (!applied_) return false;
  h -= correction_;
  correction_.setZero();
  applied_ = false;
  return true;
}

void HessianUpdate::bfgs_update() {
  // s = x_new - x, y = grad L(x_new, lambda_qp) - grad L(x, lambda_qp).
  const double sy = s_.dot(y_);
  if (!bfgs_scaled_) {
    const double yy = y_.squaredNorm();
    if (sy > 0.0 && yy > 0.0) {
      bfgs_.setIdentity();
      bfgs_ *= yy / sy;
      bfgs_scaled_ = true;
    }
  }
  bs_.noalias() = bfgs_ * s_;
  const double sbs = s_.dot(bs_);
  if (!(sbs > 0.0)) return;
  double theta = 1.0;
  if (sy < damping_ * sbs) theta = (1.0 - damping_) * sbs / (sbs - sy);
  damped_y_ = theta * y_ + (1.0 - theta) * bs_;
  const double sr = s_.dot(damped_y_);
  if (!(sr > 0.0)) return;
  bfgs_.noalias() -= (bs_ / sbs) * bs_.transpose();
  bfgs_.noalias() += (damped_y_ / sr) * damped_y_.transpose();
}

}  // namespace ppfc::solvers::gpsqp
