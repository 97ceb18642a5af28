// Process fidelity (issue 15): the tool's speed along the path within 1 % of v_d and no
// axis bias with the default (ppfc's) forms, on the default cylinder and on a doubly
// curved ellipsoid, with both solvers; and the letter's forms on the same runs show the
// deficit and the bias these figures exist to catch.
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "ppfc/sim/closed_loop.hpp"

namespace {

using namespace ppfc;

sim::Scenario letter_forms(sim::Scenario sc) {
  sc.ocp.axis_term = problems::AxisTerm::kAlignment;
  sc.ocp.velocity_term = problems::VelocityTerm::kJointVelocity;
  sc.ocp.axis_interpolation = problems::AxisInterpolation::kExtrapolated;
  return sc;
}

sim::RunSummary run(const sim::Scenario& sc, const std::string& solver) {
  sim::RunOptions o;
  o.solver = solver;
  o.record_timing = false;
  return sim::ClosedLoop(sc, o).run();
}

void expect_fidelity(const sim::RunSummary& s, const std::string& what) {
  const double v_d = s.v_d_mm_s;
  ASSERT_GT(s.tool_speed_mm_s.count, 200) << what;
  EXPECT_NEAR(s.tool_speed_mm_s.mean, v_d, 0.01 * v_d) << what;
  EXPECT_LE(s.tool_speed_error_mm_s.rms, 0.03 * v_d) << what;
  EXPECT_LE(s.axis_error_deg.rms, 0.05) << what;
  EXPECT_LE(s.axis_error_deg.mean, 0.03) << what << ": axis bias";
  EXPECT_LE(s.lateral_error_mm.rms, 0.001) << what;
}

// The letter's forms: the joint-velocity weight holds the tool back and the quartic axis
// term leaves a bias. If these stop failing, the figures above no longer test anything.
void expect_letter_bias(const sim::RunSummary& s, const std::string& what) {
  EXPECT_LT(s.tool_speed_mm_s.mean, 0.97 * s.v_d_mm_s) << what;
  EXPECT_GT(s.axis_error_deg.mean, 0.1) << what;
}

sim::Scenario ellipsoid() {
  auto sc = sim::default_scenario();
  sc.surface.shape = sim::SurfaceShape::kEllipsoid;
  return sc;
}

TEST(ProcessFidelity, CylinderToolSpeedAndAxisWithGpsqp) {
  auto sc = sim::default_scenario();
  sc.simulation.duration = 30.0;
  const auto ours = run(sc, "gpsqp");
  expect_fidelity(ours, "cylinder, gpsqp");
  expect_letter_bias(run(letter_forms(sc), "gpsqp"), "cylinder, letter's forms");
  std::cout << sim::summary_table(ours);
}

TEST(ProcessFidelity, EllipsoidToolSpeedAndAxisWithGpsqp) {
  auto sc = ellipsoid();
  sc.simulation.duration = 30.0;
  expect_fidelity(run(sc, "gpsqp"), "ellipsoid, gpsqp");
  expect_letter_bias(run(letter_forms(sc), "gpsqp"), "ellipsoid, letter's forms");
}

TEST(ProcessFidelity, CylinderToolSpeedAndAxisWithIpopt) {
  // Ipopt takes ~5 ms per period: 9 s, of which 4 s after the settling phase.
  auto sc = sim::default_scenario();
  sc.simulation.duration = 9.0;
  expect_fidelity(run(sc, "ipopt"), "cylinder, ipopt");
}

}  // namespace
