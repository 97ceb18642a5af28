// Faults in the loop (docs/simulation.md "Faults", issue 9): each injected fault keeps
// every joint limit, degrades as documented and is named in the log and the summary;
// and a run is bit-for-bit reproducible.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/faults.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using namespace ppfc;
using sim::FaultKind;
using sim::FaultWindow;

sim::Scenario short_scenario(double duration = 8.0) {
  auto sc = sim::default_scenario();
  sc.simulation.duration = duration;
  sc.simulation.settling_time = 2.0;
  return sc;
}

struct LoopRun {
  sim::RunSummary summary;
  std::vector<sim::PeriodRecord> records;
};

LoopRun run(const sim::Scenario& sc, const std::string& solver = "gpsqp") {
  sim::RunOptions o;
  o.solver = solver;
  sim::ClosedLoop loop(sc, o);
  LoopRun r;
  r.summary = loop.run();
  r.records = loop.records();
  return r;
}

// Records with t in [t0, t1).
std::vector<const sim::PeriodRecord*> during(const LoopRun& r, double t0, double t1) {
  std::vector<const sim::PeriodRecord*> out;
  for (const auto& rec : r.records) {
    if (rec.time >= t0 - 1e-9 && rec.time < t1 - 1e-9) out.push_back(&rec);
  }
  return out;
}

long mode_count(const sim::RunSummary& s, const char* mode) {
  const auto it = s.modes.find(mode);
  return it == s.modes.end() ? 0 : it->second;
}

void expect_safe(const LoopRun& r) {
  EXPECT_EQ(r.summary.joint_limit_violations, 0);
  EXPECT_GT(r.summary.min_joint_margin, 0.0);
  EXPECT_EQ(r.summary.nonfinite_commands, 0);
  for (const auto& rec : r.records) {
    ASSERT_TRUE(rec.q.allFinite() && rec.qd.allFinite()) << "t = " << rec.time;
    ASSERT_TRUE(std::isfinite(rec.normal_velocity)) << "t = " << rec.time;
  }
}

TEST(Faults, ShortSolverFailureReusesTheShiftedSolution) {
  auto sc = short_scenario();
  sc.faults = {{FaultKind::kSolverFailure, 3.0, 3.05, 0.0}};
  const LoopRun r = run(sc);
  expect_safe(r);
  EXPECT_EQ(r.summary.faults.at("solver_failure"), 5);
  EXPECT_EQ(mode_count(r.summary, "reuse"), 5);
  EXPECT_EQ(mode_count(r.summary, "decelerate"), 0);
  EXPECT_EQ(r.summary.solver_failures, 5);
  for (const auto* rec : during(r, 3.0, 3.05)) {
    EXPECT_EQ(rec->mode, control::ControlMode::kReuse);
    EXPECT_EQ(rec->fault, "solver_failure");
    EXPECT_NE(rec->event.find("reusing the shifted previous solution"), std::string::npos)
        << rec->event;
  }
  // The degraded periods barely show in the accuracy.
  EXPECT_LE(r.summary.lateral_error_mm.max_abs, 0.05);
  for (const auto* rec : during(r, 3.05, 8.0)) EXPECT_EQ(rec->mode, control::ControlMode::kNormal);
}

TEST(Faults, LongSolverFailureDeceleratesToRestThenRecovers) {
  auto sc = short_scenario(10.0);
  sc.faults = {{FaultKind::kSolverFailure, 3.0, 5.0, 0.0}};
  const LoopRun r = run(sc);
  expect_safe(r);
  const int hp = sc.ocp.hp;
  EXPECT_EQ(mode_count(r.summary, "reuse"), hp - 1);
  EXPECT_EQ(mode_count(r.summary, "decelerate"), 200 - (hp - 1));
  const auto window = during(r, 3.0, 5.0);
  ASSERT_EQ(window.size(), 200u);
  EXPECT_NE(window.back()->event.find("decelerating"), std::string::npos) << window.back()->event;
  // At rest before the window ends (except for the external controller's normal motion).
  EXPECT_LT(std::abs(window.back()->tool_speed), 1e-4);
  // Back to normal right after, and moving along the path again.
  const auto after = during(r, 5.0, 10.0);
  ASSERT_FALSE(after.empty());
  EXPECT_EQ(after.front()->mode, control::ControlMode::kNormal);
  EXPECT_GT(after.back()->arc_length, window.back()->arc_length + 0.015);
}

TEST(Faults, BudgetOverrunIsLateAgainstTheDeadlineAndUsableWithout) {
  auto sc = short_scenario();
  sc.faults = {{FaultKind::kBudgetOverrun, 3.0, 3.05, 0.0}};
  {
    const LoopRun r = run(sc);  // no deadline: the solver's best iterate is used
    expect_safe(r);
    EXPECT_EQ(r.summary.late_solves, 0);
    for (const auto* rec : during(r, 3.0, 3.05)) {
      EXPECT_EQ(rec->mode, control::ControlMode::kNormal);
      EXPECT_EQ(rec->solve_status, "time_budget");
      EXPECT_NE(rec->event.find("solve stopped early (time_budget)"), std::string::npos);
    }
  }
  // A deadline far above any real solve time (even under a sanitizer on a loaded
  // machine), so that only the injected overruns are late.
  sc.controller.solve_deadline = 0.5;
  sc.faults.front().magnitude = 1.0;
  const LoopRun r = run(sc);
  expect_safe(r);
  EXPECT_EQ(r.summary.late_solves, 5);
  EXPECT_EQ(mode_count(r.summary, "reuse"), 5);
  for (const auto* rec : during(r, 3.0, 3.05)) {
    EXPECT_EQ(rec->mode, control::ControlMode::kReuse);
    EXPECT_EQ(rec->fault, "budget_overrun");
    EXPECT_NE(rec->event.find("solve late (1e+03 ms > deadline 500 ms)"), std::string::npos)
        << rec->event;
  }
}

// controller.deadline_clock: injected. A deadline no real solve can meet (1 ns): on
// the wall clock every solve is late and the run degrades to a stop; on the injected
// clock only the overrun window is late and the run is the same as without a deadline
// elsewhere, whatever the machine's load (the campaign's setting).
TEST(Faults, TheInjectedDeadlineClockChargesOnlyTheOverruns) {
  auto sc = short_scenario(5.0);
  sc.faults = {{FaultKind::kBudgetOverrun, 3.0, 3.05, 0.0}};
  sc.controller.solve_deadline = 1e-9;
  sc.controller.deadline_clock = sim::DeadlineClock::kWall;
  const LoopRun wall = run(sc);
  expect_safe(wall);
  EXPECT_GT(wall.summary.late_solves, 100);
  EXPECT_EQ(mode_count(wall.summary, "normal"), 0);
  sc.controller.deadline_clock = sim::DeadlineClock::kInjected;
  const LoopRun injected = run(sc);
  expect_safe(injected);
  ASSERT_DOUBLE_EQ(sc.ocp.dt, 0.01);  // the overrun's default charge: 3 dt = 30 ms
  EXPECT_EQ(injected.summary.late_solves, 5);
  for (const auto* rec : during(injected, 3.0, 3.05)) {
    EXPECT_EQ(rec->mode, control::ControlMode::kReuse);
    EXPECT_NE(rec->event.find("solve late (30 ms > deadline 1e-06 ms)"), std::string::npos)
        << rec->event;
  }
  // Outside the window the run is the no-deadline one, record by record.
  sc.controller.solve_deadline = 0.0;
  const LoopRun none = run(sc);
  ASSERT_EQ(none.records.size(), injected.records.size());
  for (std::size_t i = 0; i < none.records.size(); ++i) {
    if (none.records[i].time >= 3.0 - 1e-9) break;
    ASSERT_EQ(none.records[i].q, injected.records[i].q) << "period " << i;
  }
}

class NanCost : public ::testing::TestWithParam<std::string> {};

TEST_P(NanCost, TheSolverReportsItAndTheControllerReuses) {
  auto sc = short_scenario(5.0);
  sc.faults = {{FaultKind::kNanCost, 3.0, 3.04, 0.0}};
  const LoopRun r = run(sc, GetParam());
  expect_safe(r);
  EXPECT_EQ(r.summary.faults.at("nan_cost"), 4);
  for (const auto* rec : during(r, 3.0, 3.04)) {
    EXPECT_EQ(rec->mode, control::ControlMode::kReuse) << rec->solve_status;
    EXPECT_FALSE(rec->solve_status == "converged" || rec->solve_status == "acceptable");
    EXPECT_EQ(rec->fault, "nan_cost");
  }
  for (const auto* rec : during(r, 3.04, 5.0)) EXPECT_EQ(rec->mode, control::ControlMode::kNormal);
}

TEST_P(NanCost, LongerThanTheHorizonDeceleratesThenRecovers) {
  // Regression: a cold start from mu = 0 in every decelerating period used to hit the
  // problem's cache of the last (NaN) evaluation at the same x under another state.
  auto sc = short_scenario(6.0);
  sc.faults = {{FaultKind::kNanCost, 3.0, 3.3, 0.0}};
  const LoopRun r = run(sc, GetParam());
  expect_safe(r);
  EXPECT_EQ(mode_count(r.summary, "reuse"), sc.ocp.hp - 1);
  EXPECT_EQ(mode_count(r.summary, "decelerate"), 30 - (sc.ocp.hp - 1));
  for (const auto* rec : during(r, 3.3, 6.0)) EXPECT_EQ(rec->mode, control::ControlMode::kNormal);
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, NanCost, ::testing::Values("gpsqp", "ipopt"));

TEST(Faults, SensorDropoutHoldsTheDecoupledDof) {
  auto sc = short_scenario();
  sc.faults = {{FaultKind::kSensorDropout, 4.0, 4.3, 0.0}};
  const LoopRun r = run(sc);
  expect_safe(r);
  EXPECT_EQ(r.summary.faults.at("sensor_dropout"), 30);
  EXPECT_GE(r.summary.external_holds, 30);
  for (const auto* rec : during(r, 4.0, 4.3)) {
    EXPECT_FALSE(rec->height_valid);
    EXPECT_EQ(rec->normal_velocity, 0.0);
    EXPECT_NE(rec->event.find("hold: invalid reading"), std::string::npos);
    EXPECT_EQ(rec->mode, control::ControlMode::kNormal);  // the path motion goes on
  }
  EXPECT_LE(r.summary.height_error_mm.max_abs, 0.1);
}

TEST(Faults, SensorOutliersAreRejected) {
  auto sc = short_scenario();
  const LoopRun clean = run(sc);
  sc.faults = {{FaultKind::kSensorOutlier, 4.0, 4.02, 0.003}};
  const LoopRun r = run(sc);
  expect_safe(r);
  for (const auto* rec : during(r, 4.0, 4.02)) {
    EXPECT_EQ(rec->normal_velocity, 0.0);
    EXPECT_NE(rec->event.find("outlier reading rejected"), std::string::npos);
  }
  // A 3 mm outlier fed to eq. 22 would move the tool 0.15 mm per period.
  EXPECT_LE(r.summary.height_error_mm.max_abs, clean.summary.height_error_mm.max_abs + 0.01);
}

TEST(Faults, StaleMeasurementIsUsedUntilItIsTooOldThenHolds) {
  auto sc = short_scenario();
  sc.faults = {{FaultKind::kStaleMeasurement, 4.0, 4.5, 0.0}};
  const LoopRun r = run(sc);
  expect_safe(r);
  const double max_age = sc.external_controller.max_reading_age;
  int holds = 0;
  for (const auto* rec : during(r, 4.0, 4.5)) {
    const bool too_old = rec->time - 4.0 + sc.ocp.dt > max_age + 1e-9;
    EXPECT_EQ(rec->event.find("hold: stale reading") != std::string::npos, too_old)
        << "t = " << rec->time << ": " << rec->event;
    if (too_old) {
      EXPECT_EQ(rec->normal_velocity, 0.0);
      ++holds;
    }
  }
  EXPECT_GT(holds, 30);
  EXPECT_LE(r.summary.height_error_mm.max_abs, 0.1);
}

// Ipopt under the sanitizers costs ~100x gpsqp per period: the six windows follow each
// other closely (each still longer than the horizon, so every degraded mode is reached)
// and the run is 3.4 s, so that the test stays well inside its time limit on a loaded
// CI machine.
TEST(Faults, AllAtOnceWithIpoptAndTheLettersProjectionKeepTheLimits) {
  auto sc = short_scenario(3.4);
  sc.controller.projection = control::NormalProjection::kJointSpace;
  sc.controller.solve_deadline = 0.5;
  sc.sensor.dropout_probability = 0.05;
  sc.sensor.outlier_probability = 0.05;
  sc.faults = {
      {FaultKind::kSolverFailure, 1.0, 1.1, 0.0}, {FaultKind::kBudgetOverrun, 1.4, 1.5, 0.0},
      {FaultKind::kNanCost, 1.8, 1.9, 0.0},       {FaultKind::kSensorDropout, 2.2, 2.4, 0.0},
      {FaultKind::kSensorOutlier, 2.6, 2.7, 0.0}, {FaultKind::kStaleMeasurement, 2.9, 3.3, 0.0}};
  const LoopRun r = run(sc, "ipopt");
  expect_safe(r);
  EXPECT_EQ(r.summary.faults.size(), 6u);
  EXPECT_GT(mode_count(r.summary, "decelerate"), 0);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

TEST(Determinism, SameScenarioAndSeedGiveBitIdenticalLogs) {
  auto sc = short_scenario(4.0);
  sc.sensor.noise_std = 2e-5;
  sc.sensor.dropout_probability = 0.02;
  sc.sensor.outlier_probability = 0.02;
  sc.sensor.seed = 42;
  sc.faults = {{FaultKind::kSolverFailure, 2.0, 2.1, 0.0}, {FaultKind::kNanCost, 3.0, 3.02, 0.0}};
  const auto dir = std::filesystem::path(::testing::TempDir()) / "ppfc_determinism";
  std::filesystem::create_directories(dir);
  std::string logs[2], summaries[2];
  for (int i = 0; i < 2; ++i) {
    sim::RunOptions o;
    o.record_timing = false;
    sim::ClosedLoop loop(sc, o);
    const auto s = loop.run();
    const auto file = dir / ("log" + std::to_string(i) + ".csv");
    sim::write_records_csv(loop.records(), file);
    logs[i] = slurp(file);
    summaries[i] = sim::summary_json(s);
  }
  EXPECT_GT(logs[0].size(), 100000u);
  EXPECT_TRUE(logs[0] == logs[1]) << "the two logs differ";
  EXPECT_EQ(summaries[0], summaries[1]);
  // Another seed gives another noise sequence (the test above is not vacuous).
  sc.sensor.seed = 43;
  sim::RunOptions o;
  o.record_timing = false;
  sim::ClosedLoop loop(sc, o);
  loop.run();
  const auto file = dir / "log_other_seed.csv";
  sim::write_records_csv(loop.records(), file);
  EXPECT_NE(slurp(file), logs[0]);
  std::filesystem::remove_all(dir);
}

TEST(FaultsScenario, TheFaultsSectionRoundTripsAndBadEntriesAreNamed) {
  auto sc = sim::default_scenario();
  sc.faults = {{FaultKind::kSensorOutlier, 1.0, 2.0, 0.004}};
  const auto text = sim::to_json(sc);
  const auto back = sim::parse_scenario(text, "roundtrip.json");
  ASSERT_EQ(back.faults.size(), 1u);
  EXPECT_EQ(back.faults[0].kind, FaultKind::kSensorOutlier);
  EXPECT_EQ(back.faults[0].magnitude, 0.004);
  auto expect_error = [](const std::string& json, const std::string& what) {
    try {
      (void)sim::parse_scenario(json, "bad.json");
      ADD_FAILURE() << "accepted: " << json;
    } catch (const sim::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"faults": {}})", "bad.json: faults: expected an array");
  expect_error(R"({"faults": [{"kind": "gremlins", "start": 0, "end": 1}]})",
               "bad.json: faults[0].kind: unknown fault kind \"gremlins\"");
  expect_error(R"({"faults": [{"kind": "nan_cost", "start": 2, "end": 1}]})",
               "bad.json: faults[0].end: must be >= start");
  expect_error(R"({"faults": [{"kind": "nan_cost", "end": 1}]})", "faults[0].start: required");
  expect_error(R"({"faults": [{"kind": "nan_cost", "start": 0, "end": 1, "when": 3}]})",
               "faults[0]");
}

}  // namespace
