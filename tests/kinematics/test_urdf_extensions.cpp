// Acceleration and jerk limits from URDF extension attributes of <limit>
// (kinematics/src/urdf_extensions.hpp, docs/scenario.md): Drake's drake:acceleration,
// ppfc's ppfc:acceleration / ppfc:jerk, +inf where there are none, bad values refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "ppfc/kinematics/kinematics.hpp"

namespace ppfc::kinematics {
namespace {

using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Four revolute joints about z; `limits[i]` is the extra text inside joint i's <limit>.
std::string four_joint_urdf(const std::string (&limits)[4]) {
  std::string xml =
      "<robot name=\"ext\" xmlns:drake=\"http://drake.mit.edu\" "
      "xmlns:ppfc=\"https://ppfc.invalid/urdf\">\n<link name=\"l0\"/>\n";
  for (int i = 0; i < 4; ++i) {
    const std::string j = std::to_string(i + 1);
    xml += "<link name=\"l" + j + "\"/>\n<joint name=\"j" + j + "\" type=\"revolute\">" +
           "<parent link=\"l" + std::to_string(i) + "\"/><child link=\"l" + j +
           "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/>" +
           "<limit lower=\"-2\" upper=\"2\" velocity=\"1.5\" effort=\"10\" " + limits[i] +
           "/></joint>\n";
  }
  return xml + "</robot>\n";
}

TEST(kinematicsUrdfExtensions, AccelerationAndJerkPerJoint) {
  const Chain chain = Chain::from_urdf_string(
      four_joint_urdf({"drake:acceleration=\"8.57\"", "ppfc:acceleration=\"12\" ppfc:jerk=\"5000\"",
                       "drake:acceleration=\"3\" ppfc:acceleration=\"4.5\"", ""}),
      "l0", "l4");
  ASSERT_EQ(chain.num_joints(), 4);
  // Drake's form; ppfc's; ppfc's wins over Drake's on the same joint; none: +inf.
  EXPECT_EQ(chain.acceleration_limits()[0], 8.57);
  EXPECT_EQ(chain.acceleration_limits()[1], 12.0);
  EXPECT_EQ(chain.acceleration_limits()[2], 4.5);
  EXPECT_EQ(chain.acceleration_limits()[3], kInf);
  EXPECT_EQ(chain.jerk_limits()[0], kInf);
  EXPECT_EQ(chain.jerk_limits()[1], 5000.0);
  EXPECT_EQ(chain.jerk_limits()[3], kInf);
  EXPECT_EQ(chain.joints()[1].jerk, 5000.0);
  EXPECT_EQ(chain.joints()[0].acceleration, 8.57);
  // The standard limits are read as before.
  EXPECT_EQ(chain.velocity_limits()[0], 1.5);
  // A scenario's own values replace them.
  Chain copy = chain;
  copy.set_acceleration_limits(Eigen::Vector4d(1, 2, 3, 4));
  EXPECT_EQ(copy.acceleration_limits()[0], 1.0);
}

TEST(kinematicsUrdfExtensions, NoExtensionMeansUnbounded) {
  const Chain chain = Chain::from_urdf_string(four_joint_urdf({"", "", "", ""}), "l0", "l4");
  EXPECT_TRUE((chain.acceleration_limits().array() == kInf).all());
  EXPECT_TRUE((chain.jerk_limits().array() == kInf).all());
}

TEST(kinematicsUrdfExtensions, BadValuesNameJointAndAttribute) {
  for (const std::string bad :
       {"drake:acceleration=\"-1\"", "ppfc:acceleration=\"0\"", "ppfc:jerk=\"fast\"",
        "ppfc:acceleration=\"inf\"", "drake:acceleration=\"1e999\"", "ppfc:jerk=\"3 m\""}) {
    try {
      (void)Chain::from_urdf_string(four_joint_urdf({"", "", bad, ""}), "l0", "l4");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const KinematicsError& e) {
      EXPECT_THAT(e.what(), HasSubstr("joint 'j3'")) << bad;
      EXPECT_THAT(e.what(), HasSubstr(bad.substr(0, bad.find('=')))) << bad;
      EXPECT_THAT(e.what(), HasSubstr("positive finite number")) << bad;
    }
  }
}

}  // namespace
}  // namespace ppfc::kinematics
