#pragma once
// The force-based external controller of the decoupled DoF (docs/variants.md,
// polishing): an admittance law on the contact force along the tool axis n,
//   v_n = k_f (F_d - F_m),   saturated at max_speed,
// positive along n (toward the surface): too little force pushes in, too much backs
// off. ExternalInput::reading is the measured force F_m [N]. An invalid reading holds
// (0); a stale one is used as is.
#include <limits>
#include <string>

#include "ppfc/control/external.hpp"

namespace ppfc::control {

class ContactForceController final : public ExternalController {
 public:
  // gain k_f [m/(N s)], desired force F_d [N] (>= 0), max_speed [m/s] (> 0).
  ContactForceController(double gain, double desired_force,
                         double max_speed = std::numeric_limits<double>::infinity());
  std::string name() const override { return "contact_force"; }
  double normal_velocity(const ExternalInput& in) override;
  double gain() const { return gain_; }
  double desired_force() const { return desired_force_; }

 private:
  double gain_, desired_force_, max_speed_;
};

}  // namespace ppfc::control
