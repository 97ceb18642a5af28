// `ppfc fk`: runs the built program and checks its JSON and its error reporting.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "kinematics_test_util.hpp"
#include "ppfc/kinematics/kinematics.hpp"
#include "scratch_dir.hpp"

namespace ppfc::kinematics {
namespace {

using ::testing::HasSubstr;

struct CliRun {
  int status = -1;
  std::string output;
};

// Runs `ppfc <args>`; with merge_stderr the output holds both streams.
CliRun run_ppfc(const std::string& args, bool merge_stderr) {
  const std::string cmd =
      std::string("'") + PPFC_CLI_PATH + "' " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  CliRun run;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return run;
  char buffer[4096];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) run.output.append(buffer, got);
  const int raw = pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return run;
}

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  const auto path =
      ::ppfc::testing::scratch_dir() / ("ppfc_kin_cli_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path;
}

TEST(kinematicsCli, EmbeddedPandaJson) {
  const CliRun run = run_ppfc("fk --q 0.1,-0.2,0.3,-1.5,0.2,1.6,0.4", false);
  ASSERT_EQ(run.status, 0) << run.output;
  const auto json = nlohmann::json::parse(run.output);
  for (const char* key : {"joints", "position", "rotation", "axis", "jacobian"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  ASSERT_EQ(json["joints"].size(), 7u);
  EXPECT_EQ(json["joints"][0], "panda_joint1");
  ASSERT_EQ(json["position"].size(), 3u);
  ASSERT_EQ(json["rotation"].size(), 3u);
  ASSERT_EQ(json["rotation"][0].size(), 3u);
  ASSERT_EQ(json["axis"].size(), 3u);
  ASSERT_EQ(json["jacobian"].size(), 6u);
  ASSERT_EQ(json["jacobian"][5].size(), 7u);

  // Same numbers as the library.
  const Chain chain = panda_chain();
  ChainData data(chain);
  Eigen::VectorXd q(7);
  q << 0.1, -0.2, 0.3, -1.5, 0.2, 1.6, 0.4;
  compute_jacobian(chain, data, q);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(json["position"][static_cast<std::size_t>(i)].get<double>(), data.position[i],
                1e-12);
    EXPECT_NEAR(json["axis"][static_cast<std::size_t>(i)].get<double>(), data.axis[i], 1e-12);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(
          json["rotation"][static_cast<std::size_t>(i)][static_cast<std::size_t>(c)].get<double>(),
          data.rotation(i, c), 1e-12);
    }
  }
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 7; ++c)
      EXPECT_NEAR(
          json["jacobian"][static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>(),
          data.jacobian(r, c), 1e-12);
}

TEST(kinematicsCli, UrdfFileWithTool) {
  const auto file = temp_file("sink.urdf", test::make_urdf("sink", test::kitchen_sink_joints()));
  const CliRun run = run_ppfc("fk --urdf '" + file.string() +
                                  "' --base base --tip flange --tool 0.01 -0.02 0.15 0.2 -0.3 0.4 "
                                  "--q=0.1,0.2,-0.3,0.4,0.05,-0.6",
                              false);
  std::filesystem::remove(file);
  ASSERT_EQ(run.status, 0) << run.output;
  const auto json = nlohmann::json::parse(run.output);
  EXPECT_EQ(json["joints"], (nlohmann::json{"j1", "j2", "j3", "j4", "j5", "j6"}));
  const Chain chain = test::kitchen_sink_chain();  // same tool
  Eigen::VectorXd q(6);
  q << 0.1, 0.2, -0.3, 0.4, 0.05, -0.6;
  const Eigen::Isometry3d pose = tool_pose(chain, q);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(json["position"][static_cast<std::size_t>(i)].get<double>(), pose.translation()[i],
                1e-12);
    EXPECT_NEAR(json["axis"][static_cast<std::size_t>(i)].get<double>(), pose.linear()(i, 2),
                1e-12);
  }
}

TEST(kinematicsCli, MissingFile) {
  const CliRun run = run_ppfc("fk --urdf /nonexistent/robot.urdf --base a --tip b --q 0", true);
  EXPECT_NE(run.status, 0);
  EXPECT_THAT(run.output, HasSubstr("/nonexistent/robot.urdf"));
}

TEST(kinematicsCli, MalformedFile) {
  const auto file = temp_file("bad.urdf", "<robot name=\"x\"><link name=\"a\"></robot");
  const CliRun run = run_ppfc("fk --urdf '" + file.string() + "' --base a --tip b --q 0", true);
  std::filesystem::remove(file);
  EXPECT_NE(run.status, 0);
  EXPECT_THAT(run.output, HasSubstr("malformed URDF"));
  EXPECT_THAT(run.output, HasSubstr("ppfc fk: error:"));
}

TEST(kinematicsCli, UnknownLink) {
  const CliRun run = run_ppfc("fk --tip panda_hand_tcp --q 0,0,0,-1,0,1,0", true);
  EXPECT_NE(run.status, 0);
  EXPECT_THAT(run.output, HasSubstr("unknown link 'panda_hand_tcp'"));
  // The chain's links are listed, so the user sees the right spelling.
  EXPECT_THAT(run.output, HasSubstr("its links: panda_link0, panda_link1"));
  EXPECT_THAT(run.output, HasSubstr("panda_link8"));
}

TEST(kinematicsCli, Version) {
  const CliRun run = run_ppfc("--version", true);
  EXPECT_EQ(run.status, 0);
  EXPECT_THAT(run.output, HasSubstr("ppfc 0."));
}

TEST(kinematicsCli, WrongJointCount) {
  const CliRun run = run_ppfc("fk --q 0,0,0", true);
  EXPECT_NE(run.status, 0);
  EXPECT_THAT(run.output, HasSubstr("3 values"));
  EXPECT_THAT(run.output, HasSubstr("7 joints"));
}

TEST(kinematicsCli, HelpMentionsEmbeddedPanda) {
  const CliRun run = run_ppfc("fk --help", true);
  EXPECT_EQ(run.status, 0);
  EXPECT_THAT(run.output, HasSubstr("embedded Franka Emika Panda"));
}

}  // namespace
}  // namespace ppfc::kinematics
