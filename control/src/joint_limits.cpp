#include "ppfc/control/joint_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ppfc::control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPositionGuard = 1e-9;  // [rad]

// The largest command in [lo, hi] whose excess (overshoot of the limit, increasing in the
// command) is <= 0: +inf when hi is safe; lo with `reachable` false when even lo is not.
template <class Excess>
double largest_safe_command(double lo, double hi, const Excess& excess, bool& reachable) {
  if (excess(hi) <= 0.0) return kInf;
  if (excess(lo) > 0.0) {
    reachable = false;
    return lo;
  }
  // Bisect, keeping the safe end.
  for (int it = 0; it < 200 && hi - lo > 1e-15 * (1.0 + std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) <= 0.0 ? lo : hi) = mid;
  }
  return lo;
}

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
  // excess() is increasing in c.
  return largest_safe_command(v0 - A, v0 + A, excess, reachable);
}

// --- Jerk-limited braking (JerkBound) ------------------------------------------------
// In velocity increments per period d (|d| <= A, |d_{i+1} - d_i| <= B), the increment can
// only ramp by B per period. Two sums follow from it:
//   ramp_out(x) = sum_{i>=1} max(0, x - i B): the velocity still gained (x > 0) while an
//     increment x ramps down to 0 at the jerk limit; with m = ceil(x / B) - 1 terms,
//     ramp_out(x) = m x - B m (m + 1) / 2.
//   g(x) = x + ramp_out(x) is increasing and piecewise linear: on (m B, (m+1) B],
//     g = (m + 1) x - B m (m + 1) / 2, with g((m + 1) B) = B (m + 1)(m + 2) / 2.
// The velocity bound is viable for c_k when c_k + ramp_out(c_k - c_{k-1}) <= q'_max.
// The largest x >= 0 with g(x) <= w (w > 0): the piece t = m + 1 is the smallest with
// B t (t + 1) / 2 >= w, there x = (w + B m t / 2) / t.
double ramp_out_inverse(double w, double B) {
  if (!(w > 0.0)) return 0.0;
  double t = std::max(1.0, std::ceil(0.5 * (std::sqrt(1.0 + 8.0 * w / B) - 1.0)));
  while (t > 1.0 && 0.5 * B * (t - 1.0) * t >= w) t -= 1.0;  // rounding of the root
  while (0.5 * B * t * (t + 1.0) < w) t += 1.0;
  return (w + 0.5 * B * (t - 1.0) * t) / t;
}

// The stop toward the upper limit, one period: from velocity v and last increment d, the
// hardest braking increment the bounds allow, but no harder than lets the increment ramp
// back to 0 (by B a period) as the velocity reaches 0: v + d1 - ramp_out(-d1) >= 0, i.e.
// -d1 <= g^-1(v). From there the next one is d1 + B (g^-1(ramp_out(x)) = x - B), so the
// policy ends at rest with no acceleration, and it is a function of (v, d) alone: its stop
// from the state it reaches is the rest of its stop from here (the clamp's viability
// recursion: the policy's increment always stays inside the next period's bounds).
double stop_increment(double v, double d, double A, double B) {
  const double lo = std::max(d - B, -A);
  const double hi = std::max(lo, std::min(d + B, A));
  if (!(v > 0.0)) return lo;
  return std::clamp(-ramp_out_inverse(v, B), lo, hi);
}

// The farthest point of a period whose velocity ramps linearly from v to v1, from its start:
// the peak 0.5 dt v^2 / (v - v1) when it reverses (v > 0 > v1), else the larger end.
double period_peak(double v, double v1, double dt) {
  if (v > 0.0 && v1 < 0.0) return 0.5 * dt * v * v / (v - v1);
  return std::max(0.0, 0.5 * dt * (v + v1));
}

constexpr int kMaxStopPeriods = 100000;

// Largest command c with which a joint at q, moving at v0 with the last increment d_prev,
// can still stop at or below q_max: the period's ramp v0 -> c, then the jerk-limited stop
// from (c, c - v0); +inf when even the largest admissible c is safe. `reachable` is false
// when even the hardest admissible braking is not.
double upper_command_jerk(double q, double v0, double d_prev, double q_max, double A, double B,
                          double dt, double h, bool& reachable) {
  reachable = true;
  if (!std::isfinite(q_max)) return kInf;
  const double room = std::max(0.0, q_max - kPositionGuard - q);
  const auto excess = [&](double c) {
    const double reach =
        std::max(period_peak(v0, c, dt),
                 0.5 * dt * (v0 + c) + jerk_limited_stop_distance(c, c - v0, A, B, dt));
    // The interface's samples v_s are integrated in steps of h (q += h v_s): a sample's
    // position is the ramps' trapezoids plus h (v_s - q'_now) / 2 (the sum telescopes),
    // so at the stop's end (v = 0) h q'_now / 2 less. A reversal within this period peaks
    // at a sample with 0 < v_s <= min(q'_now, one sample's increment h (q'_now - c) / dt).
    const double reversal = v0 > 0.0 && c < 0.0 ? std::min(v0, h / dt * (v0 - c)) : 0.0;
    const double samples = 0.5 * h * (reversal - v0);
    // Rounding of a joint at rest at its guard must not read as a crossing: 1e-12 rad,
    // far inside the guard.
    return reach + samples - room - 1e-12;
  };
  // The admissible commands (|d_prev| <= A, so the interval is not empty).
  // More speed and more acceleration toward the limit only lengthen the stop.
  return largest_safe_command(v0 + std::max(d_prev - B, -A), v0 + std::min(d_prev + B, A), excess,
                              reachable);
}

// The command interval from the hard bounds (what the joint can do) and the soft ones
// (what it must do); the hard ones win where they disagree.
// A hard edge is the jerk bound (kJerk) or the acceleration bound; a soft one the position or
// the velocity limit, whichever is tighter (ties: the position limit).
struct Edge {
  double value;
  LimitKind kind;
};
Edge tighter_upper(Edge a, Edge b) {
  return b.value <= a.value ? b : a;
}
Edge tighter_lower(Edge a, Edge b) {
  return b.value >= a.value ? b : a;
}

CommandBounds combine(Edge hard_lo, Edge hard_hi, Edge soft_lo, Edge soft_hi, bool ok) {
  CommandBounds b;
  // Ties go to the soft edge: a joint at its position or velocity limit is held by it.
  const Edge lo = tighter_lower(hard_lo, soft_lo), hi = tighter_upper(hard_hi, soft_hi);
  b.lower = lo.value;
  b.upper = hi.value;
  b.lower_kind = lo.kind;
  b.upper_kind = hi.kind;
  b.viable = ok && b.lower <= b.upper;
  if (b.lower > b.upper) {
    // No command keeps every limit: the one nearest to the required interval. The joint
    // is then held by the soft limits it cannot keep.
    double c = soft_hi.value < hard_lo.value   ? hard_lo.value
               : soft_lo.value > hard_hi.value ? hard_hi.value
                                               : 0.5 * (soft_lo.value + soft_hi.value);
    c = std::clamp(c, hard_lo.value, hard_hi.value);
    b.lower = b.upper = c;
    b.lower_kind = soft_lo.kind;
    b.upper_kind = soft_hi.kind;
  }
  return b;
}

// safe_command_bounds with a finite jerk limit.
CommandBounds jerk_limited_bounds(double q, double qd_now, double q_min, double q_max,
                                  double qd_max, double qdd_max, double dt, const JerkBound& jb) {
  const double A = std::isfinite(qdd_max) ? qdd_max * dt : kInf;
  const double B = jb.jerk * jb.h * dt;
  const double d_prev = std::isfinite(jb.a_prev) ? std::clamp(jb.a_prev * dt, -A, A) : 0.0;
  bool up_ok = true, lo_ok = true;
  const double pos_up = upper_command_jerk(q, qd_now, d_prev, q_max, A, B, dt, jb.h, up_ok);
  const double pos_lo = -upper_command_jerk(-q, -qd_now, -d_prev, -q_min, A, B, dt, jb.h, lo_ok);
  // Velocity: c + ramp_out(c - q'_now) <= q'_max, i.e. c - q'_now <= g^-1(q'_max - q'_now)
  // while q'_now is below the limit (mirrored for the lower one).
  const double w_up = qd_max - qd_now, w_lo = qd_max + qd_now;
  const double vel_up = w_up > 0.0 ? qd_now + ramp_out_inverse(w_up, B) : qd_max;
  const double vel_lo = w_lo > 0.0 ? qd_now - ramp_out_inverse(w_lo, B) : -qd_max;
  const Edge hard_lo{qd_now + std::max(d_prev - B, -A),
                     d_prev - B > -A ? LimitKind::kJerk : LimitKind::kAcceleration};
  const Edge hard_hi{qd_now + std::min(d_prev + B, A),
                     d_prev + B < A ? LimitKind::kJerk : LimitKind::kAcceleration};
  return combine(hard_lo, hard_hi,
                 tighter_lower({vel_lo, LimitKind::kVelocity}, {pos_lo, LimitKind::kPosition}),
                 tighter_upper({vel_up, LimitKind::kVelocity}, {pos_up, LimitKind::kPosition}),
                 up_ok && lo_ok);
}

}  // namespace

const char* to_string(LimitKind kind) {
  switch (kind) {
    case LimitKind::kPosition:
      return "position";
    case LimitKind::kVelocity:
      return "velocity";
    case LimitKind::kAcceleration:
      return "acceleration";
    case LimitKind::kJerk:
      return "jerk";
  }
  return "?";
}

double jerk_limited_stop_distance(double v, double d, double A, double B, double dt) {
  double pos = 0.0, peak = 0.0;
  int i = 0;
  for (; i < kMaxStopPeriods && (v > 0.0 || d > 0.0); ++i) {
    const double d1 = stop_increment(v, d, A, B);
    peak = std::max(peak, pos + period_peak(v, v + d1, dt));
    pos += dt * (v + 0.5 * d1);
    v += d1;
    d = d1;
  }
  // A stop that does not end (B far below the speed) counts as none.
  return i < kMaxStopPeriods ? peak : kInf;
}

double braking_distance(double v, double a_max, double dt) {
  v = std::abs(v);
  if (!std::isfinite(a_max)) return 0.5 * dt * v;
  const double A = a_max * dt;
  const double m = std::floor(v / A);
  const double r = std::max(0.0, v - m * A);
  return dt * (0.5 * m * m * A + m * r + 0.5 * r);
}

CommandBounds safe_command_bounds(double q, double qd_now, double q_min, double q_max,
                                  double qd_max, double qdd_max, double dt, const JerkBound& jerk) {
  if (std::isfinite(jerk.jerk)) {
    return jerk_limited_bounds(q, qd_now, q_min, q_max, qd_max, qdd_max, dt, jerk);
  }
  bool up_ok = true, lo_ok = true;
  const double pos_up = upper_command(q, qd_now, q_max, qdd_max, dt, up_ok);
  // The lower limit is the upper one of the mirrored joint (q -> -q).
  const double pos_lo = -upper_command(-q, -qd_now, -q_min, qdd_max, dt, lo_ok);
  const double A = std::isfinite(qdd_max) ? qdd_max * dt : kInf;
  // Acceleration is what the joint can do at all; velocity and position are what it must.
  return combine({qd_now - A, LimitKind::kAcceleration}, {qd_now + A, LimitKind::kAcceleration},
                 tighter_lower({-qd_max, LimitKind::kVelocity}, {pos_lo, LimitKind::kPosition}),
                 tighter_upper({qd_max, LimitKind::kVelocity}, {pos_up, LimitKind::kPosition}),
                 up_ok && lo_ok);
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

void SafeIntervals::resize(Eigen::Index n) {
  lower.setZero(n);
  upper.setZero(n);
  lower_kind.assign(static_cast<std::size_t>(n), LimitKind::kAcceleration);
  upper_kind.assign(static_cast<std::size_t>(n), LimitKind::kAcceleration);
}

int safe_command_bounds(const kinematics::Chain& chain, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd_now, double dt, const Eigen::VectorXd& a_prev,
                        const Eigen::VectorXd& jerk_limits, double h, SafeIntervals& out) {
  int nonviable = 0;
  for (Eigen::Index a = 0; a < q.size(); ++a) {
    const CommandBounds b =
        safe_command_bounds(q[a], qd_now[a], chain.position_lower()[a], chain.position_upper()[a],
                            chain.velocity_limits()[a], chain.acceleration_limits()[a], dt,
                            JerkBound{a_prev[a], jerk_limits[a], h});
    const auto i = static_cast<std::size_t>(a);
    out.lower[a] = b.lower;
    out.upper[a] = b.upper;
    out.lower_kind[i] = b.lower_kind;
    out.upper_kind[i] = b.upper_kind;
    if (!b.viable) ++nonviable;
  }
  return nonviable;
}

LimitKind held_kind(const SafeIntervals& bounds, const Eigen::VectorXd& cmd, Eigen::Index a) {
  // A held joint sits at one edge (clamped into the interval): the nearer one.
  const auto i = static_cast<std::size_t>(a);
  const bool at_upper = std::abs(cmd[a] - bounds.upper[a]) <= std::abs(cmd[a] - bounds.lower[a]);
  return at_upper ? bounds.upper_kind[i] : bounds.lower_kind[i];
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
  r.held = held;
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
