// Process fidelity (issue 15): the tool's speed along the path within 1 % of v_d and no
// axis bias with the default (ppfc's) forms, on the default cylinder and on a doubly
// curved ellipsoid, with both solvers; and the letter's forms on the same runs show the
// deficit and the bias these figures exist to catch.
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "ppfc/sim/campaign.hpp"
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

// Campaign run 5 of seed 1: joint 5 pinned in a 14 mrad band (issue 14's limit-binding
// draws). q'_d asked the pinned joint to move, and the deviation term held the tool
// 6.8 % below v_d; saturated (docs/ocp.md, "A joint at its limit"), it is within 1 %.
TEST(ProcessFidelity, APinnedJointKeepsTheToolSpeed) {
  sim::CampaignOptions o;
  o.seed = 1;
  sim::CampaignRun drawn;
  const auto sc = sim::random_scenario(o, 5, drawn);
  ASSERT_EQ(drawn.limit_binding.rfind("q5", 0), 0u) << drawn.limit_binding;
  const auto s = run(sc, "gpsqp");
  EXPECT_TRUE(s.completed) << s.outcome_detail;
  ASSERT_GT(s.tool_speed_mm_s.count, 1000);
  EXPECT_NEAR(s.tool_speed_mm_s.mean, s.v_d_mm_s, 0.02 * s.v_d_mm_s);
  EXPECT_LE(s.axis_error_deg.rms, 0.05);
}

// Campaign run 9 of seed 3: a raster of 1 mm and 3.8 mm chords on an ellipsoid, the tool
// 3 mm above the nominal path (the calibration error). The bisecting plane tilted with
// the chords and switched 0.13 mm past each 90-degree corner: the tool overshot, came
// back at -13 mm/s and chattered for 0.85 s at each turn (7.4 % slow, lateral max
// 0.117 mm). The plane contains the corner's axis now (docs/path.md).
TEST(ProcessFidelity, RasterCornersOnACurvedSurfaceWithTheToolAboveThePath) {
  sim::CampaignOptions o;
  o.seed = 3;
  sim::CampaignRun drawn;
  const auto sc = sim::random_scenario(o, 9, drawn);
  ASSERT_EQ(sc.surface.shape, sim::SurfaceShape::kEllipsoid);
  ASSERT_EQ(sc.path.segment_switching, problems::SegmentSwitching::kBisector);
  const auto s = run(sc, "gpsqp");
  EXPECT_TRUE(s.completed) << s.outcome_detail;
  EXPECT_NEAR(s.tool_speed_mm_s.mean, s.v_d_mm_s, 0.01 * s.v_d_mm_s);
  EXPECT_LE(s.tool_speed_error_mm_s.rms, 0.05 * s.v_d_mm_s);
  EXPECT_LE(s.lateral_error_mm.max_abs, 0.03);
  EXPECT_LE(s.iterations.max_abs, 10.0);  // no outer loop at its cap, period after period
}

}  // namespace
