#pragma once
// 5-DoF inverse kinematics for start configurations (docs/scenario.md
// "simulation.start"): the tool point on a target point and the tool axis n along a
// target axis (the rotation about n is free). Damped least squares on the 5-row task
//   [J_p; B^T J_w] dq = [p_t - p; B^T (n x n_t)]      (B: two unit vectors _|_ n),
// with a null-space term pulling towards a nominal posture, steps limited in size, and
// q kept inside [q_min + margin, q_max - margin]. Generic over any Chain.
#include <Eigen/Core>

#include <string>

#include "ppfc/kinematics/chain.hpp"

namespace ppfc::sim {

struct IkOptions {
  int max_iterations = 500;
  double position_tolerance = 1e-10;  // [m]
  double axis_tolerance = 1e-10;      // [rad]
  double damping = 1e-3;              // lambda of the DLS far from the solution [m]
  double max_step = 0.2;              // [rad] largest joint step per iteration (inf-norm)
  double null_space_gain = 0.2;       // pull towards the nominal posture (per iteration)
  double limit_margin = 0.05;         // [rad] kept inside each position limit
  /// Nominal posture for the null space; empty = the seed.
  Eigen::VectorXd nominal;
};

struct IkResult {
  /// True iff the tolerances were met with q inside the limits minus the margin. When
  /// false, q is the last iterate and must NOT be used as a solution.
  bool success = false;
  Eigen::VectorXd q;
  double position_error = 0.0;  // [m] |p_t - p(q)|
  double axis_error = 0.0;      // [rad] angle between n(q) and n_t
  int iterations = 0;
  std::string message;  // what happened, in words
};

/// Solves from `seed` (size = chain.num_joints(), inside the limits or clamped into
/// them). `target_axis` need not be unit. Never throws for an unreachable target
/// (success = false and the message say so); throws std::invalid_argument for wrong
/// sizes or non-finite input.
[[nodiscard]] IkResult solve_ik(const kinematics::Chain& chain, const Eigen::Vector3d& target_point,
                                const Eigen::Vector3d& target_axis, const Eigen::VectorXd& seed,
                                const IkOptions& options = {});

}  // namespace ppfc::sim
