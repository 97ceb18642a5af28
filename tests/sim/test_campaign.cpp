// Randomised campaigns (sim/campaign.hpp) and what the first ones found: the letter's
// segment switching stalls at corners turning by more than 90 degrees, and the speed
// ramp reached the path end only in the limit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <iostream>

#include "ppfc/sim/campaign.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using namespace ppfc;

TEST(Campaign, RunIDependsOnlyOnTheSeedAndIndex) {
  sim::CampaignOptions o;
  o.seed = 5;
  sim::CampaignRun a, b, c;
  const auto s1 = sim::to_json(sim::random_scenario(o, 3, a));
  o.runs = 1000;  // the number of runs does not matter
  const auto s2 = sim::to_json(sim::random_scenario(o, 3, b));
  EXPECT_EQ(s1, s2);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_NE(sim::to_json(sim::random_scenario(o, 4, c)), s1);
  // The drawn scenario is a valid scenario file.
  EXPECT_EQ(sim::to_json(sim::parse_scenario(s1, "run-3.json")), s1);
  EXPECT_LE(a.translation_mm, o.max_translation_mm);
  EXPECT_LE(a.rotation_deg, o.max_rotation_deg);
}

// max_duration (the Python smoke campaigns): the runs end early, everything else drawn
// is the same, and run_campaign_run(i) is run i of run_campaign.
TEST(Campaign, MaxDurationShortensTheRunsWithoutChangingTheDraws) {
  sim::CampaignOptions o;
  o.seed = 9;
  o.runs = 2;
  o.faults = false;
  sim::CampaignRun full, short_run;
  nlohmann::json a = nlohmann::json::parse(sim::to_json(sim::random_scenario(o, 1, full)));
  o.max_duration = 0.3;
  nlohmann::json b = nlohmann::json::parse(sim::to_json(sim::random_scenario(o, 1, short_run)));
  EXPECT_DOUBLE_EQ(b["simulation"]["duration"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(b["simulation"]["settling_time"].get<double>(), 0.15);
  EXPECT_DOUBLE_EQ(a["simulation"]["duration"].get<double>(), 120.0);
  a.erase("simulation");
  b.erase("simulation");
  EXPECT_EQ(a, b);
  EXPECT_EQ(full.translation_mm, short_run.translation_mm);
  const auto runs = sim::run_campaign(o);
  ASSERT_EQ(runs.size(), 2u);
  const sim::CampaignRun one = sim::run_campaign_run(o, 1);
  EXPECT_EQ(sim::campaign_csv({runs[0], one}), sim::campaign_csv(runs));
  EXPECT_TRUE(one.started) << one.message;
  EXPECT_LE(one.summary.duration, 0.3 + 1e-9);
  EXPECT_EQ(one.summary.periods, 31);
}

// Limit-binding draws (issue 14): the pinned joint's band holds the start, the drawn
// scenario replays as a file (`ppfc simulate --scenario run-<i>.json`), and in closed
// loop the limits bind without a single violation, measured in the robot.
TEST(Campaign, LimitBindingRunsKeepEveryLimitWhileOneIsActive) {
  sim::CampaignOptions o;
  o.seed = 21;
  o.runs = 6;
  o.limit_binding_share = 1.0;
  o.faults = false;
  for (int i = 0; i < o.runs; ++i) {
    sim::CampaignRun drawn;
    const auto sc = sim::random_scenario(o, i, drawn);
    ASSERT_FALSE(drawn.limit_binding.empty()) << i;
    ASSERT_EQ(sc.simulation.start.mode, sim::StartMode::kExplicit) << i;
    for (Eigen::Index j = 0; j < sc.simulation.start.q.size(); ++j) {
      EXPECT_GT(sc.simulation.start.q[j], sc.robot.position_lower[static_cast<std::size_t>(j)]);
      EXPECT_LT(sc.simulation.start.q[j], sc.robot.position_upper[static_cast<std::size_t>(j)]);
    }
    const auto text = sim::to_json(sc);
    EXPECT_EQ(sim::to_json(sim::parse_scenario(text, "run.json")), text) << i;
  }
  const auto runs = sim::run_campaign(o);
  const auto s = sim::summarize(runs);
  EXPECT_EQ(s.binding_runs, o.runs);
  EXPECT_EQ(s.joint_limit_violations, 0);
  EXPECT_EQ(s.velocity_limit_violations, 0);
  EXPECT_EQ(s.acceleration_limit_violations, 0);
  EXPECT_GE(s.worst_joint_margin, 0.0);
  EXPECT_GE(s.limit_active_runs, o.runs / 2);
  for (const auto& r : runs) {
    EXPECT_TRUE(r.summary.completed || r.summary.outcome == "stalled_at_limit" ||
                r.summary.outcome == "left_path")
        << r.index << ": " << r.summary.outcome;
  }
}

// The letter's QP method on campaign run 1 of seed 1 (joint 7 pinned in a band of 45 mrad,
// sensor dropouts): gradient projection zig-zagged between the pinned joint's rows for
// the whole QP iteration cap (36000 QP iterations per period on average, 50 SQP
// iterations, 12 s for one period) until the primal method took over after five
// iterations (docs/gpsqp.md section 18). Now its closed loop is the active-set method's.
TEST(Campaign, GradientProjectionHandsOverWhereAJointIsPinned) {
  sim::CampaignOptions o;
  o.seed = 1;
  sim::CampaignRun drawn;
  auto sc = sim::random_scenario(o, 1, drawn);
  ASSERT_FALSE(drawn.limit_binding.empty());
  sim::RunOptions ro;
  ro.solver = "gpsqp";
  const auto active_set = sim::ClosedLoop(sc, ro).run();
  sc.solver.backend["qp_method"] = std::string("gradient_projection");
  const auto gp = sim::ClosedLoop(sc, ro).run();
  EXPECT_EQ(gp.outcome, active_set.outcome) << gp.outcome_detail;
  EXPECT_LE(gp.iterations.max_abs, active_set.iterations.max_abs + 2.0);
  EXPECT_LT(gp.solver_counters.at("qp_iterations"), 1000.0);  // mean per period
  EXPECT_GT(gp.solver_counters.at("cauchy_steps"), 1.0);      // still the letter's method
  EXPECT_NEAR(gp.lateral_error_mm.rms, active_set.lateral_error_mm.rms,
              1e-3 * active_set.lateral_error_mm.rms);
  EXPECT_NEAR(gp.tool_speed_mm_s.mean, active_set.tool_speed_mm_s.mean,
              1e-3 * active_set.tool_speed_mm_s.mean);
}

TEST(Campaign, SummaryCountsWhatTheRunsDid) {
  sim::CampaignOptions o;
  o.runs = 2;
  o.seed = 11;
  int calls = 0;
  const auto runs = sim::run_campaign(o, [&](const sim::CampaignRun&, int done, int total) {
    EXPECT_EQ(done, ++calls);
    EXPECT_EQ(total, 2);
  });
  ASSERT_EQ(runs.size(), 2u);
  const auto s = sim::summarize(runs);
  EXPECT_EQ(s.runs, 2);
  EXPECT_EQ(s.periods, runs[0].summary.periods + runs[1].summary.periods);
  EXPECT_EQ(s.joint_limit_violations, 0);
  EXPECT_EQ(s.nonfinite_commands, 0);
  EXPECT_GT(s.worst_joint_margin, 0.0);
  EXPECT_NE(sim::campaign_table(s, o).find("joint-limit violations  0"), std::string::npos);
  EXPECT_NE(sim::campaign_csv(runs).find("index,seed,surface"), std::string::npos);
}

TEST(Campaign, SharpCornerStallsWithTheLettersSwitchingNotWithTheBisector) {
  // Run 11 of seed 7: an ellipsoid rotated about z, whose raster turns by ~100 degrees.
  sim::CampaignOptions o;
  o.seed = 7;
  o.faults = false;
  sim::CampaignRun drawn;
  auto sc = sim::random_scenario(o, 11, drawn);
  sc.simulation.duration = 40.0;
  sim::RunOptions ro;
  ro.keep_records = false;
  sc.path.segment_switching = problems::SegmentSwitching::kBisector;
  const auto good = sim::ClosedLoop(sc, ro).run();
  EXPECT_TRUE(good.completed) << good.progress << " of " << good.path_length;
  EXPECT_LE(good.lateral_error_mm.max_abs, 0.05);
  // With the letter's rule this Release/GCC build stalls at 15.5 of 74 mm; the stall is
  // a fixed point of the closed loop whose existence depends on the last bits of the
  // arithmetic (a Clang sanitizer build passes the corner), so only safety is asserted.
  // The mechanism itself is tested exactly in tests/path (SegmentSwitching.*).
  sc.path.segment_switching = problems::SegmentSwitching::kEndPlane;
  const auto letter = sim::ClosedLoop(sc, ro).run();
  EXPECT_EQ(letter.joint_limit_violations, 0);
  std::cout << "letter's switching: " << (letter.completed ? "completed" : "stalled at ")
            << 1e3 * letter.progress << " of " << 1e3 * letter.path_length << " mm\n";
}

}  // namespace

// `ppfc campaign --scenario F`: the controller's settings come from F, every draw stays.
TEST(Campaign, SettingsFromAScenarioReplaceTheControllerNotTheDraws) {
  sim::CampaignOptions o;
  o.seed = 5;
  sim::CampaignRun a, b;
  const auto plain = nlohmann::json::parse(sim::to_json(sim::random_scenario(o, 3, a)));
  sim::Scenario settings = sim::default_scenario();
  settings.ocp.axis_term = problems::AxisTerm::kAlignment;  // the letter's form
  settings.ocp.hp = 6;
  settings.controller.held_drift = 1e-3;
  settings.solver.name = "ipopt";
  settings.solver.tolerance = 1e-7;
  o.settings_from = settings;
  o.solver_from_options = false;
  const auto with = nlohmann::json::parse(sim::to_json(sim::random_scenario(o, 3, b)));
  for (const char* drawn : {"surface", "path", "calibration", "sensor", "faults", "robot"}) {
    EXPECT_EQ(with[drawn], plain[drawn]) << drawn;
  }
  EXPECT_EQ(with["simulation"]["start"], plain["simulation"]["start"]);
  EXPECT_EQ(with["ocp"]["v_d"], plain["ocp"]["v_d"]);  // drawn
  EXPECT_EQ(with["ocp"]["hp"], 6);
  EXPECT_EQ(with["ocp"]["axis_term"], "axis_alignment");
  EXPECT_NE(plain["ocp"]["axis_term"], "axis_alignment");
  EXPECT_EQ(with["controller"]["held_drift"], 1e-3);
  EXPECT_EQ(with["solver"]["name"], "ipopt");
  EXPECT_EQ(with["solver"]["tolerance"], 1e-7);
  EXPECT_EQ(b.seed, a.seed);
  EXPECT_EQ(b.limit_binding, a.limit_binding);
  // --solver on the command line still names the backend.
  o.solver_from_options = true;
  o.solver = "gpsqp";
  sim::CampaignRun c;
  const auto named = nlohmann::json::parse(sim::to_json(sim::random_scenario(o, 3, c)));
  EXPECT_EQ(named["solver"]["name"], "gpsqp");
  EXPECT_EQ(named["solver"]["tolerance"], 1e-7);
}
