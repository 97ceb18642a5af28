// The default scenario under real-time iterations (controller.mode rti): one prepared SQP
// iteration per period completes the path within 10 % of the converged mode's figures,
// and the summary reports the feedback latency apart from the preparation.
#include <gtest/gtest.h>

#include <iostream>

#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using namespace ppfc;

void expect_within(double rti, double converged, const char* what) {
  EXPECT_LE(std::abs(rti - converged), 0.1 * std::abs(converged))
      << what << ": rti " << rti << ", converged " << converged;
}

TEST(RealTimeIterations, DefaultScenarioCompletesWithinTenPercentOfTheConvergedFigures) {
  auto sc = sim::default_scenario();
  ASSERT_EQ(sc.controller.mode, control::SolveMode::kConverged);  // the default
  sim::RunOptions o;
  o.solver = "gpsqp";
  const auto converged = sim::ClosedLoop(sc, o).run();
  sc.controller.mode = control::SolveMode::kRealTime;
  const auto rti = sim::ClosedLoop(sc, o).run();
  ASSERT_TRUE(converged.completed);
  EXPECT_TRUE(rti.completed) << rti.outcome << ": " << rti.outcome_detail;
  EXPECT_EQ(rti.solver_failures, 0);
  EXPECT_EQ(rti.joint_limit_violations, 0);
  EXPECT_EQ(rti.iterations.max_abs, 1.0);  // one SQP iteration per period
  EXPECT_GT(converged.iterations.max_abs, 1.0);
  expect_within(rti.lateral_error_mm.rms, converged.lateral_error_mm.rms, "lateral RMS");
  expect_within(rti.axis_error_deg.rms, converged.axis_error_deg.rms, "axis RMS");
  expect_within(rti.height_error_mm.rms, converged.height_error_mm.rms, "height RMS");
  expect_within(rti.tool_speed_mm_s.mean, converged.tool_speed_mm_s.mean, "tool speed mean");
  expect_within(rti.tool_speed_error_mm_s.rms, converged.tool_speed_error_mm_s.rms,
                "tool speed error RMS");
  EXPECT_EQ(rti.controller_mode, "rti");
  EXPECT_EQ(rti.preparation_time_ms.count, rti.solve_time_ms.count);
  EXPECT_GT(rti.preparation_time_ms.median, 0.0);
  const std::string table = sim::summary_table(rti);
  EXPECT_NE(table.find("RTI feedback latency [ms]: median"), std::string::npos) << table;
  EXPECT_NE(table.find("RTI preparation [ms]: median"), std::string::npos) << table;
  std::cout << table;
}

TEST(RealTimeIterations, TheScenarioKeyIsReadWrittenAndChecked) {
  auto sc = sim::default_scenario();
  sc.controller.mode = control::SolveMode::kRealTime;
  const auto back = sim::parse_scenario(sim::to_json(sc), "rti");
  EXPECT_EQ(back.controller.mode, control::SolveMode::kRealTime);
  auto json = sim::to_json(sim::default_scenario());
  const auto at = json.find("\"mode\": \"converged\"");
  ASSERT_NE(at, std::string::npos) << json;
  json.replace(at, 19, "\"mode\": \"fast\"");
  try {
    (void)sim::parse_scenario(json, "bad");
    FAIL() << "an unknown mode was accepted";
  } catch (const sim::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.mode"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("known: converged, rti"), std::string::npos) << e.what();
  }
  sc.solver.name = "ipopt";
  sc.solver.backend.clear();
  try {
    (void)sim::parse_scenario(sim::to_json(sc), "ipopt");
    FAIL() << "rti with ipopt was accepted";
  } catch (const sim::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("real-time iterations"), std::string::npos) << e.what();
  }
}

}  // namespace
