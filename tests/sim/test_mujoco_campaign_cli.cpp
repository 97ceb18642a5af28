// `ppfc campaign --plant-from F` / `--plant mujoco` (docs/simulation.md "Campaigns"): the
// saved scenario of a run carries the plant section, and replaying it on its own gives
// the campaign's row; a bad plant file is refused naming the problem.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "scratch_dir.hpp"

namespace {

std::vector<std::string> csv_row(std::istream& in) {
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cells;
  std::stringstream row(line);
  for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
  return cells;
}

int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == name) return static_cast<int>(k);
  }
  return -1;
}

TEST(MujocoCampaignCli, TheSavedScenarioNamesThePlantAndReplaysToItsRow) {
  const auto dir = ::ppfc::testing::scratch_dir() / "ppfc_mujoco_campaign_cli";
  std::filesystem::remove_all(dir);
  const std::string payload =
      std::string(PPFC_SOURCE_DIR) + "/scenarios/mujoco_mismatch/payload.json";
  const auto c = ppfc_test::run_cli(
      "campaign --runs 1 --seed 7 --no-faults --limit-binding 0 "
      "--quiet --save-scenarios all --plant-from " +
      payload + " --out " + dir.string());
  ASSERT_EQ(c.status, 0) << c.output;
  EXPECT_NE(c.output.find("plant mujoco"), std::string::npos) << c.output;
  std::ifstream saved(dir / "run-0.json");
  ASSERT_TRUE(saved.good());
  const auto scenario = nlohmann::json::parse(saved);
  EXPECT_EQ(scenario["plant"]["kind"], "mujoco");
  EXPECT_EQ(scenario["plant"]["payload_mass"].get<double>(), 0.5);
  std::ifstream csv(dir / "campaign.csv");
  const auto header = csv_row(csv), row = csv_row(csv);
  const int periods = column(header, "periods"), lateral = column(header, "lateral_max_mm");
  ASSERT_GE(periods, 0);
  ASSERT_GE(lateral, 0);
  const auto replay = dir / "replay";
  const auto r = ppfc_test::run_cli("simulate --quiet --no-timing --scenario " +
                                    (dir / "run-0.json").string() + " --out " + replay.string());
  std::ifstream s(replay / "summary.json");
  ASSERT_TRUE(s.good()) << r.output;
  const auto summary = nlohmann::json::parse(s);
  EXPECT_EQ(summary["plant"]["kind"], "mujoco");
  EXPECT_EQ(summary["periods"].get<long>(), std::stol(row.at(periods)));
  EXPECT_NEAR(summary["lateral_error_mm"]["max"].get<double>(), std::stod(row.at(lateral)), 1e-6);
  std::filesystem::remove_all(dir);
}

TEST(MujocoCampaignCli, ABadPlantFileIsRefusedNamingTheKey) {
  const auto file = ::ppfc::testing::scratch_dir() / "ppfc_bad_plant.json";
  std::ofstream(file) << R"({"plant": {"kind": "mujoco", "latency_periods": -1}})";
  const auto c = ppfc_test::run_cli("campaign --runs 1 --quiet --plant-from " + file.string());
  EXPECT_EQ(c.status, 1) << c.output;
  EXPECT_NE(c.output.find("plant.latency_periods"), std::string::npos) << c.output;
  std::filesystem::remove(file);
}

}  // namespace
