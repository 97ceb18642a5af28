// Other arms than the Panda (issue 16): the project's own 6-joint UR5e description
// (robots/ur5e.urdf) on its shipped scenario, with both solvers, and the start IK's
// retries from seeds spread over the chain's limits.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"

namespace {

using namespace ppfc;

sim::Scenario ur5e_plane() {
  return sim::load_scenario(PPFC_SOURCE_DIR "/scenarios/ur5e_plane.json");
}

TEST(OtherRobots, Ur5eScenarioStartsFromItsOwnDefaults) {
  // No Panda posture leaks into a scenario of another robot: the postures it does not
  // give are the middle of each joint range, and its acceleration limits are its own.
  sim::Scenario s = ur5e_plane();
  EXPECT_EQ(s.simulation.start.q.size(), 6);
  EXPECT_TRUE(s.simulation.start.q.isZero());  // +-2 pi ranges
  EXPECT_EQ(s.robot.acceleration_limits.size(), 6u);
}

TEST(OtherRobots, Ur5ePrintsTheRasterWithGpsqp) {
  sim::RunOptions o;
  o.solver = "gpsqp";
  const sim::RunSummary r = sim::ClosedLoop(ur5e_plane(), o).run();
  EXPECT_TRUE(r.completed) << "progress " << r.progress << " of " << r.path_length;
  EXPECT_NEAR(r.progress, r.path_length, 1e-3);
  EXPECT_LE(r.lateral_error_mm.rms, 0.01);
  EXPECT_LE(r.height_error_mm.rms, 0.05);
  EXPECT_EQ(r.solver_failures, 0);
  EXPECT_EQ(r.joint_limit_violations, 0);
  EXPECT_GT(r.height_error_mm.count, 100);
  std::cout << sim::summary_table(r);
}

TEST(OtherRobots, Ur5eIpoptAgreesWithGpsqpOnTheFirstSeconds) {
  sim::Scenario s = ur5e_plane();
  s.simulation.duration = 8.0;
  sim::RunOptions gpsqp, ipopt;
  gpsqp.solver = "gpsqp";
  ipopt.solver = "ipopt";
  const auto a = sim::ClosedLoop(s, gpsqp).run();
  const auto b = sim::ClosedLoop(s, ipopt).run();
  EXPECT_EQ(b.solver_failures, 0);
  EXPECT_LE(b.lateral_error_mm.rms, 0.01);
  EXPECT_NEAR(a.lateral_error_mm.rms, b.lateral_error_mm.rms, 1e-3);
  EXPECT_NEAR(a.height_error_mm.rms, b.height_error_mm.rms, 1e-3);
  EXPECT_NEAR(a.progress, b.progress, 1e-4);
}

TEST(OtherRobots, StartIkRetriesFromSeedsOverTheLimits) {
  sim::Scenario s = ur5e_plane();
  const kinematics::Chain chain = sim::make_chain(s);
  const problems::Path path = sim::make_path(s);
  sim::IkOptions o;
  o.nominal = s.simulation.start.nominal;
  o.limit_margin = s.simulation.start.limit_margin;
  // A seed from which the IK alone does not converge (searched, so that the test does
  // not depend on one posture): the tool pointing up, the arm folded.
  Eigen::VectorXd bad(6);
  bool found = false;
  for (int k = 0; k < 64 && !found; ++k) {
    bad << 0.1 * k, 1.2 + 0.05 * k, -2.5, 1.5, 0.3 * k, 0.0;
    found = !sim::solve_ik(chain, path.point(0), path.axis(0), bad, o).success;
  }
  ASSERT_TRUE(found) << "every probe seed converged: the retry is not exercised";
  s.simulation.start.seed = bad;
  const sim::IkResult r = sim::solve_start(s, chain, path);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NE(r.message.find("from start seed"), std::string::npos) << r.message;
  // Checked independently of the IK's own report: the pose at the returned q.
  const Eigen::Isometry3d pose = kinematics::tool_pose(chain, r.q);
  EXPECT_LE((pose.translation() - path.point(0)).norm(), 1e-9);
  const Eigen::Vector3d n = pose.linear().col(2), n_t = path.axis(0).normalized();
  EXPECT_LE(std::atan2(n.cross(n_t).norm(), n.dot(n_t)), 1e-9);
  EXPECT_TRUE((r.q.array() >= chain.position_lower().array()).all());
  EXPECT_TRUE((r.q.array() <= chain.position_upper().array()).all());
}

}  // namespace
