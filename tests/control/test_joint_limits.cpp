// The safety clamp from MOVING states at a limit, both signs, against an independent
// computation: the period is integrated in fine substeps (the velocity ramped from q'_now
// to the command, or held from the start), then the joint brakes at its acceleration
// bound period by period, and the largest / smallest position reached is compared with
// the limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ppfc/control/joint_limits.hpp"
#include "ppfc/kinematics/panda.hpp"

namespace {

using namespace ppfc;

// Panda joint 4.
constexpr double kMin = -3.0718, kMax = -0.0698, kVmax = 2.175, kAmax = 12.5, kDt = 0.01;

struct Extremes {
  double q_min = 1e300, q_max = -1e300;
};

// The worst case after commanding c: the period ramped (or held), then the hardest
// braking the acceleration bound allows, each period a linear ramp, integrated in 100
// substeps per period.
Extremes simulate_stop(double q, double v0, double c, bool held, double amax = kAmax) {
  Extremes e;
  const int sub = 100;
  auto period = [&](double va, double vb, bool hold) {
    for (int s = 1; s <= sub; ++s) {
      const double t0 = (s - 1.0) / sub, t1 = static_cast<double>(s) / sub;
      const double v_0 = hold ? vb : va + t0 * (vb - va), v_1 = hold ? vb : va + t1 * (vb - va);
      q += 0.5 * (v_0 + v_1) * kDt / sub;
      e.q_min = std::min(e.q_min, q);
      e.q_max = std::max(e.q_max, q);
    }
  };
  period(v0, c, held);
  double v = c;
  const double A = amax * kDt;
  while (v != 0.0) {
    const double next = v > 0 ? std::max(0.0, v - A) : std::min(0.0, v + A);
    period(v, next, false);
    v = next;
  }
  return e;
}

bool crosses(double q, double v0, double c, double tol = 1e-12, double amax = kAmax) {
  for (bool held : {false, true}) {
    const Extremes e = simulate_stop(q, v0, c, held, amax);
    if (e.q_max > kMax + tol || e.q_min < kMin - tol) return true;
  }
  return false;
}

control::CommandBounds bounds(double q, double v0) {
  return control::safe_command_bounds(q, v0, kMin, kMax, kVmax, kAmax, kDt);
}

TEST(BrakingDistance, MatchesASimulatedStop) {
  for (double v : {0.0, 0.01, 0.1249, 0.125, 0.3, 1.0, 2.175}) {
    const Extremes e = simulate_stop(0.0, v, v, false);
    // The first simulated period holds v: subtract it.
    EXPECT_NEAR(control::braking_distance(v, kAmax, kDt), e.q_max - kDt * v, 1e-12) << v;
    EXPECT_GE(control::braking_distance(v, kAmax, kDt), v * v / (2 * kAmax) - 1e-15);
    EXPECT_LE(control::braking_distance(v, kAmax, kDt),
              v * v / (2 * kAmax) + kAmax * kDt * kDt / 8 + 1e-15);
  }
}

// Moving states at the upper (sign +1) and lower (sign -1) limit, approaching and
// leaving, at every distance from "just viable" to "far": every clamped command keeps
// the acceleration and velocity bounds, never crosses a limit in the worst-case stop,
// and is not more conservative than it must be (a little more would cross).
TEST(SafeCommand, MovingStatesAtBothLimitsNeverCrossAndKeepTheBraking) {
  int binding = 0;
  for (int sign : {+1, -1}) {
    for (double speed : {0.05, 0.3, 1.0, 2.0, 2.175}) {
      for (double extra : {1e-8, 1e-6, 1e-3, 0.01, 0.1}) {
        // Approaching (v0 toward the limit) and leaving (away from it).
        for (double dir : {+1.0, -1.0}) {
          const double v0 = sign * dir * speed;
          const double stop = dir > 0 ? control::braking_distance(speed, kAmax, kDt) : 0.0;
          const double q = sign > 0 ? kMax - stop - extra : kMin + stop + extra;
          const control::CommandBounds b = bounds(q, v0);
          ASSERT_TRUE(b.viable) << q << " " << v0;
          for (double wanted : {-kVmax, -1.0, 0.0, v0, 1.0, kVmax, 10.0, -10.0}) {
            const double c = std::clamp(wanted, b.lower, b.upper);
            EXPECT_LE(std::abs(c - v0), kAmax * kDt * (1 + 1e-12)) << q << " " << v0;
            EXPECT_LE(std::abs(c), kVmax);
            EXPECT_FALSE(crosses(q, v0, c)) << "q " << q << " v0 " << v0 << " c " << c;
          }
          // Tight: just beyond the bound toward the limit crosses (unless the bound is
          // the acceleration or velocity one).
          const double edge = sign > 0 ? b.upper : b.lower;
          const bool other = std::abs(edge - v0) >= kAmax * kDt * (1 - 1e-9) ||
                             std::abs(edge) >= kVmax * (1 - 1e-12);
          if (!other) {
            ++binding;
            EXPECT_TRUE(crosses(q, v0, edge + sign * 1e-6, 0.0)) << q << " " << v0;
          }
        }
      }
    }
  }
  EXPECT_GT(binding, 10);  // the position bound was the active one in many cases
}

// Creeping into the limit, too close to stop by the period's end from q'_now > 0: the
// command reverses within the period, and the ramp's peak (before the period ends) must
// stay inside. The clamp once bounded only the period's end point, and a UR5e campaign
// run crossed by nanoradians (found with `ppfc campaign --limit-binding`).
// With and without an acceleration limit (a robot that states none, as the UR5e from
// flags: the crossing was in that branch).
TEST(SafeCommand, AReversalWithinThePeriodPeaksInsideTheLimit) {
  constexpr double kNoLimit = std::numeric_limits<double>::infinity();
  for (double amax : {kAmax, kNoLimit}) {
    int reversing = 0;
    for (int sign : {+1, -1}) {
      for (double room : {2e-9, 5e-9, 1e-8, 1e-7}) {
        for (double speed : {1e-6, 1e-5, 1e-4, 1e-3}) {
          const double v0 = sign * speed;
          const double q = sign > 0 ? kMax - room : kMin + room;
          const control::CommandBounds b =
              control::safe_command_bounds(q, v0, kMin, kMax, kVmax, amax, kDt);
          if (!b.viable) continue;
          const double edge = sign > 0 ? b.upper : b.lower;
          if (sign * edge < 0.0) ++reversing;
          for (double wanted : {10.0, 1.0, 0.0, v0, -1.0, -10.0}) {
            const double c = std::clamp(sign * wanted, b.lower, b.upper);
            EXPECT_FALSE(crosses(q, v0, c, 0.0, amax))
                << "a_max " << amax << " room " << room << " v0 " << v0 << " c " << c;
          }
        }
      }
    }
    EXPECT_GT(reversing, 8) << amax;  // the bound was a reversal in many of the cases
  }
}

// The old clamp's failure: room below dt q'/2, moving fast toward the limit but still
// able to stop. The command must brake at most at q''_max, not demand a stop at once.
TEST(SafeCommand, KeepsTheBrakingAMovingJointNeeds) {
  for (int sign : {+1, -1}) {
    const double v0 = sign * 1.5;
    const double room = control::braking_distance(1.5, kAmax, kDt) + 1e-8;  // guard: 1e-9
    const double q = sign > 0 ? kMax - room : kMin + room;
    const control::CommandBounds b = bounds(q, v0);
    EXPECT_TRUE(b.viable);
    // The hardest braking is allowed and a stop within one period is not possible.
    EXPECT_NEAR(sign > 0 ? b.lower : b.upper, v0 - sign * kAmax * kDt, 1e-12);
    EXPECT_GT(sign * (sign > 0 ? b.upper : b.lower), 1.5 - kAmax * kDt - 1e-9);
    EXPECT_FALSE(crosses(q, v0, sign > 0 ? b.upper : b.lower));
  }
}

// Too fast to stop: the acceleration bound wins and the joint brakes as hard as it can.
TEST(SafeCommand, NonViableStateBrakesAsHardAsTheJointCan) {
  for (int sign : {+1, -1}) {
    const double v0 = sign * 2.0;
    const double q = sign > 0 ? kMax - 0.01 : kMin + 0.01;
    const control::CommandBounds b = bounds(q, v0);
    EXPECT_FALSE(b.viable);
    EXPECT_DOUBLE_EQ(b.lower, b.upper);
    EXPECT_NEAR(b.lower, v0 - sign * kAmax * kDt, 1e-15);
  }
}

// Past a limit at rest: it may stay or move back in, never further out.
TEST(SafeCommand, PastALimitOnlyMovesBackIn) {
  const control::CommandBounds up = bounds(kMax + 1e-3, 0.0);
  EXPECT_LE(up.upper, 0.0);
  EXPECT_NEAR(up.lower, -kAmax * kDt, 1e-15);
  const control::CommandBounds lo = bounds(kMin - 1e-3, 0.0);
  EXPECT_GE(lo.lower, 0.0);
  EXPECT_NEAR(lo.upper, kAmax * kDt, 1e-15);
}

// Without an acceleration limit the joint can stop in one ramp period: the bound is the
// period (held or ramped from v0) plus that one period to rest, and it is tight.
TEST(SafeCommand, WithoutAccelerationLimitThePeriodAndOneRampToRestCount) {
  const double inf = std::numeric_limits<double>::infinity();
  for (double v0 : {0.5, 0.05, 0.0, -0.5}) {
    const double q = kMax - 1e-3;
    const auto b = control::safe_command_bounds(q, v0, kMin, kMax, kVmax, inf, kDt);
    EXPECT_TRUE(b.viable) << v0;
    EXPECT_DOUBLE_EQ(b.lower, -kVmax) << v0;
    EXPECT_FALSE(crosses(q, v0, b.upper, 0.0, inf)) << v0;
    EXPECT_TRUE(crosses(q, v0, b.upper + 1e-4, 0.0, inf)) << v0;
  }
  EXPECT_DOUBLE_EQ(control::braking_distance(0.3, inf, kDt), 0.5 * kDt * 0.3);
}

TEST(SafeCommand, ClampCountsTheJointsItChanges) {
  const auto chain = kinematics::panda_chain();
  Eigen::VectorXd q = 0.5 * (chain.position_lower() + chain.position_upper());
  q[3] = chain.position_upper()[3] - 1e-3;
  const Eigen::VectorXd qd_now = Eigen::VectorXd::Zero(7);
  Eigen::VectorXd cmd = Eigen::VectorXd::Constant(7, 10.0);
  cmd[0] = 0.0;
  cmd[1] = std::nan("");
  EXPECT_EQ(control::limit_to_joint_limits(chain, q, qd_now, kDt, cmd), 6);
  EXPECT_EQ(cmd[1], 0.0);
  for (int a = 2; a < 7; ++a) {
    EXPECT_LE(cmd[a], chain.acceleration_limits()[a] * kDt * (1 + 1e-15));
  }
  EXPECT_LE(q[3] + kDt * cmd[3], chain.position_upper()[3]);
}

// Blocks (c)+(d) at a limit, from moving states at both limits: the joint that would
// leave its safe interval is held at its edge (and does not cross in the simulated
// worst-case stop), the tool velocity along n is kept exactly by the other joints.
TEST(LimitKeepingNormal, AJointAtAMovingLimitIsHeldAndTheOthersKeepTheNormalVelocity) {
  for (int sign : {+1, -1}) {
    const double v0 = sign * 1.0;
    const double room = control::braking_distance(1.0, kAmax, kDt) + 5e-3;
    const double q = sign > 0 ? kMax - room : kMin + room;
    Eigen::VectorXd lower(3), upper(3), wanted(3), cmd(3);
    Eigen::RowVectorXd jn(3);
    const auto b0 = bounds(q, v0);
    const auto b1 = bounds(-1.5, 0.0);
    lower << b0.lower, b1.lower, b1.lower;
    upper << b0.upper, b1.upper, b1.upper;
    jn << 0.3, -0.2, 0.1;
    wanted << (sign > 0 ? b0.upper : b0.lower) + sign * 0.02, 0.01, -0.02;
    const double target = jn.dot(wanted);
    const control::CorrectionResult r =
        control::limit_keeping_normal(lower, upper, wanted, jn, cmd);
    EXPECT_EQ(r.binding, 0);
    EXPECT_TRUE(r.decoupled);
    EXPECT_NEAR(jn.dot(cmd), target, 1e-15);
    EXPECT_DOUBLE_EQ(cmd[0], sign > 0 ? upper[0] : lower[0]);
    EXPECT_FALSE(crosses(q, v0, cmd[0]));
    EXPECT_TRUE(crosses(q, v0, cmd[0] + sign * 1e-5, 0.0));
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(cmd[a], lower[a]);
      EXPECT_LE(cmd[a], upper[a]);
    }
    // The others moved along j_n only: the minimum-norm change.
    const Eigen::Vector2d change = cmd.tail(2) - wanted.tail(2);
    EXPECT_NEAR(std::abs(change.normalized().dot(jn.tail(2).transpose().normalized())), 1.0, 1e-12);
    // Leaving the limit nothing changes.
    wanted[0] = v0 - sign * 0.1;
    const control::CorrectionResult away =
        control::limit_keeping_normal(lower, upper, wanted, jn, cmd);
    EXPECT_EQ(away.limited, 0);
    EXPECT_EQ(cmd, wanted);
  }
}

// When the held joints leave no free joint that moves the tool along n, every joint is
// clamped and the result says the decoupling was not kept.
TEST(LimitKeepingNormal, NoFreeJointAlongTheNormalIsReported) {
  Eigen::VectorXd lower(2), upper(2), wanted(2), cmd(2);
  Eigen::RowVectorXd jn(2);
  lower << -0.1, -0.1;
  upper << 0.1, 0.1;
  jn << 1.0, 0.0;  // only joint 1 moves the tool along n
  wanted << 0.3, 0.05;
  const control::CorrectionResult r = control::limit_keeping_normal(lower, upper, wanted, jn, cmd);
  EXPECT_FALSE(r.decoupled);
  EXPECT_NEAR(r.normal_error, -0.2, 1e-15);
  EXPECT_EQ(cmd[0], 0.1);
  EXPECT_EQ(cmd[1], 0.05);
  // Two joints share it: the second takes over what the first cannot.
  jn << 1.0, 1.0;
  const control::CorrectionResult s = control::limit_keeping_normal(lower, upper, wanted, jn, cmd);
  EXPECT_FALSE(s.decoupled);  // 0.35 needed, 0.2 possible
  wanted << 0.12, 0.05;
  const control::CorrectionResult t = control::limit_keeping_normal(lower, upper, wanted, jn, cmd);
  EXPECT_TRUE(t.decoupled);
  EXPECT_NEAR(cmd[0], 0.1, 1e-15);
  EXPECT_NEAR(cmd[1], 0.07, 1e-15);
}

}  // namespace
