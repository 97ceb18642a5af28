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
//
// Jerk (JerkBound): the robot interface interpolates the commands linearly in steps of
// h (the Panda's 1 kHz loop), so the acceleration a_k = (c_k - c_{k-1}) / dt is constant
// within a period and jumps at its start within one step: the jerk is (a_k - a_{k-1}) / h.
// With d = c_k - c_{k-1} the period's velocity increment, A = q''_max dt and
// B = J h dt, a command keeps |d| <= A and |d - d_prev| <= B. Braking then takes a ramp
// of the increment, so the viability above counts the jerk-limited stop (see
// joint_limits.cpp: the velocity still gained while d ramps down, and the stop policy).
#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

#include "ppfc/kinematics/chain.hpp"

namespace ppfc::control {

// Distance [rad] a joint moving at speed |v| covers until rest when each period of
// length dt ramps its velocity down by at most a_max dt (the last period by less):
// with A = a_max dt, v = m A + r (0 <= r < A): D = dt (m^2 A / 2 + m r + r / 2), which
// exceeds the continuous v^2 / (2 a_max) by r (A - r) dt / (2 A) <= a_max dt^2 / 8.
// For an infinite a_max the one ramp period to rest: dt |v| / 2 (the limit of the above).
double braking_distance(double v, double a_max, double dt);

// Which limit sets an edge of a joint's interval. The jerk bound only delays a change of
// the acceleration by a few interface steps; the others can stop the joint (and, with
// it, the tool's progress): the stall detector counts only those (PpfcController).
enum class LimitKind : std::uint8_t { kPosition, kVelocity, kAcceleration, kJerk };
const char* to_string(LimitKind kind);

// The interval of safe commands for one joint (see the file comment).
struct CommandBounds {
  double lower = 0.0, upper = 0.0;
  bool viable = true;  // false: no command keeps every limit; the interval is one point
  LimitKind lower_kind = LimitKind::kAcceleration, upper_kind = LimitKind::kAcceleration;
};
// The robot interface's interpolation for one joint: the acceleration of the previous
// period's ramp a_prev [rad/s^2], the jerk limit J [rad/s^3] (+inf: none) and the
// interface's step h [s].
struct JerkBound {
  double a_prev = 0.0;
  double jerk = std::numeric_limits<double>::infinity();
  double h = 1e-3;
};
CommandBounds safe_command_bounds(double q, double qd_now, double q_min, double q_max,
                                  double qd_max, double qdd_max, double dt,
                                  const JerkBound& jerk = {});

// The distance [rad] a joint moving at v > 0 whose last velocity increment per period was
// d covers until its farthest point under the jerk-limited stop (joint_limits.cpp), with
// A = q''_max dt and B = J h dt (finite). 0 when it is not moving toward the limit.
double jerk_limited_stop_distance(double v, double d, double A, double B, double dt);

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
// The safe intervals of a chain and the limit that sets each edge (sized by resize(n)).
struct SafeIntervals {
  Eigen::VectorXd lower, upper;
  std::vector<LimitKind> lower_kind, upper_kind;
  void resize(Eigen::Index n);
};
// The same with the jerk limits (size n, +inf: none) of an interface of step h, from the
// previous period's accelerations a_prev.
int safe_command_bounds(const kinematics::Chain& chain, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd_now, double dt, const Eigen::VectorXd& a_prev,
                        const Eigen::VectorXd& jerk_limits, double h, SafeIntervals& out);

// Blocks (c) and (d) make the command's tool velocity along n, j_n q'_cmd (j_n = n^T J_p),
// the external controller's (the decoupling). Clamping joint by joint would put the
// OCP's normal velocity back, and scaling the corrections down would too (the tool
// dives into the surface while a joint sits at its limit). Instead the joints that
// leave their safe interval are held at its edge and the others take over their share
// of the normal velocity: q'_F += j_F^T (target - j_n q') / (j_F j_F^T) over the free
// joints F, repeated until none leaves (at most n rounds). The decoupling is kept
// whenever some free joint can still move the tool along n; otherwise every joint is
// clamped and the result says so.
struct CorrectionResult {
  int limited = 0;          // joints whose command differs from the wanted one
  int binding = -1;         // the first joint held at an edge of its interval (-1: none)
  std::uint64_t held = 0;   // bit a: joint a held at an edge (chains of <= 64 joints)
  bool decoupled = true;    // j_n q'_cmd equals j_n q'_wanted
  double normal_error = 0;  // j_n (q'_cmd - q'_wanted) [m/s]
};
CorrectionResult limit_keeping_normal(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                      const Eigen::VectorXd& wanted, const Eigen::RowVectorXd& jn,
                                      Eigen::VectorXd& cmd);

// The limit that sets the edge joint a of cmd (limit_keeping_normal's result) is held at
// (the nearer edge).
LimitKind held_kind(const SafeIntervals& bounds, const Eigen::VectorXd& cmd, Eigen::Index a);

}  // namespace ppfc::control
