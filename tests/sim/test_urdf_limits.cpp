// Acceleration and jerk limits from the URDF's extension attributes when the scenario
// gives none; the scenario's values win (docs/scenario.md "Acceleration and jerk limits
// from the URDF"). The URDF is the project's UR5e with ppfc:acceleration / ppfc:jerk
// written into each <limit> by the test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ppfc/sim/robot.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "scratch_dir.hpp"

namespace {

using namespace ppfc;

// robots/ur5e.urdf with joint i's <limit> given acceleration 5 + i and jerk 1000.
std::filesystem::path urdf_with_extension_limits() {
  std::ifstream in(PPFC_SOURCE_DIR "/robots/ur5e.urdf");
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  int joint = 0;
  for (std::size_t at = xml.find("<limit "); at != std::string::npos;
       at = xml.find("<limit ", at + 1)) {
    const std::string extra =
        "ppfc:acceleration=\"" + std::to_string(5 + joint++) + "\" ppfc:jerk=\"1000\" ";
    xml.insert(at + 7, extra);
  }
  EXPECT_EQ(joint, 6);
  // One file per test: ctest runs the cases of this file in parallel processes, and one
  // case's remove() raced the other's read (seen once in the ASan tree).
  const auto file =
      ::ppfc::testing::scratch_dir() /
      ("ppfc_test_urdf_limits_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".urdf");
  std::ofstream(file) << xml;
  return file;
}

sim::Scenario scenario(const std::filesystem::path& urdf, const std::string& extra_robot_keys) {
  return sim::parse_scenario("{\"robot\": {\"urdf\": \"" + urdf.string() +
                             "\", \"base_link\": \"base_link\", \"tip_link\": \"tool0\"" +
                             extra_robot_keys + "}}");
}

// The largest jerk ratio of a velocity step of 0.01 rad/s on every joint from rest
// (q'' = 10 rad/s^2 for one 1 ms sample, then 0: |q'''| = 1e4 rad/s^3).
double jerk_ratio_of_a_step(const sim::Scenario& s, const kinematics::Chain& chain) {
  sim::RobotSimulator robot(chain, Eigen::VectorXd::Zero(6), sim::make_robot_options(s));
  const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(6, 0.01);
  for (int k = 0; k < 3; ++k) robot.step(cmd, 1e-3);
  return robot.max_jerk_ratio();
}

TEST(UrdfLimits, UsedWhenTheScenarioGivesNone) {
  const auto urdf = urdf_with_extension_limits();
  const sim::Scenario s = scenario(urdf, "");
  EXPECT_TRUE(s.robot.acceleration_limits.empty());
  const kinematics::Chain chain = sim::make_chain(s);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(chain.acceleration_limits()[j], 5.0 + j) << j;
  EXPECT_NEAR(jerk_ratio_of_a_step(s, chain), 10.0, 1e-6);  // 1e4 against the URDF's 1000
  std::filesystem::remove(urdf);
}

TEST(UrdfLimits, TheScenarioWins) {
  const auto urdf = urdf_with_extension_limits();
  const sim::Scenario s = scenario(urdf,
                                   ", \"acceleration_limits\": [30, 31, 32, 33, 34, 35],"
                                   " \"jerk_limits\": [1e5, 1e5, 1e5, 1e5, 1e5, 1e5]");
  const kinematics::Chain chain = sim::make_chain(s);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(chain.acceleration_limits()[j], 30.0 + j) << j;
  EXPECT_NEAR(jerk_ratio_of_a_step(s, chain), 0.1, 1e-6);  // 1e4 against the scenario's 1e5
  std::filesystem::remove(urdf);
}

}  // namespace
