#include "ppfc/control/force.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ppfc::control {

ContactForceController::ContactForceController(double gain, double desired_force, double max_speed)
    : gain_(gain), desired_force_(desired_force), max_speed_(max_speed) {
  if (!std::isfinite(gain) || gain < 0.0) {
    throw std::invalid_argument("contact-force controller: gain k_f must be finite and >= 0");
  }
  if (!std::isfinite(desired_force) || desired_force < 0.0) {
    throw std::invalid_argument("contact-force controller: desired force must be finite, >= 0");
  }
  if (!(max_speed > 0.0)) {
    throw std::invalid_argument("contact-force controller: max_speed must be > 0");
  }
}

double ContactForceController::normal_velocity(const ExternalInput& in) {
  if (!in.reading_valid || !std::isfinite(in.reading)) return 0.0;
  // Too little force (F_m < F_d): move along n, into the surface.
  const double v = gain_ * (desired_force_ - in.reading);
  return std::clamp(v, -max_speed_, max_speed_);
}

}  // namespace ppfc::control
