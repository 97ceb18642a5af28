#include "ppfc/control/joint_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ppfc::control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPositionGuard = 1e-9;  // [rad]

// Largest command c with which a joint at q, moving at v0, can still stop at or below
// q_max (one period ramped or held, then braking); +inf when even c = v0 + A is safe.
// `reachable` is false when even the hardest braking c = v0 - A is not.
double upper_command(double q, double v0, double q_max, double a_max, double dt, bool& reachable) {
  reachable = true;
  if (!std::isfinite(q_max)) return kInf;
  // A joint already past its limit is held at it: it may stop or move back in. The
  // guard keeps the robot's own integration (other rounding) from reading a joint that
  // stops exactly at its limit as a violation.
  const double room = std::max(0.0, q_max - kPositionGuard - q);
  if (!std::isfinite(a_max)) {
    // Any command is possible, but within a period the velocity is held or ramped from
    // v0, and stopping from c takes one more ramp period (dt c / 2). For c >= 0:
    // held 1.5 dt c <= room, ramped dt (v0 / 2 + c) <= room. Below that, a reversing ramp
    // (v0 > 0 > c) peaks at 0.5 dt v0^2 / (v0 - c), which must stay inside too.
    const double forward = std::min(room / (1.5 * dt), room / dt - 0.5 * v0);
    if (forward >= 0.0 || v0 <= 0.0) return forward;
    if (!(room > 0.0)) {
      reachable = false;
      return -v0;
    }
    return v0 - 0.5 * dt * v0 * v0 / room;
  }
  const double A = a_max * dt;
  const auto excess = [&](double c) {
    // The farthest point of the period: held c, or the ramp v0 -> c, whose peak is
    // before the period's end when it reverses (v0 > 0 > c): 0.5 dt v0^2 / (v0 - c).
    const double ramp = v0 > 0.0 && c < 0.0 ? 0.5 * dt * v0 * v0 / (v0 - c) : 0.5 * dt * (v0 + c);
    const double travel = std::max(ramp, dt * c);
    return travel + braking_distance(std::max(c, 0.0), a_max, dt) - room;
  };
  double lo = v0 - A, hi = v0 + A;
  if (excess(hi) <= 0.0) return kInf;
  if (excess(lo) > 0.0) {
    reachable = false;
    return lo;
  }
  // excess() is increasing in c: bisect, keeping the safe end.
  for (int it = 0; it < 200 && hi - lo > 1e-15 * (1.0 + std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) <= 0.0 ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

double braking_distance(double v, double a_max, double dt) {
  v = std::abs(v);
  if (!std::isfinite(a_max)) return 0.5 * dt * v;
  const double A = a_max * dt;
  const double m = std::floor(v / A);
  const double r = std::max(0.0, v - m * A);
  return dt * (0.5 * m * m * A + m * r + 0.5 * r);
}

CommandBounds safe_command_bounds(double q, double qd_now, double q_min, double q_max,
                                  double qd_max, double qdd_max, double dt) {
  bool up_ok = true, lo_ok = true;
  const double pos_up = upper_command(q, qd_now, q_max, qdd_max, dt, up_ok);
  // The lower limit is the upper one of the mirrored joint (q -> -q).
  const double pos_lo = -upper_command(-q, -qd_now, -q_min, qdd_max, dt, lo_ok);
  const double A = std::isfinite(qdd_max) ? qdd_max * dt : kInf;
  // Acceleration is what the joint can do at all; velocity and position are what it must.
  const double hard_lo = qd_now - A, hard_hi = qd_now + A;
  const double soft_lo = std::max(-qd_max, pos_lo), soft_hi = std::min(qd_max, pos_up);
  CommandBounds b;
  b.lower = std::max(hard_lo, soft_lo);
  b.upper = std::min(hard_hi, soft_hi);
  b.viable = up_ok && lo_ok && b.lower <= b.upper;
  if (b.lower > b.upper) {
    // No command keeps every limit: the one nearest to the required interval.
    double c = soft_hi < hard_lo   ? hard_lo
               : soft_lo > hard_hi ? hard_hi
                                   : 0.5 * (soft_lo + soft_hi);
    c = std::clamp(c, hard_lo, hard_hi);
    b.lower = b.upper = c;
  }
  return b;
}

int safe_command_bounds(const kinematics::Chain& chain, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd_now, double dt, Eigen::VectorXd& lower,
                        Eigen::VectorXd& upper) {
  int nonviable = 0;
  for (Eigen::Index a = 0; a < q.size(); ++a) {
    const CommandBounds b =
        safe_command_bounds(q[a], qd_now[a], chain.position_lower()[a], chain.position_upper()[a],
                            chain.velocity_limits()[a], chain.acceleration_limits()[a], dt);
    lower[a] = b.lower;
    upper[a] = b.upper;
    if (!b.viable) ++nonviable;
  }
  return nonviable;
}

CorrectionResult limit_keeping_normal(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                      const Eigen::VectorXd& wanted, const Eigen::RowVectorXd& jn,
                                      Eigen::VectorXd& cmd) {
  CorrectionResult r;
  const Eigen::Index n = wanted.size();
  for (Eigen::Index a = 0; a < n; ++a) cmd[a] = std::isfinite(wanted[a]) ? wanted[a] : 0.0;
  const double target = jn.dot(cmd);
  // Held joints: a bit mask (chains have far fewer than 64 joints; beyond, plain clamp).
  std::uint64_t held = 0;
  const bool maskable = n <= 64;
  for (int round = 0; maskable && round <= n; ++round) {
    bool left = false;
    for (Eigen::Index a = 0; a < n; ++a) {
      if ((held >> a) & 1U) continue;
      if (cmd[a] > upper[a] || cmd[a] < lower[a]) {
        cmd[a] = std::clamp(cmd[a], lower[a], upper[a]);
        held |= std::uint64_t{1} << a;
        if (r.binding < 0) r.binding = static_cast<int>(a);
        left = true;
      }
    }
    if (!left) break;
    double jj = 0.0;
    for (Eigen::Index a = 0; a < n; ++a) {
      if (!((held >> a) & 1U)) jj += jn[a] * jn[a];
    }
    if (!(jj > 1e-12 * std::max(1.0, jn.squaredNorm()))) break;  // no free joint moves along n
    const double step = (target - jn.dot(cmd)) / jj;
    for (Eigen::Index a = 0; a < n; ++a) {
      if (!((held >> a) & 1U)) cmd[a] += jn[a] * step;
    }
  }
  for (Eigen::Index a = 0; a < n; ++a) {
    cmd[a] = std::clamp(cmd[a], lower[a], upper[a]);
    if (cmd[a] != wanted[a]) ++r.limited;
  }
  r.normal_error = jn.dot(cmd) - target;
  r.decoupled = std::abs(r.normal_error) <= 1e-9 * (1.0 + std::abs(target));
  return r;
}

int limit_to_joint_limits(const kinematics::Chain& chain, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& qd_now, double dt,
                          Eigen::Ref<Eigen::VectorXd> qd) {
  int limited = 0;
  for (Eigen::Index a = 0; a < qd.size(); ++a) {
    const CommandBounds b =
        safe_command_bounds(q[a], qd_now[a], chain.position_lower()[a], chain.position_upper()[a],
                            chain.velocity_limits()[a], chain.acceleration_limits()[a], dt);
    const double v = std::isfinite(qd[a]) ? qd[a] : 0.0;
    const double c = std::clamp(v, b.lower, b.upper);
    if (c != qd[a]) ++limited;
    qd[a] = c;
  }
  return limited;
}

}  // namespace ppfc::control
