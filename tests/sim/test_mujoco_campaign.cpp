// Campaigns on the MuJoCo plant (issue 18, docs/simulation.md "Campaigns"): run i still
// depends on (seed, i) only, the plant is the only thing that changes, and each run's
// measurement noise is its own stream.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ppfc/sim/campaign.hpp"
#include "ppfc/sim/mujoco_plant.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using namespace ppfc;

sim::CampaignOptions mujoco_campaign() {
  sim::CampaignOptions o;
  o.seed = 3;
  o.runs = 2;
  o.faults = false;
  o.limit_binding_share = 0.0;
  o.max_duration = 1.5;
  o.plant.kind = sim::PlantKind::kMujoco;
  o.plants[sim::PlantKind::kMujoco] = sim::mujoco_plant_factory();
  return o;
}

TEST(MujocoCampaign, OnlyThePlantChangesAndEachRunHasItsOwnNoise) {
  sim::CampaignOptions o = mujoco_campaign();
  sim::CampaignRun a, b, k;
  nlohmann::json s0 = nlohmann::json::parse(sim::to_json(sim::random_scenario(o, 0, a)));
  const nlohmann::json s1 = nlohmann::json::parse(sim::to_json(sim::random_scenario(o, 1, b)));
  ASSERT_TRUE(s0.contains("plant"));
  EXPECT_EQ(s0["plant"]["kind"], "mujoco");
  EXPECT_NE(s0["plant"]["seed"], s1["plant"]["seed"]);
  // The same draws as on the kinematic plant (whose scenario has no plant section).
  sim::CampaignOptions kinematic = o;
  kinematic.plant = sim::PlantConfig{};
  const nlohmann::json sk =
      nlohmann::json::parse(sim::to_json(sim::random_scenario(kinematic, 0, k)));
  EXPECT_FALSE(sk.contains("plant"));
  s0.erase("plant");
  EXPECT_EQ(s0, sk);
  EXPECT_EQ(a.seed, k.seed);
}

TEST(MujocoCampaign, RunIIsRunIOfAnyCampaignAndRunsOnMujoco) {
  const sim::CampaignOptions o = mujoco_campaign();
  const auto runs = sim::run_campaign(o);
  ASSERT_EQ(runs.size(), 2u);
  const sim::CampaignRun again = sim::run_campaign_run(o, 1);
  EXPECT_EQ(sim::campaign_csv({runs[0], again}), sim::campaign_csv(runs));
  for (const auto& r : runs) {
    ASSERT_TRUE(r.started) << r.message;
    EXPECT_EQ(r.summary.plant, "mujoco");
    EXPECT_EQ(r.summary.periods, 151);
    // Torques were computed: the arm's gravity load is a share of the limits.
    EXPECT_GT(r.summary.plant_figures.max_torque_ratio, 0.05);
    EXPECT_EQ(r.summary.joint_limit_violations, 0);
  }
  const auto summary = sim::summarize(runs);
  EXPECT_GT(summary.worst_torque_ratio, 0.05);
  EXPECT_NE(sim::campaign_table(summary, o).find("plant mujoco"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(sim::campaign_json(summary, o))["plant"], "mujoco");
}

TEST(MujocoCampaign, WithoutTheFactoryEveryRunIsASetupFailureNamingThePlant) {
  sim::CampaignOptions o = mujoco_campaign();
  o.plants.clear();
  const sim::CampaignRun r = sim::run_campaign_run(o, 0);
  EXPECT_FALSE(r.started);
  EXPECT_EQ(r.failure, "setup");
  EXPECT_NE(r.message.find("plant.kind: \"mujoco\" is not available"), std::string::npos)
      << r.message;
}

}  // namespace
