// Scenario JSON: defaults, round trip, the committed example, strict error reporting,
// building the world.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "scratch_dir.hpp"
#include "shared_dir.hpp"

namespace {

using nlohmann::json;
using ppfc::sim::ScenarioError;
using ::testing::HasSubstr;

std::string error_of(const std::string& text, const std::string& source = "test.json") {
  try {
    (void)ppfc::sim::parse_scenario(text, source);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

// The default scenario as JSON with one value replaced (json_pointer like "/ocp/hp").
std::string with(const std::string& pointer, const json& value) {
  json j = json::parse(ppfc::sim::to_json(ppfc::sim::default_scenario()));
  j[json::json_pointer(pointer)] = value;
  return j.dump();
}

TEST(Scenario, EmptyObjectIsTheDefault) {
  const auto s = ppfc::sim::parse_scenario("{}");
  EXPECT_EQ(ppfc::sim::to_json(s), ppfc::sim::to_json(ppfc::sim::default_scenario()));
}

TEST(Scenario, RoundTripWritesEveryField) {
  const auto d = ppfc::sim::default_scenario();
  const std::string text = ppfc::sim::to_json(d);
  const auto s = ppfc::sim::parse_scenario(text);
  EXPECT_EQ(ppfc::sim::to_json(s), text);
  const json j = json::parse(text);
  for (const char* key : {"name", "description", "robot", "surface", "calibration", "path", "ocp",
                          "solver", "external_controller", "sensor", "simulation"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["robot"]["tool"].contains("transform"));
  EXPECT_TRUE(j["calibration"].contains("transform"));
  EXPECT_EQ(j["ocp"]["hp"], 8);
  EXPECT_EQ(j["external_controller"]["h_d"], 0.0008);
  EXPECT_EQ(j["simulation"]["start"]["q"].size(), 7u);
  // A non-default scenario round-trips too.
  auto m = d;
  m.solver.name = "ipopt";  // the options below are Ipopt's (checked when read)
  m.solver.backend["mu_strategy"] = std::string("adaptive");
  m.solver.backend["max_cpu_time"] = 0.5;
  m.solver.backend["print_frequency_iter"] = 3;
  m.sensor.dropout_windows = {{1.0, 2.0}};
  m.surface.shape = ppfc::sim::SurfaceShape::kPlane;
  m.calibration.translation_direction = Eigen::Vector3d(1, 0, 0);
  const std::string t2 = ppfc::sim::to_json(m);
  EXPECT_EQ(ppfc::sim::to_json(ppfc::sim::parse_scenario(t2)), t2);
}

TEST(Scenario, CommittedExampleIsTheDefault) {
  const auto file = ppfc::testing::source_dir() / "scenarios" / "bioprinting.json";
  const auto s = ppfc::sim::load_scenario(file);
  EXPECT_EQ(json::parse(ppfc::sim::to_json(s)),
            json::parse(ppfc::sim::to_json(ppfc::sim::default_scenario())));
  std::ifstream in(file);
  const json raw = json::parse(in);
  EXPECT_EQ(raw, json::parse(ppfc::sim::to_json(ppfc::sim::default_scenario())))
      << "scenarios/bioprinting.json must be to_json(default_scenario())";
}

TEST(Scenario, ErrorsNameSourcePathAndProblem) {
  auto expect = [](const std::string& text, const std::string& path, const std::string& what) {
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find("test.json: " + path + ": "), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  };
  expect(R"({"foo": 1})", "foo", "unknown key");
  expect(R"({"ocp": {"hpp": 8}})", "ocp.hpp", "unknown key");
  expect(R"({"ocp": {"weights": {"k_d": 1}}})", "ocp.weights.k_d", "unknown key");
  expect(R"({"ocp": {"hp": "8"}})", "ocp.hp", "expected an integer");
  expect(R"({"ocp": {"hp": 2.5}})", "ocp.hp", "expected an integer");
  expect(R"({"ocp": {"hp": -3}})", "ocp.hp", "must be >= 1");
  expect(R"({"ocp": {"dt": -0.01}})", "ocp.dt", "must be > 0");
  expect(R"({"ocp": 3})", "ocp", "expected an object");
  expect(R"({"ocp": {"formulation": "dense"}})", "ocp.formulation", "unknown value");
  expect(R"({"sensor": {"min_range": 0.1, "max_range": 0.05}})", "sensor.max_range",
         "must be > min_range");
  expect(R"({"sensor": {"dropout_probability": 2}})", "sensor.dropout_probability", "[0, 1]");
  expect(R"({"sensor": {"dropout_windows": [[2, 1]]}})", "sensor.dropout_windows[0]", "t1");
  expect(R"({"simulation": {"dt": 0.02}})", "simulation.dt", "must not exceed ocp.dt");
  expect(R"({"simulation": {"settling_time": 500}})", "simulation.settling_time",
         "simulation.duration");
  expect(R"({"simulation": {"start": {"q": [0, 0, 0]}}})", "simulation.start.q",
         "expected 7 joint values");
  expect(R"({"simulation": {"start": {"mode": "explicit", "q": [0, 0, 0, 0, 0, 0, 0]}}})",
         "simulation.start.q[3]", "outside the joint limits");
  expect(R"({"surface": {"cylinder": {"radius": 0}}})", "surface.cylinder.radius", "> 0");
  expect(R"({"surface": {"cylinder": {"axis_point": [1, 2]}}})", "surface.cylinder.axis_point",
         "expected 3 numbers");
  expect(R"({"surface": {"shape": "torus"}})", "surface.shape", "unknown value \"torus\"");
  expect(R"({"path": {"raster": {"area_width": 1.0}}})", "path.raster", "parameter domain");
  expect(R"({"path": {"source": "csv"}})", "path.csv_file", "required");
  expect(R"({"robot": {"acceleration_limits": [1, 2]}})", "robot.acceleration_limits",
         "expected 7 values");
  expect(R"({"robot": {"acceleration_limits": [1, 2, 3, 4, 5, 6, -7]}})",
         "robot.acceleration_limits[6]", "must be > 0");
  expect(R"({"robot": {"urdf": "embedded:kuka"}})", "robot.urdf", "unknown embedded robot");
  expect(R"({"robot": {"jerk_limits": [1, 2, 3, 4, 5, 6, 0]}})", "robot.jerk_limits[6]",
         "must be > 0");
  expect(R"({"robot": {"position_upper": [1, 2]}})", "robot.position_upper", "expected 7 values");
  expect(R"({"robot": {"position_upper": [2.8, 1.7, 2.8, -2.0, 2.8, 3.7, 9.0]}})",
         "robot.position_lower/position_upper", "inside the URDF's");
  expect(R"({"external_controller": {"h_d": 0.2}})", "external_controller.h_d", "sensor range");
  expect(R"({"solver": {"backend": {"x": [1]}}})", "solver.backend.x", "expected an integer");
  expect(R"({"calibration": {"translation_direction": [0, 0, 0]}})",
         "calibration.translation_direction", "non-zero");
  expect(with("/calibration/translation_mm", 3.0), "calibration.transform", "does not match");
  expect(with("/robot/tool/z", 0.2), "robot.tool.transform", "does not match");
  expect("{not json", "(top level)", "invalid JSON");
  expect(R"([1, 2])", "(top level)", "expected an object");
}

TEST(Scenario, LoadErrorsNameTheFile) {
  const auto dir = ::ppfc::testing::scratch_dir() / "ppfc_sim_scenario_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "bad.json";
  std::ofstream(file) << R"({"ocp": {"hp": 0}})";
  try {
    (void)ppfc::sim::load_scenario(file);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ": ocp.hp: must be >= 1"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)ppfc::sim::load_scenario(dir / "missing.json"), ScenarioError);
}

TEST(Scenario, CsvPathRelativeToTheScenarioFile) {
  const auto dir = ::ppfc::testing::scratch_dir() / "ppfc_sim_scenario_csv";
  std::filesystem::create_directories(dir);
  const auto d = ppfc::sim::default_scenario();
  const auto path = ppfc::sim::make_path(d);
  ppfc::problems::write_path_csv(path, dir / "raster.csv");
  std::ofstream(dir / "s.json") << R"({"path": {"source": "csv", "csv_file": "raster.csv"}})";
  const auto s = ppfc::sim::load_scenario(dir / "s.json");
  EXPECT_EQ(std::filesystem::path(s.path.csv_file), (dir / "raster.csv").lexically_normal());
  const auto loaded = ppfc::sim::make_path(s);
  ASSERT_EQ(loaded.num_points(), path.num_points());
  EXPECT_LT((loaded.point(7) - path.point(7)).norm(), 1e-15);
}

TEST(Scenario, PivotAtRasterCenterAndRandomDirections) {
  const auto s = ppfc::sim::parse_scenario(
      R"({"calibration": {"pivot": "raster_center", "random_directions": true, "seed": 4}})");
  EXPECT_LT((s.calibration.pivot - Eigen::Vector3d(0.45, 0, 0.40)).norm(), 1e-15);
  const auto d = ppfc::sim::random_calibration_directions(4);
  EXPECT_EQ(s.calibration.translation_direction, d.translation_direction);
  // Written resolved, it reads back the same.
  const std::string t = ppfc::sim::to_json(s);
  EXPECT_EQ(ppfc::sim::to_json(ppfc::sim::parse_scenario(t)), t);
}

TEST(Scenario, NarrowerPositionLimitsReachTheChainAndRoundTrip) {
  const auto s = ppfc::sim::parse_scenario(
      R"({"robot": {"position_upper": [2.8973, 1.7628, 2.8973, -2.0, 2.8973, 3.7525, 2.8973]}})");
  const auto w = ppfc::sim::build_world(s);
  EXPECT_EQ(w.chain.position_upper()[3], -2.0);
  EXPECT_EQ(w.chain.position_lower()[3], -3.0718);  // the URDF's
  EXPECT_LE(w.q0[3], -2.0);
  const std::string t = ppfc::sim::to_json(s);
  EXPECT_EQ(ppfc::sim::to_json(ppfc::sim::parse_scenario(t)), t);
}

TEST(Scenario, DefaultWorld) {
  const auto s = ppfc::sim::default_scenario();
  const auto w = ppfc::sim::build_world(s);
  EXPECT_EQ(w.chain.num_joints(), 7);
  EXPECT_NEAR(w.chain.tool().translation().z(), 0.1, 1e-15);
  EXPECT_EQ(w.chain.acceleration_limits()[1], 7.5);
  EXPECT_TRUE(w.start_ik.success);
  EXPECT_EQ(w.path.num_points(), 435u);
  EXPECT_GT(ppfc::sim::max_axis_variation_deg(w.path), 30.0);
  // The true surface is 2 mm lower at the pivot (and tilted by 1 degree about x).
  const Eigen::Vector3d top(0.45, 0, 0.40);
  EXPECT_NEAR(w.nominal_surface->signed_distance(top), 0.0, 1e-15);
  EXPECT_NEAR(w.true_surface->signed_distance(top), 0.002 * std::cos(M_PI / 180), 1e-12);
  const auto ro = ppfc::sim::make_robot_options(s);
  EXPECT_EQ(ro.dt, 1e-3);
  EXPECT_EQ(ro.time_constant, 0.0);
  // Explicit start.
  auto e = s;
  e.simulation.start.mode = ppfc::sim::StartMode::kExplicit;
  const auto we = ppfc::sim::build_world(e);
  EXPECT_EQ(we.q0, ppfc::sim::panda_home());
}

TEST(Scenario, OtherShapesBuildAWorld) {
  for (const char* shape : {"ellipsoid", "plane"}) {
    const auto s =
        ppfc::sim::parse_scenario(std::string(R"({"surface": {"shape": ")") + shape + "\"}}");
    const auto w = ppfc::sim::build_world(s);
    EXPECT_EQ(w.nominal_surface->kind(), shape);
    EXPECT_TRUE(w.start_ik.success) << shape;
    EXPECT_NEAR(w.nominal_surface->signed_distance(w.path.point(0)), s.path.raster.height, 2e-6);
  }
}

TEST(Scenario, MissingUrdfNamesTheRobot) {
  const std::string msg = error_of(R"({"robot": {"urdf": "/nonexistent/robot.urdf"}})");
  EXPECT_NE(msg.find("test.json: robot: "), std::string::npos) << msg;
}

TEST(Scenario, EnumLikeFieldsAreTypedAndNamedAsInTheFile) {
  using namespace ppfc::sim;
  const Scenario s = parse_scenario(
      R"({"controller": {"kind": "tracking", "projection": "none"},
          "solver": {"hessian": "gauss_newton"},
          "external_controller": {"kind": "none"},
          "path": {"segment_switching": "end_plane"},
          "simulation": {"start": {"mode": "explicit"}}})");
  EXPECT_EQ(s.controller.kind, ControllerKind::kTracking);
  EXPECT_EQ(s.controller.projection, ppfc::control::NormalProjection::kNone);
  EXPECT_EQ(s.solver.hessian, ppfc::nlp::HessianChoice::kGaussNewton);
  EXPECT_EQ(s.external_controller.kind, ExternalControllerKind::kNone);
  EXPECT_EQ(s.path.segment_switching, ppfc::problems::SegmentSwitching::kEndPlane);
  EXPECT_EQ(s.simulation.start.mode, StartMode::kExplicit);
  EXPECT_EQ(std::string(enum_name(ppfc::nlp::HessianChoice::kQuasiNewton)), "quasi_newton");
  EXPECT_EQ(std::string(to_string(PathSource::kFillet)), "fillet");
  EXPECT_EQ(parse_enum<ExternalControllerKind>("contact_force", "k"),
            ExternalControllerKind::kContactForce);
  try {
    (void)parse_enum<ControllerKind>("mpc", "--controller");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "--controller: unknown value \"mpc\" (known: ppfc, tracking)");
  }
  EXPECT_NE(error_of(R"({"solver": {"hessian": "bfgs"}})")
                .find("solver.hessian: unknown value \"bfgs\" (known: auto, exact, "
                      "gauss_newton, quasi_newton)"),
            std::string::npos);
}

// Issue 16: a repeated key is refused (the DOM kept the last); run lengths and tool
// offsets are bounded.
TEST(Scenario, HostileValuesAreRefused) {
  EXPECT_THAT(error_of(R"({"ocp": {"hp": -3, "hp": 8}})"),
              HasSubstr("test.json: ocp.hp: duplicate key"));
  EXPECT_THAT(error_of(R"({"ocp": {"costs": [{}, {"term": "a", "term": "b"}]}})"),
              HasSubstr("test.json: ocp.costs[1].term: duplicate key"));
  EXPECT_THAT(error_of(R"({"simulation": {"dt": 1e-12}})"),
              HasSubstr("simulation.dt: gives ocp.dt / simulation.dt = 10000000000"));
  EXPECT_THAT(error_of(R"({"simulation": {"duration": 1e300}})"),
              HasSubstr("simulation.duration: gives simulation.duration / ocp.dt"));
  EXPECT_THAT(error_of(R"({"robot": {"tool": {"x": -11}}})"),
              HasSubstr("robot.tool.x: must be within [-10, 10] m, got -11"));
  EXPECT_EQ(error_of(with("/simulation/dt", 2e-6)), "(no error)");  // 5000 substeps
}

}  // namespace
