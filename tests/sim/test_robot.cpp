// The joint-velocity robot simulator: integration, first-order tracking, saturation
// reports, joint-limit violations and margins.
#include <gtest/gtest.h>

#include <cmath>

#include "ppfc/kinematics/panda.hpp"
#include "ppfc/sim/robot.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using ppfc::sim::RobotOptions;
using ppfc::sim::RobotSimulator;

TEST(Robot, IdealTrackingIntegratesExactly) {
  const auto chain = ppfc::kinematics::panda_chain();
  const Eigen::VectorXd q0 = ppfc::sim::panda_home();
  RobotSimulator r(chain, q0);
  Eigen::VectorXd cmd(7);
  cmd << 0.1, -0.2, 0.3, -0.1, 0.2, -0.3, 0.5;
  const auto rep = r.step(cmd, 0.01);
  EXPECT_EQ(rep.substeps, 10);
  EXPECT_FALSE(rep.command_saturated);
  EXPECT_FALSE(rep.limit_violated);
  EXPECT_LT((r.q() - (q0 + 0.01 * cmd)).norm(), 1e-14);
  EXPECT_EQ(r.qd(), cmd);
  EXPECT_NEAR(r.time(), 0.01, 1e-15);
  (void)r.step(cmd);  // one options().dt
  EXPECT_NEAR(r.time(), 0.011, 1e-15);
  EXPECT_EQ(r.violations(), 0);
  EXPECT_GT(r.min_limit_margin(), 0.0);
}

TEST(Robot, FirstOrderVelocityTracking) {
  const auto chain = ppfc::kinematics::panda_chain();
  const Eigen::VectorXd q0 = ppfc::sim::panda_home();
  RobotOptions o;
  o.time_constant = 0.02;
  RobotSimulator r(chain, q0, o);
  Eigen::VectorXd cmd = Eigen::VectorXd::Zero(7);
  cmd[0] = 0.5;
  for (int i = 0; i < 5; ++i) (void)r.step(cmd, 0.01);
  const double t = 0.05;
  const double tau = 0.02;
  EXPECT_NEAR(r.qd()[0], 0.5 * (1 - std::exp(-t / tau)), 1e-12);
  EXPECT_NEAR(r.q()[0] - q0[0], 0.5 * (t - tau * (1 - std::exp(-t / tau))), 1e-12);
  // q'' by the difference over the first 1 ms substep (the largest: the step start).
  EXPECT_NEAR(r.max_acceleration_ratio(), 0.5 * (1 - std::exp(-1e-3 / tau)) / 1e-3 / 15.0, 1e-9);
  // Same result with finer substeps (exact discretisation).
  o.dt = 1e-4;
  RobotSimulator fine(chain, q0, o);
  for (int i = 0; i < 5; ++i) (void)fine.step(cmd, 0.01);
  EXPECT_NEAR(fine.q()[0], r.q()[0], 1e-12);
}

// Each kind of limit is counted on its own, from the robot's samples.
TEST(Robot, VelocityAccelerationAndJerkViolationsAreCountedSeparately) {
  const auto chain = ppfc::kinematics::panda_chain();
  RobotOptions o;
  o.jerk_limits = Eigen::Map<const Eigen::VectorXd>(ppfc::kinematics::kPandaJerkLimits.data(), 7);
  RobotSimulator r(chain, ppfc::sim::panda_home(), o);
  // At the acceleration limit exactly (a ramp over 10 ms): nothing counted.
  Eigen::VectorXd cmd = Eigen::VectorXd::Zero(7);
  for (int s = 1; s <= 10; ++s) {
    cmd[1] = 7.5 * 1e-3 * s;
    (void)r.step(cmd, 1e-3);
  }
  EXPECT_NEAR(r.max_acceleration_ratio(), 1.0, 1e-9);
  EXPECT_EQ(r.acceleration_violations(), 0);
  // Acceleration 7.5 -> 0 in one sample: jerk 7500 rad/s^3 > 3750 (joint 2).
  (void)r.step(cmd, 1e-3);
  EXPECT_EQ(r.jerk_violations(), 1);
  EXPECT_NEAR(r.max_jerk_ratio(), 2.0, 1e-6);
  EXPECT_EQ(r.acceleration_violations(), 0);
  // A velocity step of 0.1 rad/s in 1 ms on joint 1: 100 rad/s^2 > 15, and back.
  cmd[0] = 0.1;
  (void)r.step(cmd, 1e-3);
  EXPECT_EQ(r.acceleration_violations(), 1);
  EXPECT_EQ(r.jerk_violations(), 2);
  EXPECT_EQ(r.velocity_violations(), 0);
  EXPECT_EQ(r.violations(), 0);
  // Beyond the velocity limit (not saturated): a velocity violation too.
  RobotOptions pass;
  pass.saturate = false;
  RobotSimulator p(chain, ppfc::sim::panda_home(), pass);
  cmd.setZero();
  cmd[6] = 1.01 * chain.velocity_limits()[6];
  (void)p.step(cmd, 2e-3);
  EXPECT_EQ(p.velocity_violations(), 2);  // two samples
  EXPECT_NEAR(p.max_velocity_ratio(), 1.01, 1e-12);
  EXPECT_EQ(p.jerk_violations(), 0);  // no jerk limits given
}

TEST(Robot, SaturationIsReported) {
  const auto chain = ppfc::kinematics::panda_chain();
  RobotSimulator r(chain, ppfc::sim::panda_home());
  Eigen::VectorXd cmd = Eigen::VectorXd::Zero(7);
  cmd[1] = -2 * chain.velocity_limits()[1];
  cmd[6] = 1.5 * chain.velocity_limits()[6];
  const auto rep = r.step(cmd, 0.001);
  EXPECT_TRUE(rep.command_saturated);
  EXPECT_EQ(rep.saturated_joints, 2);
  EXPECT_DOUBLE_EQ(rep.max_command_ratio, 2.0);
  EXPECT_DOUBLE_EQ(r.qd()[1], -chain.velocity_limits()[1]);
  EXPECT_DOUBLE_EQ(r.qd()[6], chain.velocity_limits()[6]);
  EXPECT_EQ(r.saturated_steps(), 1);
  EXPECT_DOUBLE_EQ(r.max_command_ratio(), 2.0);
  RobotOptions o;
  o.saturate = false;  // passed through, still reported
  RobotSimulator p(chain, ppfc::sim::panda_home(), o);
  EXPECT_TRUE(p.step(cmd, 0.001).command_saturated);
  EXPECT_DOUBLE_EQ(p.qd()[1], cmd[1]);
}

TEST(Robot, JointLimitViolationsAndMargin) {
  const auto chain = ppfc::kinematics::panda_chain();
  Eigen::VectorXd q0 = ppfc::sim::panda_home();
  q0[0] = chain.position_upper()[0] - 0.0055;
  RobotSimulator r(chain, q0);
  EXPECT_NEAR(r.min_limit_margin(), 0.0055, 1e-12);
  Eigen::VectorXd cmd = Eigen::VectorXd::Zero(7);
  cmd[0] = 1.0;  // 1 mrad per ms: crosses after 5.5 ms
  const auto rep = r.step(cmd, 0.01);
  EXPECT_TRUE(rep.limit_violated);
  EXPECT_EQ(r.violations(), 5);  // substeps 6..10
  EXPECT_EQ(r.joint_violations()[0], 5);
  EXPECT_NEAR(r.min_limit_margin(), -0.0045, 1e-12);
  EXPECT_NEAR(r.q()[0], chain.position_upper()[0] + 0.0045, 1e-12);  // not clipped
  r.reset(ppfc::sim::panda_home(), Eigen::VectorXd::Zero(7));
  EXPECT_EQ(r.violations(), 0);
}

TEST(Robot, BadInput) {
  const auto chain = ppfc::kinematics::panda_chain();
  EXPECT_THROW(RobotSimulator(chain, Eigen::VectorXd::Zero(6)), std::invalid_argument);
  RobotSimulator r(chain, ppfc::sim::panda_home());
  EXPECT_THROW((void)r.step(Eigen::VectorXd::Zero(6), 0.01), std::invalid_argument);
  EXPECT_THROW((void)r.step(Eigen::VectorXd::Zero(7), 0.0), std::invalid_argument);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(7);
  nan[2] = std::nan("");
  EXPECT_THROW((void)r.step(nan, 0.01), std::invalid_argument);
  RobotOptions o;
  o.time_constant = -1;
  EXPECT_THROW(RobotSimulator(chain, ppfc::sim::panda_home(), o), std::invalid_argument);
}

}  // namespace
