// The two process variants in closed loop, from their shipped scenario files: each must
// complete its path and hold its own objective (docs/variants.md justifies the bounds).
#include <gtest/gtest.h>

#include <iostream>

#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using namespace ppfc;

sim::Scenario shipped(const char* name) {
  return sim::load_scenario(std::string(PPFC_SOURCE_DIR) + "/scenarios/" + name + ".json");
}

double metric(const sim::RunSummary& s, const std::string& key) {
  const auto it = s.process_metrics.find(key);
  EXPECT_NE(it, s.process_metrics.end()) << key;
  return it == s.process_metrics.end() ? std::nan("") : it->second;
}

TEST(WeldingVariant, HoldsTheTorchAnglesWeavesAndKeepsTheContactTipDistance) {
  sim::RunOptions o;
  o.keep_records = false;
  sim::ClosedLoop loop(shipped("welding"), o);
  const auto s = loop.run();
  std::cout << sim::summary_table(s);
  EXPECT_TRUE(s.completed) << "progress " << s.progress << " of " << s.path_length;
  EXPECT_NEAR(s.progress, s.path_length, 1e-3);
  EXPECT_EQ(s.solver_failures, 0);
  EXPECT_EQ(s.joint_limit_violations, 0);
  // Torch angles: 5 deg work, 15 deg travel, held to well under a degree.
  EXPECT_LT(metric(s, "work_angle_error_rms_deg"), 0.5);
  EXPECT_LT(metric(s, "work_angle_error_max_deg"), 1.5);
  EXPECT_LT(metric(s, "travel_angle_error_rms_deg"), 0.5);
  EXPECT_LT(metric(s, "travel_angle_error_max_deg"), 1.5);
  // Weave 1.5 mm: amplitude reproduced within 20 %, in phase within 20 degrees.
  EXPECT_NEAR(metric(s, "weave_amplitude_ratio"), 1.0, 0.2);
  EXPECT_LT(std::abs(metric(s, "weave_phase_deg")), 20.0);
  // Contact-tip-to-work distance 12 mm held by the distance controller (the true
  // plates are 2 mm lower and tilted; the weave changes the distance to the plates).
  EXPECT_LT(s.height_error_mm.rms, 0.6);
}

TEST(PolishingVariant, HoldsTheContactForceAndKeepsTheToolInsideTheCone) {
  auto sc = shipped("polishing");
  // Three raster lines instead of seven: the same transients, a third of the time.
  sc.path.raster.area_length = 0.004;
  sc.path.raster.area_width = 0.012;
  sim::RunOptions o;
  o.keep_records = false;
  sim::ClosedLoop loop(sc, o);
  const auto s = loop.run();
  std::cout << sim::summary_table(s);
  EXPECT_TRUE(s.completed) << "progress " << s.progress << " of " << s.path_length;
  EXPECT_NEAR(s.progress, s.path_length, 1e-3);
  EXPECT_EQ(s.solver_failures, 0);
  EXPECT_EQ(s.joint_limit_violations, 0);
  // 10 N held within 1 N RMS (sensor noise 0.1 N), never off by more than 3 N after
  // the settling time; in contact all the time after it.
  EXPECT_LT(metric(s, "force_error_rms_N"), 1.0);
  EXPECT_LT(metric(s, "force_error_max_N"), 3.0);
  EXPECT_GT(metric(s, "contact_fraction"), 0.99);
  // Tilt allowed up to 5 degrees: stays inside (the penalty is soft: 0.5 deg margin).
  EXPECT_LT(metric(s, "tilt_max_deg"), 5.5);
  EXPECT_LT(s.lateral_error_mm.rms, 0.1);
}

}  // namespace
