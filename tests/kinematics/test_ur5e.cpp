// robots/ur5e.urdf, the project's own 6-joint description, against its source: the
// manufacturer's standard DH table multiplied out here directly (an independent path: no
// URDF, no canonical chain), at the zero pose and at random configurations.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "ppfc/kinematics/kinematics.hpp"

namespace ppfc::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::array<double, 6> kA = {0, -0.425, -0.3922, 0, 0, 0};
constexpr std::array<double, 6> kD = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
constexpr std::array<double, 6> kAlpha = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};

// T = prod_i RotZ(q_i) TransZ(d_i) TransX(a_i) RotX(alpha_i), written as the 4x4 matrix
// of the standard DH convention.
Eigen::Matrix4d dh_pose(const Eigen::VectorXd& q) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 6; ++i) {
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    const double ca = std::cos(kAlpha[i]), sa = std::sin(kAlpha[i]);
    Eigen::Matrix4d a;
    a << ct, -st * ca, st * sa, kA[i] * ct,  //
        st, ct * ca, -ct * sa, kA[i] * st,   //
        0, sa, ca, kD[i],                    //
        0, 0, 0, 1;
    t = t * a;
  }
  return t;
}

Chain ur5e() {
  return Chain::from_urdf_file(PPFC_SOURCE_DIR "/robots/ur5e.urdf", "base_link", "tool0");
}

TEST(kinematicsUr5e, StructureAndLimits) {
  const Chain chain = ur5e();
  ASSERT_EQ(chain.num_joints(), 6);
  EXPECT_EQ(chain.robot_name(), "ppfc_ur5e");
  for (Eigen::Index i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(chain.position_lower()[i], -2 * kPi);
    EXPECT_DOUBLE_EQ(chain.position_upper()[i], 2 * kPi);
    EXPECT_DOUBLE_EQ(chain.velocity_limits()[i], kPi);  // 180 deg/s
  }
}

TEST(kinematicsUr5e, ZeroPoseIsTheStretchedArm) {
  // The published zero pose: x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
  const Eigen::Isometry3d pose = tool_pose(ur5e(), Eigen::VectorXd::Zero(6));
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(-0.8172, -0.2329, 0.0628), 1e-12))
      << pose.translation().transpose();
}

TEST(kinematicsUr5e, MatchesTheDhTableAtRandomConfigurations) {
  const Chain chain = ur5e();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(6);
    for (Eigen::Index i = 0; i < 6; ++i) q[i] = angle(rng);
    const Eigen::Matrix4d expected = dh_pose(q);
    const Eigen::Isometry3d pose = tool_pose(chain, q);
    EXPECT_TRUE(pose.translation().isApprox(expected.block<3, 1>(0, 3), 1e-12)) << trial;
    EXPECT_TRUE(pose.linear().isApprox(expected.block<3, 3>(0, 0), 1e-12)) << trial;
  }
}

}  // namespace
}  // namespace ppfc::kinematics
