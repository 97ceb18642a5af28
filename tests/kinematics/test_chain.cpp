// Chain extraction from URDF: features (prismatic, tilted non-unit axes, rpy origins,
// fixed joints, continuous joints, tool) and bad inputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <regex>
#include <utility>
#include <vector>

#include "kinematics_test_util.hpp"
#include "ppfc/kinematics/kinematics.hpp"

namespace ppfc::kinematics {
namespace {

using test::JointSpec;
using test::make_urdf;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(kinematicsChain, RpyIsFixedAxisRollPitchYaw) {
  for (const auto& rpy : {Eigen::Vector3d(0.3, -0.2, 0.5), Eigen::Vector3d(-1.2, 0.7, 2.9)}) {
    EXPECT_TRUE(rotation_from_rpy(rpy.x(), rpy.y(), rpy.z())
                    .isApprox(test::rpy_reference(rpy.x(), rpy.y(), rpy.z()), 1e-14));
  }
  // Roll alone rotates about x.
  EXPECT_TRUE(rotation_from_rpy(0.4, 0, 0).isApprox(
      Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-15));
}

TEST(kinematicsChain, KitchenSinkStructureAndLimits) {
  const Chain chain = test::kitchen_sink_chain();
  EXPECT_EQ(chain.num_joints(), 6);
  EXPECT_EQ(chain.joint_names(), (std::vector<std::string>{"j1", "j2", "j3", "j4", "j5", "j6"}));
  EXPECT_EQ(chain.joints()[1].type, JointType::kPrismatic);
  EXPECT_EQ(chain.joints()[2].type, JointType::kContinuous);
  EXPECT_NEAR(chain.joints()[1].axis.norm(), 1.0, 1e-15);
  EXPECT_TRUE(chain.joints()[1].axis.isApprox(Eigen::Vector3d(1, 1, 0).normalized(), 1e-15));
  EXPECT_TRUE(chain.joints()[4].axis.isApprox(Eigen::Vector3d(0, 0, -1), 1e-15));
  EXPECT_EQ(chain.position_lower()[0], -2.5);
  EXPECT_EQ(chain.position_upper()[0], 2.0);
  EXPECT_EQ(chain.position_lower()[2], -kInf);
  EXPECT_EQ(chain.position_upper()[2], kInf);
  EXPECT_EQ(chain.velocity_limits()[2], 3.0);
  EXPECT_EQ(chain.velocity_limits()[0], 1.5);
  EXPECT_EQ(chain.acceleration_limits()[0], kInf);
  // Tip offset is the trailing fixed joint f3.
  EXPECT_TRUE(chain.tip_offset().translation().isApprox(Eigen::Vector3d(0, 0, 0.12), 1e-15));
}

TEST(kinematicsChain, KitchenSinkMatchesIndependentFk) {
  const Chain chain = test::kitchen_sink_chain();
  ChainData data(chain);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = test::random_q(chain, rng);
    compute_pose(chain, data, q);
    const auto ref = test::generic_fk<double>(chain, q);
    EXPECT_LT((data.position - ref.position).norm(), 1e-12);
    EXPECT_LT((data.rotation - ref.rotation).norm(), 1e-12);
    EXPECT_LT((data.axis - ref.rotation.col(2)).norm(), 1e-12);
  }
}

// Fully hand-built reference for the kitchen sink, from the spec table (no Chain data).
TEST(kinematicsChain, KitchenSinkMatchesSpecTable) {
  const auto specs = test::kitchen_sink_joints();
  const Chain chain = test::kitchen_sink_chain();
  std::mt19937 rng(11);
  const Eigen::VectorXd q = test::random_q(chain, rng);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  int k = 0;
  for (const auto& s : specs) {
    if (s.name == "side_joint") continue;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    origin.linear() = test::rpy_reference(s.rpy[0], s.rpy[1], s.rpy[2]);
    origin.translation() = Eigen::Vector3d(s.xyz[0], s.xyz[1], s.xyz[2]);
    t = t * origin;
    const Eigen::Vector3d axis = Eigen::Vector3d(s.axis[0], s.axis[1], s.axis[2]).normalized();
    if (s.type == "prismatic") {
      t.translate(q[k++] * axis);
    } else if (s.type != "fixed") {
      t.rotate(Eigen::AngleAxisd(q[k++], axis));
    }
  }
  t = t * transform_from_xyz_rpy(0.01, -0.02, 0.15, 0.2, -0.3, 0.4);
  const Eigen::Isometry3d got = tool_pose(chain, q);
  EXPECT_LT((got.translation() - t.translation()).norm(), 1e-12);
  EXPECT_LT((got.linear() - t.linear()).norm(), 1e-12);
}

TEST(kinematicsChain, PrismaticAlongNonUnitAxis) {
  const std::string urdf =
      make_urdf("slider", {{"slide", "prismatic", "base", "tip", {1, 0, 0}, {0, 0, 0}, {0, 0, 2}}});
  const Chain chain = Chain::from_urdf_string(urdf, "base", "tip");
  const Eigen::Isometry3d pose = tool_pose(chain, Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(1, 0, 0.5), 1e-15));
  EXPECT_TRUE(pose.linear().isIdentity(1e-15));
  ChainData data(chain);
  compute_jacobian(chain, data, Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_TRUE(data.jacobian.col(0).isApprox(
      (Eigen::Matrix<double, 6, 1>() << 0, 0, 1, 0, 0, 0).finished()));
  EXPECT_TRUE(data.dn_dq.col(0).isZero());
}

TEST(kinematicsChain, ContinuousJointAndTool) {
  const std::string urdf =
      make_urdf("wheel", {{"spin", "continuous", "base", "hub", {0, 0, 1}, {0, 0, 0}, {0, 0, 1}},
                          {"mount", "fixed", "hub", "tip", {0.5, 0, 0}, {0, 0, 0}, {0, 0, 0}}});
  Chain chain = Chain::from_urdf_string(urdf, "base", "tip");
  EXPECT_EQ(chain.position_lower()[0], -kInf);
  EXPECT_EQ(chain.position_upper()[0], kInf);
  // q = pi/2 moves the 0.5 m arm from +x to +y; a 10 cm tool along the tip's x axis.
  chain.set_tool(0.1, 0, 0, 0, 0, 0);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, std::numbers::pi / 2);
  const Eigen::Isometry3d pose = tool_pose(chain, q);
  EXPECT_LT((pose.translation() - Eigen::Vector3d(0, 0.6, 1)).norm(), 1e-15);
  // Tool rotated so that its z axis is the tip's x axis: n = R_tip x = +y.
  chain.set_tool(transform_from_xyz_rpy(0, 0, 0, 0, std::numbers::pi / 2, 0));
  ChainData data(chain);
  compute_jacobian(chain, data, q);
  EXPECT_LT((data.axis - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  // dn/dq = z x n = z x y = -x.
  EXPECT_LT((data.dn_dq.col(0) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);
  // Continuous joints wrap: q + 2 pi gives the same pose.
  EXPECT_TRUE(
      tool_pose(chain, q).isApprox(tool_pose(chain, q.array() + 2 * std::numbers::pi), 1e-14));
}

TEST(kinematicsChain, SubChainOfATreeAndFixedOnlyPrefix) {
  const std::string urdf = make_urdf("sink", test::kitchen_sink_joints());
  const Chain mid = Chain::from_urdf_string(urdf, "l2", "l5");
  EXPECT_EQ(mid.joint_names(), (std::vector<std::string>{"j3", "j4"}));
  const Chain side = Chain::from_urdf_string(urdf, "base", "side");
  EXPECT_EQ(side.joint_names(), (std::vector<std::string>{"j1", "j2", "side_joint"}));
}

TEST(kinematicsChain, AccelerationLimitsAndPanda) {
  Chain chain = panda_chain();
  EXPECT_EQ(chain.num_joints(), 7);
  EXPECT_DOUBLE_EQ(chain.acceleration_limits()[1], 7.5);
  EXPECT_THROW(chain.set_acceleration_limits(Eigen::VectorXd::Ones(3)), KinematicsError);
  Eigen::VectorXd bad = Eigen::VectorXd::Ones(7);
  bad[3] = -1;
  try {
    chain.set_acceleration_limits(bad);
    FAIL() << "expected KinematicsError";
  } catch (const KinematicsError& e) {
    EXPECT_THAT(e.what(), HasSubstr("panda_joint4"));
  }
}

// ---- bad inputs ------------------------------------------------------------------------

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const KinematicsError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("WRONG EXCEPTION TYPE: ") + e.what();
  }
  return "NO EXCEPTION";
}

const std::string kSink = make_urdf("sink", test::kitchen_sink_joints());

TEST(kinematicsErrors, MalformedXml) {
  const std::string msg = error_of([] {
    (void)Chain::from_urdf_string("<robot name=\"x\"><link name=\"a\"></robot", "a", "b");
  });
  EXPECT_THAT(msg, HasSubstr("malformed URDF"));
  EXPECT_THAT(error_of([] { (void)Chain::from_urdf_string("", "a", "b"); }),
              HasSubstr("malformed URDF"));
  EXPECT_THAT(error_of([] { (void)Chain::from_urdf_string("not xml at all", "a", "b"); }),
              HasSubstr("malformed URDF"));
}

// The text checks before TinyXML (kinematics/src/urdf_precheck.cpp): a nesting depth no
// markup can hide, UTF-8 that TinyXML can read without running past the buffer.
TEST(kinematicsErrors, NestingDepthCannotBeHidden) {
  const std::string sink = make_urdf("sink", test::kitchen_sink_joints());
  const auto nested = [](int depth, const std::string& between) {
    std::string s = "<robot name=\"deep\">";
    for (int i = 0; i < depth; ++i) s += "<a>" + between;
    for (int i = 0; i < depth; ++i) s += "</a>";
    return s + "</robot>";
  };
  // 99 levels inside <robot>: the limit is 100 elements deep, so this one is read.
  EXPECT_THAT(error_of([&] { (void)Chain::from_urdf_string(nested(99, ""), "a", "b"); }),
              Not(HasSubstr("nested deeper")));
  EXPECT_THAT(error_of([&] { (void)Chain::from_urdf_string(nested(100, ""), "a", "b"); }),
              HasSubstr("elements nested deeper than 100 levels"));
  // End tags inside a comment, a CDATA section, a quoted attribute value or a
  // declaration's value do not close anything for TinyXML, so they lower nothing here.
  for (const std::string& hidden :
       {std::string("<!-- </a></a> -->"), std::string("<![CDATA[</a></a>]]>"),
        std::string("<b c=\"</a></a>\"/>"), std::string("<?xml v='></a></a>'?>")}) {
    EXPECT_THAT(error_of([&] { (void)Chain::from_urdf_string(nested(150, hidden), "a", "b"); }),
                HasSubstr("elements nested deeper than 100 levels"))
        << hidden;
  }
  // Empty elements nest nothing: the kitchen sink has hundreds of siblings.
  EXPECT_NO_THROW((void)Chain::from_urdf_string(sink, "base", "flange"));
}

TEST(kinematicsErrors, TextMustBeUtf8WithoutControlCharacters) {
  std::string sink = make_urdf("sink", test::kitchen_sink_joints());
  // Multi-byte characters are fine in names (two- and three-byte sequences).
  const std::string named =
      std::regex_replace(sink, std::regex("\"sink\""), "\"Gel\xC3\xA4nk\xE2\x82\xAC\"");
  EXPECT_EQ(Chain::from_urdf_string(named, "base", "flange").robot_name(),
            "Gel\xC3\xA4nk\xE2\x82\xAC");
  for (const auto& [bad, what] : std::vector<std::pair<std::string, std::string>>{
           {"\xD1", "byte 0xD1"},          // a lead byte with no continuation
           {"\xE2\x82", "byte 0xE2"},      // a three-byte sequence cut short
           {"\xC0\xAF", "byte 0xC0"},      // an overlong '/'
           {"\xED\xA0\x80", "byte 0xED"},  // a UTF-16 surrogate
           {"\x01", "control character 0x01"}}) {
    const std::string text = sink + "<!-- " + bad + " -->";
    EXPECT_THAT(error_of([&] { (void)Chain::from_urdf_string(text, "base", "flange"); }),
                HasSubstr(what));
  }
}

TEST(kinematicsErrors, MissingFile) {
  EXPECT_THAT(error_of([] { (void)Chain::from_urdf_file("/nonexistent/robot.urdf", "a", "b"); }),
              HasSubstr("/nonexistent/robot.urdf"));
}

TEST(kinematicsErrors, UnknownLinks) {
  EXPECT_THAT(error_of([] { (void)Chain::from_urdf_string(kSink, "nolink", "flange"); }),
              HasSubstr("unknown link 'nolink'"));
  EXPECT_THAT(error_of([] { (void)Chain::from_urdf_string(kSink, "base", "ghost"); }),
              AllOf(HasSubstr("unknown link 'ghost'"), HasSubstr("its links: "), HasSubstr("base"),
                    HasSubstr("flange")));
}

TEST(kinematicsErrors, NoPathOrBranchingPath) {
  // Tip in another branch than the base.
  std::string msg = error_of([] { (void)Chain::from_urdf_string(kSink, "side", "flange"); });
  EXPECT_THAT(msg, HasSubstr("no path from base 'side' to tip 'flange'"));
  // Base below the tip.
  msg = error_of([] { (void)Chain::from_urdf_string(kSink, "flange", "base"); });
  EXPECT_THAT(msg, HasSubstr("no path from base 'flange' to tip 'base'"));
  // Siblings: l4 branch vs side branch, common ancestor l3.
  msg = error_of([] { (void)Chain::from_urdf_string(kSink, "l4", "side"); });
  EXPECT_THAT(msg, HasSubstr("no path from base 'l4' to tip 'side'"));
  // Only fixed joints.
  msg = error_of([] { (void)Chain::from_urdf_string(kSink, "tip", "flange"); });
  EXPECT_THAT(msg, HasSubstr("no moving joint"));
}

TEST(kinematicsErrors, ZeroAxis) {
  const std::string urdf = make_urdf(
      "z", {{"good", "revolute", "base", "l1", {0, 0, 0}, {0, 0, 0}, {0, 0, 1}},
            {"null_axis_joint", "revolute", "l1", "tip", {0, 0, 0}, {0, 0, 0}, {0, 0, 0}}});
  const std::string msg = error_of([&] { (void)Chain::from_urdf_string(urdf, "base", "tip"); });
  EXPECT_THAT(msg, HasSubstr("null_axis_joint"));
  EXPECT_THAT(msg, HasSubstr("zero"));
}

// An axis whose |axis|^2 overflows (it normalised to zero, a rotation about z) and an
// origin beyond 1e3 m (two 1e308 origins made fk print null).
TEST(kinematicsErrors, HugeAxisAndOrigin) {
  std::string urdf = make_urdf(
      "h", {{"good", "revolute", "base", "l1", {0, 0, 0}, {0, 0, 0}, {0, 0, 1}},
            {"huge_axis_joint", "revolute", "l1", "tip", {0, 0, 0}, {0, 0, 0}, {1e200, 0, 1e200}}});
  std::string msg = error_of([&] { (void)Chain::from_urdf_string(urdf, "base", "tip"); });
  EXPECT_THAT(msg, HasSubstr("joint 'huge_axis_joint' has an <axis> too large to normalise"));
  urdf =
      make_urdf("h", {{"good", "revolute", "base", "l1", {0, 0, 0}, {0, 0, 0}, {0, 0, 1}},
                      {"far_joint", "revolute", "l1", "tip", {0, 1e308, 0}, {0, 0, 0}, {0, 0, 1}}});
  msg = error_of([&] { (void)Chain::from_urdf_string(urdf, "base", "tip"); });
  EXPECT_THAT(msg, HasSubstr("joint 'far_joint' has an <origin> xyz"));
  EXPECT_THAT(msg, HasSubstr("beyond the limit of 1000 m"));
}

TEST(kinematicsErrors, NanOrigin) {
  for (const char* bad : {"nan", "inf", "1e999"}) {
    std::string urdf = make_urdf(
        "n", {{"good", "revolute", "base", "l1", {0, 0, 0}, {0, 0, 0}, {0, 0, 1}},
              {"nan_origin_joint", "revolute", "l1", "tip", {0, 0, 0.5}, {0, 0, 0}, {0, 0, 1}}});
    const std::string needle = "xyz=\"0 0 0.5\"";
    urdf.replace(urdf.find(needle), needle.size(), std::string("xyz=\"0 ") + bad + " 0.5\"");
    const std::string msg = error_of([&] { (void)Chain::from_urdf_string(urdf, "base", "tip"); });
    EXPECT_THAT(msg, HasSubstr("nan_origin_joint")) << "origin component " << bad;
  }
}

TEST(kinematicsErrors, UnsupportedJointType) {
  const std::string urdf =
      "<robot name=\"f\"><link name=\"base\"/><link name=\"tip\"/>"
      "<joint name=\"free_joint\" type=\"floating\"><parent link=\"base\"/>"
      "<child link=\"tip\"/></joint></robot>";
  EXPECT_THAT(error_of([&] { (void)Chain::from_urdf_string(urdf, "base", "tip"); }),
              HasSubstr("free_joint"));
}

TEST(kinematicsErrors, BadJointVectors) {
  const Chain chain = panda_chain();
  ChainData data(chain);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  EXPECT_THAT(error_of([&] { compute_pose(chain, data, Eigen::VectorXd::Zero(6)); }),
              HasSubstr("expected 7 joint positions q, got 6"));
  q[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(error_of([&] { compute_jacobian(chain, data, q); }), HasSubstr("panda_joint5"));
  q[4] = 0;
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(7);
  qd[6] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(error_of([&] { compute_second_order(chain, data, q, qd); }),
              HasSubstr("panda_joint7"));
  EXPECT_THAT(error_of([&] { compute_second_order(chain, data, q, Eigen::VectorXd::Zero(8)); }),
              HasSubstr("expected 7 joint velocities qd, got 8"));
  // Data made for another chain.
  const Chain other = test::kitchen_sink_chain();
  EXPECT_THAT(error_of([&] { compute_pose(other, data, Eigen::VectorXd::Zero(6)); }),
              HasSubstr("ChainData"));
}

TEST(kinematicsErrors, BadTool) {
  Chain chain = panda_chain();
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(error_of([&] { chain.set_tool(bad); }), HasSubstr("tool"));
  bad = Eigen::Isometry3d::Identity();
  bad.linear() *= 2.0;
  EXPECT_THAT(error_of([&] { chain.set_tool(bad); }), HasSubstr("tool"));
}

}  // namespace
}  // namespace ppfc::kinematics
