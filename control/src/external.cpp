#include "ppfc/control/external.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ppfc::control {

LayerHeightController::LayerHeightController(double gain, double desired_height, double max_speed,
                                             ReadingGuard guard, double integral_gain,
                                             double integral_limit)
    : gain_(gain),
      desired_height_(desired_height),
      max_speed_(max_speed),
      guard_(guard),
      integral_gain_(integral_gain),
      integral_limit_(integral_limit) {
  if (!std::isfinite(gain) || gain < 0.0) {
    throw std::invalid_argument("layer-height controller: gain k_h must be finite and >= 0");
  }
  if (!std::isfinite(desired_height) || desired_height < 0.0) {
    throw std::invalid_argument("layer-height controller: desired height must be finite, >= 0");
  }
  if (!(max_speed > 0.0)) {
    throw std::invalid_argument("layer-height controller: max_speed must be > 0");
  }
  if (!(guard.max_reading_age > 0.0)) {
    throw std::invalid_argument("layer-height controller: max_reading_age must be > 0");
  }
  if (!(guard.outlier_gate > 0.0)) {
    throw std::invalid_argument("layer-height controller: outlier_gate must be > 0");
  }
  if (guard.reanchor_after < 1) {
    throw std::invalid_argument("layer-height controller: reanchor_after must be >= 1");
  }
  if (!std::isfinite(integral_gain) || integral_gain < 0.0) {
    throw std::invalid_argument("layer-height controller: integral gain k_i must be finite, >= 0");
  }
  if (!std::isfinite(integral_limit) || !(integral_limit > 0.0)) {
    throw std::invalid_argument("layer-height controller: integral_limit must be finite and > 0");
  }
}

void LayerHeightController::reset() {
  have_accepted_ = false;
  rejected_in_row_ = 0;
  integral_ = 0.0;
  event_ = {};
}

double LayerHeightController::normal_velocity(const ExternalInput& in) {
  event_ = {};
  if (!in.reading_valid || !std::isfinite(in.reading)) {
    event_ = "hold: invalid reading";
    return 0.0;
  }
  // A reading that stopped updating says nothing about the surface under the tool now;
  // integrating an old error would drive the tool along n without feedback.
  if (in.reading_stale && !(in.reading_age <= guard_.max_reading_age)) {
    event_ = "hold: stale reading";
    return 0.0;
  }
  if (!in.reading_stale && have_accepted_ &&
      std::abs(in.reading - last_accepted_) > guard_.outlier_gate) {
    // One jump is an outlier; several consecutive readings at the new level are the
    // surface (a step in the skin), which must not lock the controller out.
    if (++rejected_in_row_ < guard_.reanchor_after) {
      event_ = "hold: outlier reading rejected";
      return 0.0;
    }
  }
  if (!in.reading_stale) {
    rejected_in_row_ = 0;
    last_accepted_ = in.reading;
    have_accepted_ = true;
  }
  // Too far from the surface (h_m > h_d): move along n, toward it.
  const double e = in.reading - desired_height_;
  if (integral_gain_ > 0.0 && !in.reading_stale && in.dt > 0.0) {
    // Conditional integration (anti-windup): not while the output is saturated in the
    // error's direction; the term itself bounded by integral_limit.
    const double bound = integral_limit_ / integral_gain_;
    const double next = std::clamp(integral_ + e * in.dt, -bound, bound);
    const double v_next = gain_ * e + integral_gain_ * next;
    if (std::abs(v_next) <= max_speed_ || std::abs(next) < std::abs(integral_)) integral_ = next;
  }
  const double v = gain_ * e + integral_gain_ * integral_;
  return std::clamp(v, -max_speed_, max_speed_);
}

DampedLeastSquares::DampedLeastSquares(int rows, int n, double damping)
    : damping_(damping), JJt_(rows, rows), ldlt_(rows), y_(rows) {
  if (!(damping >= 0.0)) throw std::invalid_argument("damped least squares: damping must be >= 0");
  (void)n;
}

void DampedLeastSquares::solve(const Eigen::Ref<const Eigen::MatrixXd>& J,
                               const Eigen::Ref<const Eigen::VectorXd>& twist,
                               Eigen::Ref<Eigen::VectorXd> qd) {
  JJt_.noalias() = J * J.transpose();
  JJt_.diagonal().array() += damping_ * damping_;
  ldlt_.compute(JJt_);
  y_ = ldlt_.solve(twist);
  qd.noalias() = J.transpose() * y_;
}

}  // namespace ppfc::control
