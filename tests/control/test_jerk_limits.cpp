// The jerk-aware safety clamp (joint_limits.hpp, JerkBound) from moving states at a
// limit, both signs, against an independent brute force of the robot interface's 1 kHz
// samples: each period the command is the clamp's edge toward the limit (the worst a
// plan can ask), the interface ramps the velocity linearly from the previous command in
// steps of h, and every sample's position, velocity, acceleration (difference of
// velocities over h) and jerk (difference of accelerations over h) is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ppfc/control/joint_limits.hpp"

namespace {

using namespace ppfc;

// Panda joint 4 (q''_max 12.5, jerk 6250) and joint 1's jerk for a second case.
constexpr double kMin = -3.0718, kMax = -0.0698, kVmax = 2.175, kAmax = 12.5, kDt = 0.01;
constexpr double kH = 1e-3;
constexpr double kTol = 1e-9;  // the plant's relative rounding tolerance

struct Worst {
  double q_lo = 1e300, q_hi = -1e300, v = 0.0, a = 0.0, jerk = 0.0;
};

// Drives the joint from (q, v0) with the previous period's acceleration a0 for `periods`
// periods, each command the clamp's bound on the side `sign` (toward the upper limit for
// +1), and records the extremes of the 1 kHz samples.
Worst drive(double q, double v0, double a0, int sign, double jerk, int periods) {
  Worst w;
  const int sub = static_cast<int>(std::lround(kDt / kH));
  double c_prev = v0, a_prev = a0, v_old = v0, acc_old = a0;
  for (int k = 0; k < periods; ++k) {
    const control::CommandBounds b = control::safe_command_bounds(
        q, c_prev, kMin, kMax, kVmax, kAmax, kDt, control::JerkBound{a_prev, jerk, kH});
    const double c = sign > 0 ? b.upper : b.lower;
    for (int s = 1; s <= sub; ++s) {
      const double v = c_prev + (static_cast<double>(s) / sub) * (c - c_prev);
      q += kH * v;  // the plant's integration of the held sample
      const double acc = (v - v_old) / kH;
      w.q_lo = std::min(w.q_lo, q);
      w.q_hi = std::max(w.q_hi, q);
      w.v = std::max(w.v, std::abs(v));
      w.a = std::max(w.a, std::abs(acc));
      w.jerk = std::max(w.jerk, std::abs(acc - acc_old) / kH);
      v_old = v;
      acc_old = acc;
    }
    a_prev = (c - c_prev) / kDt;
    c_prev = c;
  }
  return w;
}

// The largest start distance to the limit from which the clamp still says "viable" for
// (v0, a0) toward the limit `sign`: bisection on the distance.
double viability_edge(double v0, double a0, int sign, double jerk) {
  double lo = 0.0, hi = 3.0;  // [rad] of room
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double q = sign > 0 ? kMax - mid : kMin + mid;
    const bool ok = control::safe_command_bounds(q, v0, kMin, kMax, kVmax, kAmax, kDt,
                                                 control::JerkBound{a0, jerk, kH})
                        .viable;
    (ok ? hi : lo) = mid;
  }
  return hi;
}

void expect_inside(const Worst& w, double jerk, const char* what) {
  EXPECT_GE(w.q_lo, kMin) << what;
  EXPECT_LE(w.q_hi, kMax) << what;
  EXPECT_LE(w.v, kVmax * (1 + kTol)) << what;
  EXPECT_LE(w.a, kAmax * (1 + kTol)) << what;
  EXPECT_LE(w.jerk, jerk * (1 + kTol)) << what;
}

// Worst-case braking: full speed (and slower) toward the limit, with the previous
// acceleration toward the limit too (the jerk bound lets it reverse only by J h per
// period), placed just inside the clamp's viability edge. Every sample keeps every limit,
// and the stop ends close to the limit (the bound is not much more conservative than the
// interface requires).
TEST(JerkLimitedClamp, WorstCaseBrakingFromMovingStatesKeepsEverySample) {
  for (double jerk : {6250.0, 2000.0}) {
    for (int sign : {+1, -1}) {
      for (double speed : {kVmax, 1.5, 0.4, 0.02}) {
        for (double acc : {kAmax, 0.5 * kAmax, 0.0, -kAmax}) {
          // Full speed with an acceleration toward the limit is past the velocity limit
          // already (the acceleration cannot vanish at once): not a state to start from.
          if (speed == kVmax && acc > 0.0) continue;
          const double v0 = sign * speed, a0 = sign * acc;
          const double edge = viability_edge(v0, a0, sign, jerk);
          const double q = sign > 0 ? kMax - edge : kMin + edge;
          const Worst w = drive(q, v0, a0, sign, jerk, 300);
          char what[160];
          std::snprintf(what, sizeof what, "jerk %g sign %d v0 %g a0 %g edge %g", jerk, sign, v0,
                        a0, edge);
          expect_inside(w, jerk, what);
          // Pressing toward the limit ends at it (within the guard and one period's rounding).
          const double gap = sign > 0 ? kMax - w.q_hi : w.q_lo - kMin;
          EXPECT_LT(gap, 1e-3) << what;
        }
      }
    }
  }
}

// From far away the joint accelerates toward the limit as fast as the clamp allows (the
// velocity bound counts the jerk-limited ramp-down of the acceleration), reaches full
// speed and brakes at the last moment: the same checks, both signs.
TEST(JerkLimitedClamp, FullSpeedApproachFromRestStopsInsideEveryLimit) {
  for (int sign : {+1, -1}) {
    const double q0 = 0.5 * (kMin + kMax);
    const Worst w = drive(q0, 0.0, 0.0, sign, 6250.0, 400);
    expect_inside(w, 6250.0, sign > 0 ? "toward q_max" : "toward q_min");
    EXPECT_GT(w.v, 0.99 * kVmax);  // it reached full speed
    EXPECT_GT(w.a, 0.99 * kAmax);  // and full acceleration
    EXPECT_GT(w.jerk, 0.99 * 6250.0);
  }
}

// The jerk bound binds: from a state far from every limit the interval is the previous
// acceleration's command +- J h dt (here narrower than the acceleration bound), while
// without a jerk limit it is +- q''_max dt.
TEST(JerkLimitedClamp, TheJerkBoundBindsAroundThePreviousAcceleration) {
  const double q = 0.5 * (kMin + kMax), v0 = 0.3;
  for (double a0 : {-4.0, 0.0, 4.0}) {
    const control::CommandBounds b = control::safe_command_bounds(
        q, v0, kMin, kMax, kVmax, kAmax, kDt, control::JerkBound{a0, 6250.0, kH});
    const double B = 6250.0 * kH * kDt;  // 0.0625 rad/s per period
    EXPECT_TRUE(b.viable);
    EXPECT_NEAR(b.lower, v0 + a0 * kDt - B, 1e-12) << a0;
    EXPECT_NEAR(b.upper, v0 + a0 * kDt + B, 1e-12) << a0;
  }
  // At the acceleration limit the jerk band is cut by it on that side.
  const control::CommandBounds full = control::safe_command_bounds(
      q, v0, kMin, kMax, kVmax, kAmax, kDt, control::JerkBound{kAmax, 6250.0, kH});
  EXPECT_NEAR(full.upper, v0 + kAmax * kDt, 1e-12);
  EXPECT_NEAR(full.lower, v0 + kAmax * kDt - 6250.0 * kH * kDt, 1e-12);
  const control::CommandBounds none =
      control::safe_command_bounds(q, v0, kMin, kMax, kVmax, kAmax, kDt);
  EXPECT_NEAR(none.upper - none.lower, 2 * kAmax * kDt, 1e-12);
}

// Which limit sets each edge, the stall detector's input (a joint cut only by the jerk
// bound is late, not held): from moving states at both limits, with and without jerk.
TEST(JerkLimitedClamp, EachEdgeNamesTheLimitThatSetsIt) {
  using control::LimitKind;
  const double q = 0.5 * (kMin + kMax);
  for (int sign : {+1, -1}) {
    // Far from the limits, accelerating toward +-sign: the jerk band on both sides.
    const auto free = control::safe_command_bounds(q, sign * 0.3, kMin, kMax, kVmax, kAmax, kDt,
                                                   control::JerkBound{sign * 4.0, 6250.0, kH});
    EXPECT_EQ(free.lower_kind, LimitKind::kJerk) << sign;
    EXPECT_EQ(free.upper_kind, LimitKind::kJerk) << sign;
    // At full acceleration toward +-sign: that side is the acceleration limit.
    const auto full = control::safe_command_bounds(q, sign * 0.3, kMin, kMax, kVmax, kAmax, kDt,
                                                   control::JerkBound{sign * kAmax, 6250.0, kH});
    EXPECT_EQ(sign > 0 ? full.upper_kind : full.lower_kind, LimitKind::kAcceleration) << sign;
    EXPECT_EQ(sign > 0 ? full.lower_kind : full.upper_kind, LimitKind::kJerk) << sign;
    // At full speed toward +-sign without acceleration: the velocity limit (cmd = q').
    const auto fast = control::safe_command_bounds(q, sign * kVmax, kMin, kMax, kVmax, kAmax, kDt,
                                                   control::JerkBound{0.0, 6250.0, kH});
    EXPECT_EQ(sign > 0 ? fast.upper_kind : fast.lower_kind, LimitKind::kVelocity) << sign;
    EXPECT_NEAR(sign > 0 ? fast.upper : fast.lower, sign * kVmax, 1e-12) << sign;
    // Moving toward the limit at its viability edge: the position limit, jerk or not.
    for (double jerk : {6250.0, HUGE_VAL}) {
      const double v0 = sign * 1.0;
      const double edge = viability_edge(v0, 0.0, sign, jerk);
      const double qe = sign > 0 ? kMax - 1.001 * edge : kMin + 1.001 * edge;
      const auto near = control::safe_command_bounds(qe, v0, kMin, kMax, kVmax, kAmax, kDt,
                                                     control::JerkBound{0.0, jerk, kH});
      EXPECT_TRUE(near.viable) << sign << " " << jerk;
      EXPECT_EQ(sign > 0 ? near.upper_kind : near.lower_kind, LimitKind::kPosition)
          << sign << " " << jerk;
    }
    // Without jerk limits the hard edges are the acceleration limit's.
    const auto plain = control::safe_command_bounds(q, sign * 0.3, kMin, kMax, kVmax, kAmax, kDt);
    EXPECT_EQ(plain.lower_kind, LimitKind::kAcceleration);
    EXPECT_EQ(plain.upper_kind, LimitKind::kAcceleration);
  }
  // Past the limit (not viable): held by the position limit whichever edge is hit.
  const auto past = control::safe_command_bounds(kMax + 0.01, 1.0, kMin, kMax, kVmax, kAmax, kDt,
                                                 control::JerkBound{kAmax, 6250.0, kH});
  EXPECT_FALSE(past.viable);
  EXPECT_EQ(past.upper_kind, LimitKind::kPosition);
}

// limit_keeping_normal's held joints and the kind of the edge each sits at (held_kind).
TEST(JerkLimitedClamp, HeldJointsNameTheirEdge) {
  using control::LimitKind;
  control::SafeIntervals b;
  b.resize(3);
  b.lower << -1.0, -1.0, -1.0;
  b.upper << 0.1, 1.0, 1.0;
  b.upper_kind[0] = LimitKind::kJerk;
  b.lower_kind[2] = LimitKind::kPosition;
  Eigen::RowVectorXd jn(3);
  jn << 0.0, 0.0, 0.0;  // no decoupling to keep: a plain clamp
  Eigen::VectorXd wanted(3), cmd(3);
  wanted << 0.5, 0.2, -2.0;
  const auto r = control::limit_keeping_normal(b.lower, b.upper, wanted, jn, cmd);
  EXPECT_EQ(r.held, 0b101U);
  EXPECT_EQ(r.binding, 0);
  EXPECT_EQ(control::held_kind(b, cmd, 0), LimitKind::kJerk);
  EXPECT_EQ(control::held_kind(b, cmd, 2), LimitKind::kPosition);
}

// Without a jerk limit (infinite J) the bounds are the acceleration-limited clamp's.
TEST(JerkLimitedClamp, InfiniteJerkIsTheAccelerationLimitedClamp) {
  for (double q : {kMax - 0.01, kMax - 0.3, kMin + 0.05}) {
    for (double v0 : {-2.0, -0.2, 0.0, 0.2, 2.0}) {
      const control::CommandBounds a =
          control::safe_command_bounds(q, v0, kMin, kMax, kVmax, kAmax, kDt);
      const control::CommandBounds b = control::safe_command_bounds(
          q, v0, kMin, kMax, kVmax, kAmax, kDt, control::JerkBound{5.0, HUGE_VAL, kH});
      EXPECT_EQ(a.lower, b.lower);
      EXPECT_EQ(a.upper, b.upper);
      EXPECT_EQ(a.viable, b.viable);
    }
  }
}

// The stop distance against an independent simulation of the same stop: the
// acceleration ramped down by J h a period until the velocity can be released to rest.
// A coarse check: the distance lies between the continuous jerk-limited bound from below
// (v^2 / (2 a_max)) and that plus the ramp's extra periods.
TEST(JerkLimitedClamp, StopDistanceIsAtLeastTheAccelerationLimitedOne) {
  const double A = kAmax * kDt, B = 6250.0 * kH * kDt;
  for (double v : {0.01, 0.1, 0.5, 1.0, 2.175}) {
    for (double d : {-A, 0.0, A}) {
      const double D = control::jerk_limited_stop_distance(v, d, A, B, kDt);
      EXPECT_GE(D, control::braking_distance(v, kAmax, kDt) - kDt * A) << v << " " << d;
      // The ramps (from d to -A, and back to 0) take at most (2A / B + 1) periods each
      // at speeds up to v + ramped velocity.
      const double ramp_periods = 2.0 * A / B + 2.0;
      EXPECT_LE(D, control::braking_distance(v, kAmax, kDt) + 2.0 * ramp_periods * kDt * (v + A))
          << v << " " << d;
    }
  }
  EXPECT_EQ(control::jerk_limited_stop_distance(-0.5, -A, A, B, kDt), 0.0);
}

}  // namespace
