// Scenario files of the process variants: ocp.costs (terms by registry name, weights,
// parameters) with its errors, the fillet surface and path, the contact-force
// controller's section, and the two shipped variant scenarios.
#include <gtest/gtest.h>

#include <string>

#include "ppfc/problems/variants.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/variants.hpp"
#include "ppfc/sim/world.hpp"

namespace {

using namespace ppfc;
using Eigen::Vector3d;

std::string error_of(const std::string& text) {
  try {
    (void)sim::parse_scenario(text, "t.json");
  } catch (const sim::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

TEST(OcpCosts, AbsentMeansTheLettersSixTermsAndIsNotWritten) {
  const auto s = sim::parse_scenario("{}");
  EXPECT_TRUE(s.costs.empty());
  EXPECT_FALSE(contains(sim::to_json(s), "\"costs\""));
  EXPECT_FALSE(contains(sim::to_json(s), "\"fillet\""));
  EXPECT_FALSE(contains(sim::to_json(s), "\"stiffness\""));
  const auto terms = sim::make_cost_terms(s);
  ASSERT_EQ(terms.size(), 6u);
  EXPECT_EQ(terms[0].residual->name(), "lateral_error");
  EXPECT_EQ(terms[0].weight, s.ocp.weights.lateral_error);
}

TEST(OcpCosts, ParsedBuiltAndWrittenBack) {
  const std::string text = R"({"ocp": {"costs": [
      {"term": "lateral_error", "weight": 2e7},
      {"term": "torch_angles", "weight": 1e4, "params": {"work_angle_deg": 45, "travel_angle_deg": 10}},
      {"term": "axis_cone", "params": {"half_angle_deg": 4}}]}})";
  const auto s = sim::parse_scenario(text);
  ASSERT_EQ(s.costs.size(), 3u);
  EXPECT_EQ(s.costs[1].term, "torch_angles");
  EXPECT_EQ(s.costs[1].weight, 1e4);
  EXPECT_EQ(s.costs[1].params.at("work_angle_deg"), 45.0);
  EXPECT_EQ(s.costs[2].weight, 1.0);  // default weight
  const auto terms = sim::make_cost_terms(s);
  ASSERT_EQ(terms.size(), 3u);
  EXPECT_EQ(terms[1].residual->name(), "torch_angles");
  EXPECT_EQ(terms[1].weight, 1e4);
  const auto back = sim::parse_scenario(sim::to_json(s));
  ASSERT_EQ(back.costs.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.costs[i].term, s.costs[i].term);
    EXPECT_EQ(back.costs[i].weight, s.costs[i].weight);
    EXPECT_EQ(back.costs[i].params, s.costs[i].params);
  }
  EXPECT_EQ(sim::to_json(back), sim::to_json(s));
}

TEST(OcpCosts, ErrorsNameTheEntryAndTheKnownTerms) {
  const std::string unknown = error_of(R"({"ocp": {"costs": [{"term": "input"},
      {"term": "input_rate"}, {"term": "lateral_eror", "weight": 1}]}})");
  EXPECT_TRUE(contains(unknown, "t.json: ocp.costs[2].term: unknown cost term \"lateral_eror\""))
      << unknown;
  EXPECT_TRUE(contains(unknown, "lateral_error")) << unknown;
  EXPECT_TRUE(contains(unknown, "torch_angles")) << unknown;
  EXPECT_TRUE(contains(error_of(R"({"ocp": {"costs": [{"term": "torch_angles",
      "params": {"work_angle_deg": "45"}}]}})"),
                       "ocp.costs[0].params.work_angle_deg: expected a number"));
  const std::string bad_param =
      error_of(R"({"ocp": {"costs": [{"term": "axis_cone", "params": {"half_angle": 4}}]}})");
  EXPECT_TRUE(contains(bad_param, "ocp.costs[0].params: "));
  EXPECT_TRUE(contains(bad_param, "half_angle_deg")) << bad_param;
  EXPECT_TRUE(contains(error_of(R"({"ocp": {"costs": [{"term": "input", "weight": -1}]}})"),
                       "ocp.costs[0].weight: must be >= 0"));
  EXPECT_TRUE(
      contains(error_of(R"({"ocp": {"costs": [{"weight": 1}]}})"), "ocp.costs[0].term: required"));
  EXPECT_TRUE(contains(error_of(R"({"ocp": {"costs": [{"term": "input", "wieght": 1}]}})"),
                       "ocp.costs[0].wieght: unknown key"));
  EXPECT_TRUE(contains(error_of(R"({"ocp": {"costs": {"term": "input"}}})"),
                       "ocp.costs: expected an array"));
  EXPECT_TRUE(contains(error_of(R"({"ocp": {"costs": [3]}})"), "ocp.costs[0]: expected an object"));
  EXPECT_TRUE(contains(error_of(R"({"ocp": {"costs": [{"term": "input",
      "params": {"gain": 1}}]}})"),
                       "ocp.costs[0].params: cost term 'input': unknown parameter 'gain'"));
}

TEST(Fillet, TwoPlatesAtRightAnglesWithExactRayHitsAndDistance) {
  const sim::Fillet f(Vector3d(0.45, 0, 0.3), Vector3d(0, 1, 0), Vector3d(0, 0, 1));
  // Straight down the bisector from 12 mm: the corner.
  double t = 0;
  Vector3d hit, normal;
  ASSERT_TRUE(f.intersect_ray(Vector3d(0.45, 0.01, 0.312), Vector3d(0, 0, -1), t, hit, normal));
  EXPECT_NEAR(t, 0.012, 1e-15);
  // 2 mm to the side (x): the plate rising at 45 degrees is 2 mm higher there.
  ASSERT_TRUE(f.intersect_ray(Vector3d(0.452, 0.0, 0.312), Vector3d(0, 0, -1), t, hit, normal));
  EXPECT_NEAR(t, 0.010, 1e-14);
  EXPECT_NEAR(std::abs(normal.x()), std::sqrt(0.5), 1e-14);
  EXPECT_LT(normal.x(), 0.0);  // the plate on +x faces back toward the bisector
  EXPECT_NEAR(f.signed_distance(Vector3d(0.45, 0, 0.312)), 0.012 * std::sqrt(0.5), 1e-15);
  EXPECT_LT(f.signed_distance(Vector3d(0.45, 0, 0.29)), 0.0);
  EXPECT_NEAR((f.point(0.0, 0.01) - Vector3d(0.45, 0, 0.3)).norm(), 0.01, 1e-15);
  EXPECT_NEAR(f.signed_distance(f.point(0.02, -0.01)), 0.0, 1e-15);
  EXPECT_THROW(sim::Fillet(Vector3d::Zero(), Vector3d(0, 1, 0), Vector3d(0, 2, 0)),
               sim::SurfaceError);

  sim::FilletPathOptions o;
  const problems::Path path = sim::generate_fillet_path(f, o);
  EXPECT_NEAR(path.length(), o.length, 1e-12);
  EXPECT_EQ(path.num_points(), 31u);
  EXPECT_NEAR(path.point(0).z(), 0.312, 1e-15);
  EXPECT_NEAR(path.axis(0).z(), -1.0, 1e-15);
}

TEST(Fillet, ScenarioOptionsAndTheirErrors) {
  const std::string fillet =
      R"("surface": {"shape": "fillet"}, "calibration": {"pivot": [0.45, 0, 0.3]})";
  EXPECT_TRUE(contains(error_of("{" + fillet + "}"), "path.source: a raster on the fillet"));
  EXPECT_TRUE(contains(error_of(R"({"path": {"source": "fillet"}})"),
                       "path.source: \"fillet\" needs surface.shape \"fillet\""));
  EXPECT_TRUE(contains(
      error_of("{" + fillet + R"(, "path": {"source": "fillet", "fillet": {"length": 0}}})"),
      "path.fillet.length: must be > 0"));
  const auto s = sim::parse_scenario("{" + fillet + R"(, "path": {"source": "fillet"}})");
  EXPECT_EQ(s.surface.shape, sim::SurfaceShape::kFillet);
  const auto back = sim::parse_scenario(sim::to_json(s));
  EXPECT_EQ(sim::to_json(back), sim::to_json(s));
  EXPECT_EQ(sim::make_path(s).num_points(), 31u);
}

TEST(ContactForce, ControllerSectionAndTheSimulatedContact) {
  const auto s = sim::parse_scenario(
      R"({"external_controller": {"kind": "contact_force", "stiffness": 4000, "desired_force": 8,
          "gain": 2e-3, "noise": 0.05, "max_speed": 0.01}})");
  EXPECT_EQ(s.external_controller.stiffness, 4000.0);
  EXPECT_EQ(s.external_controller.desired_force, 8.0);
  EXPECT_EQ(sim::to_json(sim::parse_scenario(sim::to_json(s))), sim::to_json(s));
  EXPECT_TRUE(contains(sim::to_json(s), "\"desired_force\": 8"));
  EXPECT_TRUE(contains(error_of(R"({"external_controller": {"stiffness": 0}})"),
                       "external_controller.stiffness: must be > 0"));
  const auto t = sim::process_targets(s);
  EXPECT_TRUE(t.force);
  EXPECT_EQ(t.desired_force, 8.0);

  const sim::Plane plane(Vector3d(0, 0, 0.4), Vector3d(0, 0, 1));
  sim::ContactForceOptions o;
  o.stiffness = 5000;
  o.noise_std = 0.0;
  sim::ContactForceSensor sensor(plane, o);
  auto c = sensor.measure(0.0, Vector3d(0, 0, 0.401), Vector3d(0, 0, -1));
  EXPECT_FALSE(c.contact);
  EXPECT_EQ(c.force, 0.0);
  c = sensor.measure(0.0, Vector3d(0, 0, 0.398), Vector3d(0, 0, -1));
  EXPECT_TRUE(c.contact);
  EXPECT_NEAR(c.penetration, 0.002, 1e-15);
  EXPECT_NEAR(c.force, 10.0, 1e-9);
}

TEST(VariantScenarios, ShippedFilesLoadAndRoundTrip) {
  for (const char* name : {"welding", "polishing"}) {
    const auto s =
        sim::load_scenario(std::string(PPFC_SOURCE_DIR) + "/scenarios/" + name + ".json");
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.costs.size(), 6u);
    EXPECT_TRUE(sim::process_targets(s).any());
    EXPECT_EQ(sim::to_json(sim::parse_scenario(sim::to_json(s))), sim::to_json(s));
  }
}

// The registry is a value: a program's own term (with the process targets it declares)
// is known to the reader, the cost-term factory and the process metrics only when its
// registry is passed; the default registry (every built-in term) does not know it.
TEST(OcpCosts, AUsersRegistryIsPassedNotGlobal) {
  problems::CostTermRegistry registry = problems::builtin_term_registry();
  registry.add(
      "cone_copy",
      [](const problems::TermParameters& params) {
        return problems::builtin_term_registry().create("axis_cone", params);
      },
      "axis_cone under another name",
      [](const problems::TermParameters& params, problems::ProcessTargets& t) {
        t.cone = true;
        t.cone_half_angle_deg = params.count("half_angle_deg") ? params.at("half_angle_deg") : 5.0;
      });
  const std::string text =
      R"({"ocp": {"costs": [{"term": "cone_copy", "params": {"half_angle_deg": 3}}]}})";
  EXPECT_TRUE(contains(error_of(text), "ocp.costs[0].term: unknown cost term \"cone_copy\""));
  const auto s = sim::parse_scenario(text, "t.json", {}, registry);
  ASSERT_EQ(sim::make_cost_terms(s, registry).size(), 1u);
  EXPECT_THROW((void)sim::make_cost_terms(s), sim::ScenarioError);
  const auto t = sim::process_targets(s, registry);
  EXPECT_TRUE(t.cone);
  EXPECT_EQ(t.cone_half_angle_deg, 3.0);
  EXPECT_FALSE(sim::process_targets(s).any());  // unknown to the default registry
}

TEST(OcpCosts, EachVariantTermDeclaresItsProcessTargets) {
  const auto registry = problems::builtin_term_registry();
  problems::ProcessTargets t;
  registry.add_process_targets("lateral_error", {}, t);
  EXPECT_FALSE(t.any());
  registry.add_process_targets("torch_angles", {{"work_angle_deg", 40.0}}, t);
  EXPECT_TRUE(t.torch);
  EXPECT_EQ(t.work_angle_deg, 40.0);
  EXPECT_EQ(t.travel_angle_deg, 0.0);
  registry.add_process_targets("weave_lateral", {{"amplitude_mm", 1.0}}, t);
  EXPECT_TRUE(t.weave);
  EXPECT_EQ(t.weave_amplitude_mm, 1.0);
  EXPECT_EQ(t.weave_wavelength_mm, 10.0);
  registry.add_process_targets("axis_cone", {}, t);
  EXPECT_TRUE(t.cone);
  EXPECT_EQ(t.cone_half_angle_deg, 5.0);
  EXPECT_FALSE(t.force);
}

}  // namespace
