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

struct StepReport {
  bool command_saturated = false;  // some |q'_cmd,j| exceeded its velocity limit
  int saturated_joints = 0;        // how many
  double max_command_ratio = 0.0;  // max_j |q'_cmd,j| / q'_max,j
  bool limit_violated = false;     // q left [q_min, q_max] during this step
  int substeps = 0;
  double min_limit_margin = 0.0;  // smallest margin to the position limits in this step
  // Some joint was at a limit in this step: within kActiveMargin of a position limit,
  // or at kActiveRatio or more of its velocity or acceleration limit.
  bool limit_active = false;
};

// When a limit counts as active (StepReport::limit_active, the summary's
// limit_active_periods): 5 mrad (0.29 deg) from a position limit, 98 % of a rate limit.
inline constexpr double kActiveMargin = 5e-3;
inline constexpr double kActiveRatio = 0.98;

class RobotSimulator {
 public:
  /// Throws std::invalid_argument for a q0 / qd0 of the wrong size or non-finite.
  RobotSimulator(const kinematics::Chain& chain, const Eigen::VectorXd& q0,
                 const RobotOptions& options = {});
  RobotSimulator(const kinematics::Chain& chain, const Eigen::VectorXd& q0,
                 const Eigen::VectorXd& qd0, const RobotOptions& options);

  /// Holds q'_cmd for dt_step seconds (substeps of at most options().dt). Non-finite
  /// commands throw std::invalid_argument; dt_step must be > 0.
  StepReport step(const Eigen::VectorXd& qd_cmd, double dt_step);
  /// One step of options().dt.
  StepReport step(const Eigen::VectorXd& qd_cmd) { return step(qd_cmd, options_.dt); }

  [[nodiscard]] const Eigen::VectorXd& q() const { return q_; }
  [[nodiscard]] const Eigen::VectorXd& qd() const { return qd_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] int num_joints() const { return static_cast<int>(q_.size()); }
  [[nodiscard]] const RobotOptions& options() const { return options_; }
  [[nodiscard]] const Eigen::VectorXd& position_lower() const { return q_min_; }
  [[nodiscard]] const Eigen::VectorXd& position_upper() const { return q_max_; }
  [[nodiscard]] const Eigen::VectorXd& velocity_limits() const { return qd_max_; }

  /// Number of (substep, joint) samples with q_j outside [q_min,j, q_max,j].
  [[nodiscard]] long violations() const { return violations_; }
  /// Number of (substep, joint) samples beyond the velocity / acceleration / jerk limit
  /// (relative tolerance 1e-9 for rounding), measured from the robot's state.
  [[nodiscard]] long velocity_violations() const { return velocity_violations_; }
  [[nodiscard]] long acceleration_violations() const { return acceleration_violations_; }
  [[nodiscard]] long jerk_violations() const { return jerk_violations_; }
  /// Largest |q'_j| / q'_max,j and |q'''_j| / q'''_max,j seen.
  [[nodiscard]] double max_velocity_ratio() const { return max_vel_ratio_; }
  [[nodiscard]] double max_jerk_ratio() const { return max_jerk_ratio_; }
  /// Per joint.
  [[nodiscard]] const Eigen::VectorXi& joint_violations() const { return joint_violations_; }
  /// Smallest min_j min(q_j - q_min,j, q_max,j - q_j) seen so far [rad] (negative once
  /// a limit was crossed), including the initial state.
  [[nodiscard]] double min_limit_margin() const { return min_margin_; }
  /// Number of steps whose command was beyond a velocity limit, and the worst ratio.
  [[nodiscard]] long saturated_steps() const { return saturated_steps_; }
  [[nodiscard]] double max_command_ratio() const { return max_ratio_; }
  /// Largest |q''_j| / q''_max,j seen (0 if the chain has no finite acceleration
  /// limits).
  [[nodiscard]] double max_acceleration_ratio() const { return max_acc_ratio_; }

  /// Resets the state and all counters.
  void reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0);

 private:
  double margin(const Eigen::VectorXd& q) const;
  // Counts the rate violations of the last substep; true if a rate limit was active.
  bool check_derivatives(const Eigen::VectorXd& qd_old, double h);

  RobotOptions options_;
  Eigen::VectorXd q_min_, q_max_, qd_max_, qdd_max_;
  Eigen::VectorXd q_, qd_, cmd_;
  double time_ = 0.0;
  long violations_ = 0;
  Eigen::VectorXi joint_violations_;
  double min_margin_ = 0.0;
  long saturated_steps_ = 0;
  double max_ratio_ = 0.0;
  double max_acc_ratio_ = 0.0;
  Eigen::VectorXd qdj_max_, qd_old_, acc_;  // jerk limits; the last sample's q' and q''
  bool have_acc_ = false;                   // acc_ holds a sample (jerk needs two)
  long velocity_violations_ = 0, acceleration_violations_ = 0, jerk_violations_ = 0;
  double max_vel_ratio_ = 0.0, max_jerk_ratio_ = 0.0;
};

}  // namespace ppfc::sim
