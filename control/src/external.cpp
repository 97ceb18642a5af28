#include "ppfc/control/external.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ppfc::control {

LayerHeightController::LayerHeightController(double gain, double desired_height, double max_speed)
    : gain_(gain), desired_height_(desired_height), max_speed_(max_speed) {
  if (!std::isfinite(gain) || gain < 0.0) {
    throw std::invalid_argument("layer-height controller: gain k_h must be finite and >= 0");
  }
  if (!std::isfinite(desired_height) || desired_height < 0.0) {
    throw std::invalid_argument("layer-height controller: desired height must be finite, >= 0");
  }
  if (!(max_speed > 0.0)) {
    throw std::invalid_argument("layer-height controller: max_speed must be > 0");
  }
}

double LayerHeightController::normal_velocity(const ExternalInput& in) {
  if (!in.reading_valid || !std::isfinite(in.reading)) return 0.0;
  // Too far from the surface (h_m > h_d): move along n, toward it.
  const double v = gain_ * (in.reading - desired_height_);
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
