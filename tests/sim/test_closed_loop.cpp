// The closed-loop bio-printing simulation on the embedded default scenario: the
// acceptance figures of the main job for both solvers, the decoupled DoF correcting the
// calibration error, and survival of injected solver failures.
#include <gtest/gtest.h>

#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using namespace ppfc;

void expect_acceptance(const sim::RunSummary& s) {
  EXPECT_LE(s.lateral_error_mm.rms, 0.05);
  EXPECT_LE(s.height_error_mm.rms, 0.05);
  EXPECT_LE(s.axis_error_deg.rms, 0.5);
  EXPECT_EQ(s.solver_failures, 0);
  EXPECT_EQ(s.joint_limit_violations, 0);
  EXPECT_EQ(s.velocity_limit_violations, 0);
  EXPECT_EQ(s.acceleration_limit_violations, 0);
  EXPECT_GT(s.min_joint_margin, 0.0);
  EXPECT_GT(s.height_error_mm.count, 100);
}

TEST(ClosedLoop, DefaultScenarioWithGpsqpCompletesThePathWithinTheAcceptanceFigures) {
  sim::RunOptions o;
  o.solver = "gpsqp";
  sim::ClosedLoop loop(sim::default_scenario(), o);
  const auto s = loop.run();
  EXPECT_TRUE(s.completed) << "progress " << s.progress << " of " << s.path_length;
  EXPECT_EQ(s.outcome, "completed");
  EXPECT_NEAR(s.progress, s.path_length, 1e-3);
  expect_acceptance(s);
  EXPECT_NEAR(s.tool_speed_mm_s.mean, s.v_d_mm_s, 0.1 * s.v_d_mm_s);
  std::cout << sim::summary_table(s);
}

TEST(ClosedLoop, IpoptGivesTheSameFiguresOnTheFirstSeconds) {
  // The full path with Ipopt takes minutes (about 10 ms per period); the first 12 s
  // cover the start transient, three raster turns and the height settling.
  auto sc = sim::default_scenario();
  sc.simulation.duration = 12.0;
  sim::RunOptions gpsqp, ipopt;
  gpsqp.solver = "gpsqp";
  ipopt.solver = "ipopt";
  const auto a = sim::ClosedLoop(sc, gpsqp).run();
  const auto b = sim::ClosedLoop(sc, ipopt).run();
  expect_acceptance(a);
  expect_acceptance(b);
  // Both solve the same OCP to 1e-6: the closed loops agree closely.
  EXPECT_NEAR(a.lateral_error_mm.rms, b.lateral_error_mm.rms, 1e-3);
  EXPECT_NEAR(a.height_error_mm.rms, b.height_error_mm.rms, 1e-3);
  EXPECT_NEAR(a.progress, b.progress, 1e-4);
}

TEST(ClosedLoop, WithoutTheExternalControllerTheCalibrationErrorShowsInTheHeight) {
  auto sc = sim::default_scenario();
  sc.simulation.duration = 10.0;
  sim::RunOptions o;
  o.external_off = true;
  const auto s = sim::ClosedLoop(sc, o).run();
  // The nominal path is 0.8 mm above the nominal surface, the true one is 2 mm lower
  // and tilted: the height error is of millimetre scale, while the path is still
  // followed laterally.
  EXPECT_GT(s.height_error_mm.mean, 1.5);
  EXPECT_GT(s.height_error_mm.rms, 1.5);
  EXPECT_LE(s.lateral_error_mm.rms, 0.05);
  // With it on, the same run corrects it.
  sim::RunOptions on;
  const auto t = sim::ClosedLoop(sc, on).run();
  EXPECT_LT(t.height_error_mm.rms, 0.05);
}

TEST(ClosedLoop, InjectedSolverFailuresAreSurvivedWithinTheLimits) {
  auto sc = sim::default_scenario();
  sc.simulation.duration = 8.0;
  sim::RunOptions o;
  int period = 0;
  o.solution_hook = [&](control::OcpSolution& s) {
    ++period;
    // Short outages (served by the shifted plan) and one long one (braking).
    if ((period > 100 && period <= 103) || (period > 300 && period <= 340)) {
      s.status = nlp::SolveStatus::kNumericalFailure;
    }
  };
  sim::ClosedLoop loop(sc, o);
  const auto s = loop.run();
  EXPECT_EQ(s.solver_failures, 43);
  EXPECT_GT(s.modes.at("reuse"), 0);
  EXPECT_GT(s.modes.at("decelerate"), 0);
  EXPECT_EQ(s.joint_limit_violations, 0);
  // After the outage the controller resumes and keeps following.
  EXPECT_EQ(loop.records().back().mode, control::ControlMode::kNormal);
  EXPECT_LT(std::abs(loop.records().back().lateral_error), 1e-4);
}

TEST(ClosedLoop, TrackingBaselineRunsWithTheSameExternalController) {
  auto sc = sim::default_scenario();
  sc.simulation.duration = 10.0;
  sim::RunOptions o;
  o.controller = sim::ControllerKind::kTracking;
  const auto s = sim::ClosedLoop(sc, o).run();
  EXPECT_EQ(s.controller, "tracking");
  EXPECT_EQ(s.joint_limit_violations, 0);
  EXPECT_LT(s.height_error_mm.rms, 0.1);
  EXPECT_GT(s.progress, 0.03);
}

}  // namespace
