// The ppfc simulate command: outputs on a short run, and a clear error for a bad file.
#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "scratch_dir.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Run = ppfc_test::CliRun;
Run run(const std::string& args) {
  return ppfc_test::run_cli(args);
}

TEST(SimulateCli, WritesLogSummaryScenarioPathAndPlots) {
  const auto dir = ::ppfc::testing::scratch_dir() / "ppfc_simulate_cli_test";
  std::filesystem::remove_all(dir);
  const auto r = run("simulate --duration 1.5 --quiet --out " + dir.string());
  // A 1.5 s run does not complete the path: exit status 3, but every file is written.
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("lateral error [mm]"), std::string::npos) << r.output;
  for (const char* f : {"log.csv", "summary.json", "scenario.json", "path.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  std::ifstream log(dir / "log.csv");
  std::string header;
  std::getline(log, header);
  EXPECT_NE(header.find("lateral_error"), std::string::npos);
  int lines = 0;
  for (std::string line; std::getline(log, line);) ++lines;
  EXPECT_EQ(lines, 151);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_NE(e.path().extension(), ".partial") << "half-written file left: " << e.path();
  }
  std::filesystem::remove_all(dir);
}

// A run that ends short of the path end says how and exits with status 3.
TEST(SimulateCli, SafeStopIsNamedAndNotASuccess) {
  const auto dir = ::ppfc::testing::scratch_dir() / "ppfc_simulate_cli_safe_stop";
  const auto r = run("simulate --quiet --no-timing --scenario " + std::string(PPFC_SOURCE_DIR) +
                     "/scenarios/limit_binding.json --out " + dir.string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("NOT completed: stalled_at_limit"), std::string::npos) << r.output;
  std::ifstream f(dir / "summary.json");
  std::ostringstream text;
  text << f.rdbuf();
  const std::string summary = text.str();
  EXPECT_NE(summary.find("\"outcome\": \"stalled_at_limit\""), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(SimulateCli, BadScenarioFileIsAClearError) {
  const auto file = ::ppfc::testing::scratch_dir() / "ppfc_bad_scenario.json";
  {
    std::ofstream out(file);
    out << R"({"ocp": {"hp": -3}})";
  }
  const auto r = run("simulate --quiet --scenario " + file.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("ocp.hp"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
  std::filesystem::remove(file);
}

// A first run with no JSON (issue 16): another arm, its links and tool, and a CSV
// circle; the surface is the plane fitted to the path, checked here from the CSV itself.
TEST(SimulateCli, RobotToolAndPathFromFlagsAlone) {
  const auto dir = ::ppfc::testing::scratch_dir() / "ppfc_simulate_flags_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto csv = dir / "circle.csv";
  // 20 mm circle 0.8 mm (the default layer height h_d) above a plate at z = 0.30 m in
  // front of the UR5e, the tool pointing down.
  const Eigen::Vector3d centre(-0.45, -0.13, 0.30);
  constexpr double kH = 0.0008;
  {
    std::ofstream out(csv);
    out.precision(17);
    out << "x,y,z,nx,ny,nz\n";
    for (int i = 0; i <= 120; ++i) {
      const double a = 2.0 * std::numbers::pi * i / 120;
      out << centre.x() + 0.01 * std::cos(a) << "," << centre.y() + 0.01 * std::sin(a) << ","
          << centre.z() + kH << ",0,0,-1\n";
    }
  }
  const auto out = dir / "run";
  const auto r = run("simulate --quiet --no-timing --urdf " + std::string(PPFC_SOURCE_DIR) +
                     "/robots/ur5e.urdf --base base_link --tip tool0 --tool 0,0,0.1,0,0,0 --path " +
                     csv.string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("no --surface: printing on the plane"), std::string::npos) << r.output;
  // Neither the scenario nor robots/ur5e.urdf gives acceleration limits: every joint named.
  EXPECT_NE(r.output.find("no acceleration limit for joint(s) shoulder_pan, shoulder_lift, "),
            std::string::npos)
      << r.output;
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_TRUE(summary.at("completed").get<bool>()) << summary.dump(1);
  EXPECT_LE(summary.at("lateral_error_mm").at("rms").get<double>(), 0.01);
  EXPECT_EQ(summary.at("joint_limit_violations").get<int>(), 0);
  const nlohmann::json scenario = nlohmann::json::parse(std::ifstream(out / "scenario.json"));
  EXPECT_NE(scenario.at("robot").at("urdf").get<std::string>().find("ur5e.urdf"),
            std::string::npos);
  EXPECT_EQ(scenario.at("robot").at("tip_link"), "tool0");
  EXPECT_DOUBLE_EQ(scenario.at("robot").at("tool").at("z").get<double>(), 0.1);
  EXPECT_EQ(scenario.at("surface").at("shape"), "plane");
  // The plate under the circle: the mean of p + h_d n_d over the CSV's 121 rows (the
  // first and last coincide, so the mean lies 1/121 of the radius off the centre in x).
  const auto origin = scenario.at("surface").at("plane").at("origin").get<std::vector<double>>();
  EXPECT_NEAR(origin[0], centre.x() + 0.01 / 121, 1e-12);
  EXPECT_NEAR(origin[1], centre.y(), 1e-12);
  EXPECT_NEAR(origin[2], centre.z(), 1e-12);
  const auto normal = scenario.at("surface").at("plane").at("normal").get<std::vector<double>>();
  EXPECT_NEAR(normal[2], 1.0, 1e-12);
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

TEST(OcpEvalCli, PrintsTermsTotalGradientSegmentsAndPositions) {
  const auto r =
      run("ocp eval --problem " + std::string(PPFC_SOURCE_DIR) + "/scenarios/ocp_problem.json");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* key : {"\"terms\"", "\"lateral_error\"", "\"total\"", "\"gradient\"",
                          "\"segments\"", "\"tool_positions\""}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  }
}

TEST(OcpEvalCli, DerivativeCheckPassesOnTheExample) {
  const auto r =
      run("ocp check --problem " + std::string(PPFC_SOURCE_DIR) + "/scenarios/ocp_problem.json");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("derivative check passed"), std::string::npos) << r.output;
}

TEST(OcpEvalCli, WrongStateSizeNamesTheKey) {
  const auto file = ::ppfc::testing::scratch_dir() / "ppfc_bad_ocp_problem.json";
  {
    std::ofstream out(file);
    out << R"({"state": {"q": [0, 0, 0]}})";
  }
  const auto r = run("ocp eval --problem " + file.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("state.q"), std::string::npos) << r.output;
  std::filesystem::remove(file);
}

}  // namespace

// `campaign --save-scenarios all` writes every run's scenario, and a run replayed from its
// file with `simulate` gives the campaign's own row (periods, lateral maximum): run i
// depends only on the seed and i. Faults on, so the replay includes their windows.
TEST(CampaignCli, EverySavedScenarioReplaysToItsCampaignRow) {
  const auto dir = ::ppfc::testing::scratch_dir() / "ppfc_campaign_cli_saved";
  std::filesystem::remove_all(dir);
  const auto c =
      run("campaign --runs 2 --seed 7 --quiet --save-scenarios all --out " + dir.string());
  ASSERT_EQ(c.status, 0) << c.output;
  std::ifstream csv(dir / "campaign.csv");
  std::string header, line;
  std::getline(csv, header);
  const auto column = [&](const std::string& name) {
    std::stringstream h(header);
    int k = 0;
    for (std::string cell; std::getline(h, cell, ','); ++k) {
      if (cell == name) return k;
    }
    return -1;
  };
  const int periods_col = column("periods"), lateral_col = column("lateral_max_mm");
  ASSERT_GE(periods_col, 0);
  ASSERT_GE(lateral_col, 0);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(std::getline(csv, line));
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    const auto file = dir / ("run-" + std::to_string(i) + ".json");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    const auto replay = dir / ("replay-" + std::to_string(i));
    const auto r = run("simulate --quiet --no-timing --scenario " + file.string() + " --out " +
                       replay.string());
    std::ifstream s(replay / "summary.json");
    ASSERT_TRUE(s.good()) << r.output;
    const auto summary = nlohmann::json::parse(s);
    EXPECT_EQ(summary["periods"].get<long>(), std::stol(cells.at(periods_col))) << "run " << i;
    EXPECT_NEAR(summary["lateral_error_mm"]["max"].get<double>(), std::stod(cells.at(lateral_col)),
                1e-6)
        << "run " << i;
  }
  // The default writes only the failed runs' scenarios: none failed here.
  std::filesystem::remove_all(dir);
  ASSERT_EQ(run("campaign --runs 2 --seed 7 --quiet --out " + dir.string()).status, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "run-0.json"));
  std::filesystem::remove_all(dir);
}
