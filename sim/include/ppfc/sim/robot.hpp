#pragma once
// The simulated arm behind a joint-velocity interface (docs/method.md section 7;
// docs/scenario.md "simulation"): state (q, q'), commands q'_cmd held over a step and
// integrated in substeps of at most RobotOptions::dt (1 ms: the Panda's 1 kHz loop).
// The robot's own low-level controller is a first-order velocity tracker
//   tau q'' = sat(q'_cmd) - q'       (tau = 0: ideal tracking, q' = sat(q'_cmd)),
// integrated exactly over each substep. sat() clips to the chain's velocity limits and
// every clip is reported (StepReport, saturation counters): nothing is clipped
// silently. Nothing else is clipped either: every 1 ms sample of the robot's own state
// is checked against the position limits, the velocity limits, the acceleration limits
// (q'' as the finite difference of q' over the substep) and the jerk limits (the
// difference of consecutive q''), each kind counted separately (the real robot would
// stop with a reflex error), and the smallest margin to the position limits is kept.
#include <Eigen/Core>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/sim/plant.hpp"

namespace ppfc::sim {

struct RobotOptions {
  double dt = 1e-3;            // [s] maximum integration substep
  double time_constant = 0.0;  // [s] velocity tracking time constant (0: ideal)
  bool saturate = true;        // clip commands to the velocity limits (always reported)
  // [rad/s^3] per joint, for the jerk counters; empty: the chain's (the URDF's extension
  // limits, kinematics::Chain::jerk_limits; +infinity: not checked).
  Eigen::VectorXd jerk_limits;
  /// Throws std::invalid_argument naming the first bad value.
  void validate() const;
};

// The kinematic plant (sim/plant.hpp).
class RobotSimulator final : public Plant {
 public:
  /// Throws std::invalid_argument for a q0 / qd0 of the wrong size or non-finite.
  RobotSimulator(const kinematics::Chain& chain, const Eigen::VectorXd& q0,
                 const RobotOptions& options = {});
  RobotSimulator(const kinematics::Chain& chain, const Eigen::VectorXd& q0,
                 const Eigen::VectorXd& qd0, const RobotOptions& options);

  /// Holds q'_cmd for dt_step seconds (substeps of at most options().dt). Non-finite
  /// commands throw std::invalid_argument; dt_step must be > 0.
  StepReport step(const Eigen::VectorXd& qd_cmd, double dt_step) override;
  /// One step of options().dt.
  StepReport step(const Eigen::VectorXd& qd_cmd) { return step(qd_cmd, options_.dt); }

  [[nodiscard]] const Eigen::VectorXd& q() const override { return q_; }
  [[nodiscard]] const Eigen::VectorXd& qd() const override { return qd_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] int num_joints() const { return static_cast<int>(q_.size()); }
  [[nodiscard]] const RobotOptions& options() const { return options_; }
  [[nodiscard]] const JointLimitMonitor& limits() const override { return monitor_; }
  [[nodiscard]] const Eigen::VectorXd& position_lower() const { return monitor_.position_lower(); }
  [[nodiscard]] const Eigen::VectorXd& position_upper() const { return monitor_.position_upper(); }
  [[nodiscard]] const Eigen::VectorXd& velocity_limits() const {
    return monitor_.velocity_limits();
  }

  // The limit counters (JointLimitMonitor).
  [[nodiscard]] long violations() const { return monitor_.violations(); }
  [[nodiscard]] long velocity_violations() const { return monitor_.velocity_violations(); }
  [[nodiscard]] long acceleration_violations() const { return monitor_.acceleration_violations(); }
  [[nodiscard]] long jerk_violations() const { return monitor_.jerk_violations(); }
  [[nodiscard]] double max_velocity_ratio() const { return monitor_.max_velocity_ratio(); }
  [[nodiscard]] double max_jerk_ratio() const { return monitor_.max_jerk_ratio(); }
  [[nodiscard]] const Eigen::VectorXi& joint_violations() const {
    return monitor_.joint_violations();
  }
  [[nodiscard]] double min_limit_margin() const { return monitor_.min_limit_margin(); }
  [[nodiscard]] double max_acceleration_ratio() const { return monitor_.max_acceleration_ratio(); }
  /// Number of steps whose command was beyond a velocity limit, and the worst ratio.
  [[nodiscard]] long saturated_steps() const override { return saturated_steps_; }
  [[nodiscard]] double max_command_ratio() const { return max_ratio_; }

  /// Resets the state and all counters.
  void reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0);

 private:
  RobotOptions options_;
  JointLimitMonitor monitor_;
  Eigen::VectorXd q_, qd_, cmd_;
  double time_ = 0.0;
  long saturated_steps_ = 0;
  double max_ratio_ = 0.0;
};

}  // namespace ppfc::sim
