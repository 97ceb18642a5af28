// The shipped limit-binding scenario (scenarios/limit_binding.json: joint 4's upper limit
// at -2.0 rad, which the default raster needs to pass) with both solvers: the loop keeps
// every limit, measured in the robot, and ends in the named safe stop within 1 s of
// reaching the limit (docs/simulation.md "When a limit binds").
#include <gtest/gtest.h>

#include <string>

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
  }
}

}  // namespace
