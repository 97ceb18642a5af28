#pragma once
// The safety clamp of a joint-velocity command (the last step of every control period,
// method.md section 6). The robot ramps its velocity linearly from the measured q'_now
// to the command over the period dt (constant acceleration: the OCP's eq. 1), so a
// command q'_cmd is safe for the next period when
//   - |q'_cmd| <= q'_max                                   (velocity),
//   - |q'_cmd - q'_now| <= q''_max dt                      (acceleration),
//   - from the state reached at the end of the period the joint can still stop inside
//     [q_min, q_max] with its acceleration bound: q + dt (q'_now + q'_cmd) / 2 (and, for
//     a command held from the start of the period, q + dt q'_cmd) plus the discrete
//     braking distance D(q'_cmd) stays inside the range (position, viability).
// A state from which the joint can stop is kept viable: braking at q''_max always
// satisfies the bound, so the clamp never removes the braking a moving joint needs.
// When the state is not viable (already past a limit, or too fast to stop in time),
// the acceleration bound wins: the command brakes as hard as the joint can.
#include <Eigen/Core>

#include "ppfc/kinematics/chain.hpp"

namespace ppfc::control {

// Distance [rad] a joint moving at speed |v| covers until rest when each period of
// length dt ramps its velocity down by at most a_max dt (the last period by less):
// with A = a_max dt, v = m A + r (0 <= r < A): D = dt (m^2 A / 2 + m r + r / 2), which
// exceeds the continuous v^2 / (2 a_max) by r (A - r) dt / (2 A) <= a_max dt^2 / 8.
// Zero for an infinite a_max.
double braking_distance(double v, double a_max, double dt);

// The interval of safe commands for one joint (see the file comment).
struct CommandBounds {
  double lower = 0.0, upper = 0.0;
  bool viable = true;  // false: no command keeps every limit; the interval is one point
};
CommandBounds safe_command_bounds(double q, double qd_now, double q_min, double q_max,
                                  double qd_max, double qdd_max, double dt);

// Clamps every joint of qd_cmd into its safe_command_bounds (non-finite entries count
// as 0 first). Returns the number of joints changed.
int limit_to_joint_limits(const kinematics::Chain& chain, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& qd_now, double dt,
                          Eigen::Ref<Eigen::VectorXd> qd_cmd);

// The safe interval of every joint (lower, upper: size n, preallocated). Returns the
// number of joints whose state is not viable (CommandBounds::viable false).
int safe_command_bounds(const kinematics::Chain& chain, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd_now, double dt, Eigen::VectorXd& lower,
                        Eigen::VectorXd& upper);

// Blocks (c) and (d) add a correction to the OCP's command (the normal-velocity removal
// and the external controller's normal velocity). A correction cut joint by joint would
// change its direction and so put tool velocity along n back (or take it away from the
// external controller); instead the whole correction is scaled by the largest
// s in [0, 1] that keeps every joint inside its safe interval, after the base command
// itself was clamped into it. cmd = clamp(base) + s correction.
struct CorrectionResult {
  double scale = 1.0;  // s: 1 = the decoupling is kept in full
  int limited = 0;     // joints whose command differs from base + correction
  int binding = -1;    // the joint that set s < 1 (-1: none)
};
CorrectionResult limit_correction(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                  const Eigen::VectorXd& base, const Eigen::VectorXd& correction,
                                  Eigen::VectorXd& cmd);

}  // namespace ppfc::control
