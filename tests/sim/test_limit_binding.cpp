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
