// The shipped limit-binding scenario (scenarios/limit_binding.json: joint 4's upper limit
// at -2.0 rad, which the default raster needs to pass) with both solvers: the loop keeps
// every limit, measured in the robot, and ends in the named safe stop within 1 s of
// reaching the limit (docs/simulation.md "When a limit binds").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ppfc/sim/campaign.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using namespace ppfc;

TEST(LimitBinding, ShippedScenarioKeepsEveryLimitAndStopsSafelyWithinOneSecond) {
  const auto sc =
      sim::load_scenario(std::string(PPFC_SOURCE_DIR) + "/scenarios/limit_binding.json");
  for (const char* solver : {"gpsqp", "ipopt"}) {
    sim::RunOptions o;
    o.solver = solver;
    sim::ClosedLoop loop(sc, o);
    const double qmax = loop.world().chain.position_upper()[3];
    ASSERT_EQ(qmax, -2.0);
    const auto s = loop.run();
    EXPECT_EQ(s.joint_limit_violations, 0) << solver;
    EXPECT_EQ(s.velocity_limit_violations, 0) << solver;
    EXPECT_EQ(s.acceleration_limit_violations, 0) << solver;
    EXPECT_GE(s.min_joint_margin, 0.0) << solver;
    EXPECT_EQ(s.nonfinite_commands, 0) << solver;
    // When the limit is reached, from the records (the robot's state each period).
    double t_limit = -1.0;
    for (const auto& r : loop.records()) {
      if (r.q[3] >= qmax - 1e-4) {
        t_limit = r.time;
        break;
      }
    }
    ASSERT_GE(t_limit, 0.0) << solver << ": the limit never bound";
    if (s.completed) {
      EXPECT_LE(s.lateral_error_mm.rms, 0.01) << solver;
    } else {
      EXPECT_EQ(s.outcome, "stalled_at_limit") << solver << ": " << s.outcome_detail;
      EXPECT_LE(loop.records().back().time - t_limit, 1.0) << solver;
      EXPECT_LT(loop.records().back().qd.lpNorm<Eigen::Infinity>(), 1e-3) << solver;
    }
    // The tool never left the surface while the joint was held: the decoupled DoF kept.
    EXPECT_LE(s.height_error_mm.max_abs, 0.5) << solver;
    EXPECT_LE(s.lateral_error_mm.max_abs, 2.0) << solver;
  }
}

}  // namespace

namespace {

// From the records: the first period at which some joint was within 5 mrad of a
// position limit or the clamp held one (the period's event says so); -1: never.
double first_limit_time(const sim::ClosedLoop& loop) {
  const auto& chain = loop.world().chain;
  for (const auto& r : loop.records()) {
    const Eigen::VectorXd room =
        (chain.position_upper() - r.q).cwiseMin(r.q - chain.position_lower());
    if (room.minCoeff() <= sim::kActiveMargin ||
        r.event.find("held at its limit") != std::string::npos) {
      return r.time;
    }
  }
  return -1.0;
}

// Joints 1 and 7 held at limits just beyond the start posture: the redundancy keeps the
// path, so the run completes with the default figures while a limit is active in most
// periods (measured in the robot). Ipopt over the first 10 s (its solves are slower; the
// whole run is compared with gpsqp by hand in docs/simulation.md).
TEST(LimitBinding, RedundantJointsHeldAtTheirLimitsStillComplete) {
  const auto sc =
      sim::load_scenario(std::string(PPFC_SOURCE_DIR) + "/scenarios/limit_redundant.json");
  for (const char* solver : {"gpsqp", "ipopt"}) {
    sim::RunOptions o;
    o.solver = solver;
    auto scenario = sc;
    const bool whole = std::string(solver) == "gpsqp";
    if (!whole) scenario.simulation.duration = 10.0;
    sim::ClosedLoop loop(scenario, o);
    const auto s = loop.run();
    EXPECT_EQ(s.joint_limit_violations, 0) << solver;
    EXPECT_EQ(s.velocity_limit_violations, 0) << solver;
    EXPECT_EQ(s.acceleration_limit_violations, 0) << solver;
    EXPECT_GE(s.min_joint_margin, 0.0) << solver;
    EXPECT_LE(s.min_joint_margin, 1e-3) << solver << ": the limits did not bind";
    EXPECT_GE(s.limit_active_periods, s.periods / 2) << solver;
    EXPECT_LE(s.lateral_error_mm.rms, 0.01) << solver;
    EXPECT_LE(s.axis_error_deg.rms, 0.05) << solver;
    if (whole) {
      EXPECT_TRUE(s.completed) << s.outcome << ": " << s.outcome_detail;
      EXPECT_LE(s.height_error_mm.rms, 0.01);
    }
  }
}

// A start the jerk bound slows down is not a stall: with jerk limits of 0.2 rad/s^3 the
// default scenario's start takes the jerk bound in every period (a joint at its edge)
// and advances less than a quarter of v_d over the first stall_time, yet no position,
// velocity or acceleration limit stops it (a full reversal of the acceleration would take
// 2 q''_max / (J h) = 150,000 periods): it must not end stalled_at_limit (it did, issue 14).
TEST(LimitBinding, AJerkLimitedStartIsNotAStall) {
  auto sc = sim::load_scenario(std::string(PPFC_SOURCE_DIR) + "/scenarios/bioprinting.json");
  sc.robot.jerk_limits.assign(7, 0.2);
  sc.simulation.duration = 1.2;
  sc.simulation.settling_time = 0.5;
  sim::RunOptions o;
  sim::ClosedLoop loop(sc, o);
  const auto s = loop.run();
  EXPECT_EQ(s.outcome, "timeout") << s.outcome_detail;
  EXPECT_GE(s.jerk_limited_commands, s.periods - 1);  // the bound cut the plan throughout
  EXPECT_EQ(s.jerk_limit_violations, 0);
  EXPECT_EQ(s.acceleration_limit_violations, 0);
  for (const auto& r : loop.records()) {
    ASSERT_NE(r.mode, control::ControlMode::kSafeStop) << "at t = " << r.time << ": " << r.event;
  }
  // Slow, but on its way: at 0.5 s less than a quarter of v_d 0.5 s, at the end more.
  const auto at = [&](double t) {
    for (const auto& r : loop.records()) {
      if (r.time >= t - 1e-9) return r.arc_length;
    }
    return loop.records().back().arc_length;
  };
  EXPECT_LT(at(0.5), 0.25 * sc.ocp.v_d * 0.5);
  EXPECT_GT(at(1.2), 2.0 * at(0.5));
}

// The far lines are out of reach: the run ends in a named safe stop, at rest, within 1 s
// of the first limit, without crossing one.
TEST(LimitBinding, WorkspaceEdgeEndsInANamedSafeStop) {
  const auto sc =
      sim::load_scenario(std::string(PPFC_SOURCE_DIR) + "/scenarios/workspace_edge.json");
  for (const char* solver : {"gpsqp", "ipopt"}) {
    sim::RunOptions o;
    o.solver = solver;
    sim::ClosedLoop loop(sc, o);
    const auto s = loop.run();
    EXPECT_FALSE(s.completed) << solver;
    EXPECT_TRUE(s.outcome == "left_path" || s.outcome == "stalled_at_limit")
        << solver << ": " << s.outcome;
    EXPECT_EQ(s.joint_limit_violations, 0) << solver;
    EXPECT_EQ(s.velocity_limit_violations, 0) << solver;
    EXPECT_EQ(s.acceleration_limit_violations, 0) << solver;
    const double t_limit = first_limit_time(loop);
    ASSERT_GE(t_limit, 0.0) << solver << ": no limit was reached";
    double t_stop = -1.0;
    for (const auto& r : loop.records()) {
      if (r.mode == control::ControlMode::kSafeStop) {
        t_stop = r.time;
        break;
      }
    }
    ASSERT_GE(t_stop, 0.0) << solver;
    EXPECT_LE(t_stop - t_limit, 1.0) << solver;
    EXPECT_LT(loop.records().back().qd.lpNorm<Eigen::Infinity>(), 1e-3) << solver;
    // The stop moves the tool no faster than v_d, and away from the path no faster than
    // that, from its first period on (issue 14): the tool chattered across the path at
    // 4 v_d before the stop while a joint was held, and the brake started from there.
    const auto& rec = loop.records();
    double fastest = 0.0;
    double away = 0.0;
    for (std::size_t i = 1; i < rec.size(); ++i) {
      if (rec[i].mode != control::ControlMode::kSafeStop) continue;
      const double dt = rec[i].time - rec[i - 1].time;
      fastest = std::max(fastest, (rec[i].position - rec[i - 1].position).norm() / dt);
      away = std::max(away,
                      (std::abs(rec[i].lateral_error) - std::abs(rec[i - 1].lateral_error)) / dt);
    }
    EXPECT_LE(fastest, 1.001 * sc.ocp.v_d) << solver;
    EXPECT_LE(away, sc.ocp.v_d) << solver;
  }
}

}  // namespace

namespace {

// A held joint that lets the tool advance, but sideways, is a stall too (held_drift):
// campaign seed 7, run 14 (joint 6 pinned at its start, limit-binding draws) advanced
// at about half of v_d with joint 6 held and drifted 4.35 mm off the path before the
// progress rule stopped it at 3.9 s (issue 14). That later drift is chaotic (a joint
// chattering at its limit: the clang build of this test drifted 0.65 mm instead), so
// the rule-off run is checked only for what the rule decides: it goes on past the
// rule's stop (the runs are the same until then), and reports no drift stop.
double lateral_max_after(const sim::ClosedLoop& loop, double t0) {
  double worst = 0.0;
  for (const auto& r : loop.records()) {
    if (r.time >= t0) worst = std::max(worst, std::abs(r.lateral_error));
  }
  return worst;
}

// When the safe stop began; +infinity: never.
double stop_time(const sim::ClosedLoop& loop) {
  for (const auto& r : loop.records()) {
    if (r.mode == control::ControlMode::kSafeStop) return r.time;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(LimitBinding, AHeldJointDriftingOffThePathIsAStall) {
  sim::CampaignOptions co;
  co.seed = 7;
  co.limit_binding_share = 1.0;
  sim::CampaignRun drawn;
  auto sc = sim::random_scenario(co, 14, drawn);
  ASSERT_FALSE(drawn.limit_binding.empty());
  sim::RunOptions o;
  double t_stop = 0.0;
  {
    sim::ClosedLoop loop(sc, o);
    const auto s = loop.run();
    EXPECT_EQ(s.outcome, "stalled_at_limit") << s.outcome_detail;
    EXPECT_NE(s.outcome_detail.find("drifted off the path"), std::string::npos) << s.outcome_detail;
    EXPECT_EQ(s.joint_limit_violations + s.velocity_limit_violations +
                  s.acceleration_limit_violations + s.jerk_limit_violations,
              0);
    // The start offset (2.5 mm) is gone by 0.2 s.
    EXPECT_LE(lateral_max_after(loop, 0.2), 1e-3);
    t_stop = stop_time(loop);
  }
  sc.controller.held_drift = 1.0;
  sim::ClosedLoop off(sc, o);
  const auto s = off.run();
  EXPECT_EQ(s.outcome_detail.find("drifted"), std::string::npos) << s.outcome_detail;
  EXPECT_GT(stop_time(off), t_stop) << "the drift rule did not set the stop";
}

}  // namespace
