#pragma once
// The external controller of the decoupled DoF (method.md section 6, block d): it owns
// the translation along the tool axis n and nothing else. A process brings its own
// (layer height for printing, contact-tip distance for welding, contact force for
// polishing); the PPFC never needs to know which.
#include <Eigen/Dense>

#include <limits>
#include <memory>
#include <string>
#include <string_view>

namespace ppfc::control {

// What an external controller may read each period.
struct ExternalInput {
  double time = 0.0;
  double dt = 0.0;  // control period
  bool reading_valid = false;
  bool reading_stale = false;
  double reading = 0.0;      // the process sensor: layer height [m], force [N], ...
  double reading_age = 0.0;  // [s] time since the reading was sampled (0: fresh)
};

class ExternalController {
 public:
  virtual ~ExternalController() = default;
  virtual std::string name() const = 0;
  // Desired tool translational velocity along n [m/s] (positive: along n, i.e. toward
  // the surface). Must return a finite value; 0 means "hold".
  virtual double normal_velocity(const ExternalInput& in) = 0;
  // Why the last normal_velocity() did not act on the reading as it came (empty: it
  // did), e.g. "hold: stale reading". Logged by the closed loop.
  virtual std::string_view event() const { return {}; }
  virtual void reset() {}
};

// How the layer-height controller guards itself against a misbehaving sensor
// (docs/simulation.md "Faults"): readings older than max_reading_age hold the decoupled
// DoF, and a reading that jumps by more than outlier_gate from the last accepted one is
// rejected (hold); the `reanchor_after`-th consecutive reading beyond the gate is taken
// as the surface's new level (a real step must not lock the controller out).
struct ReadingGuard {
  double max_reading_age = 0.1;  // [s]; infinity: stale readings are always used
  double outlier_gate = 0.001;   // [m]; infinity: no gate
  int reanchor_after = 3;        // the n-th consecutive reading beyond the gate is accepted
};

// Eq. 22: p'_dec = k_h (h_m - h_d) n, saturated at max_speed. An invalid reading holds
// (0); a stale one is used as is (the sensor's last value) while it is younger than
// guard.max_reading_age, then holds; outliers are gated (ReadingGuard).
class LayerHeightController final : public ExternalController {
 public:
  // integral_gain k_i [1/s^2] adds k_i * integral of (h_m - h_d) dt to eq. 22 (a ppfc
  // option, 0 = the letter's proportional law): a P law on this integrating DoF lags a
  // surface that rises or falls along the path at a rate r by r / k_h; the integral
  // removes that lag. The integral's contribution is bounded by integral_limit [m/s]
  // and it integrates only fresh, accepted readings while the output is not saturated.
  LayerHeightController(double gain, double desired_height,
                        double max_speed = std::numeric_limits<double>::infinity(),
                        ReadingGuard guard = {}, double integral_gain = 0.0,
                        double integral_limit = 0.002);
  std::string name() const override { return "layer_height"; }
  double normal_velocity(const ExternalInput& in) override;
  std::string_view event() const override { return event_; }
  void reset() override;
  double gain() const { return gain_; }
  double desired_height() const { return desired_height_; }
  double integral_gain() const { return integral_gain_; }
  const ReadingGuard& guard() const { return guard_; }

 private:
  double gain_, desired_height_, max_speed_;
  ReadingGuard guard_;
  double integral_gain_, integral_limit_;
  double integral_ = 0.0;  // [m s] of (h_m - h_d)
  bool have_accepted_ = false;
  double last_accepted_ = 0.0;
  int rejected_in_row_ = 0;
  std::string_view event_;
};

// No external control: the decoupled DoF is left alone (used to show what it corrects).
class NoExternalController final : public ExternalController {
 public:
  std::string name() const override { return "none"; }
  double normal_velocity(const ExternalInput&) override { return 0.0; }
};

// Joint velocities realising a tool twist [v; w] by damped least squares,
//   q' = J^T (J J^T + damping^2 I)^-1 [v; w],
// with preallocated workspace (allocation-free after construction).
class DampedLeastSquares {
 public:
  DampedLeastSquares(int rows, int n, double damping);
  // J: rows x n (linear rows first when rows == 6).
  void solve(const Eigen::Ref<const Eigen::MatrixXd>& J,
             const Eigen::Ref<const Eigen::VectorXd>& twist, Eigen::Ref<Eigen::VectorXd> qd);
  double damping() const { return damping_; }

 private:
  double damping_;
  Eigen::MatrixXd JJt_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  Eigen::VectorXd y_;
};

}  // namespace ppfc::control
