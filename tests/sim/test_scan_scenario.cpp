// surface.shape "scan" in a scenario (docs/scenario.md): read strictly, written back
// resolved, the world built from the file (nominal = scan, true = scan moved).
#include <gtest/gtest.h>

#include <filesystem>

#include "ppfc/sim/mesh_shapes.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "scratch_dir.hpp"

namespace {

using namespace ppfc::sim;  // NOLINT
namespace fs = std::filesystem;

fs::path folder() {
  static const fs::path d = [] {
    const fs::path p = ::ppfc::testing::scratch_dir() / "ppfc_scan_scenario_test";
    fs::create_directories(p);
    write_ply(p / "arm.ply", make_cylinder_mesh(0.04, Eigen::Vector3d(0.45, 0, 0.36),
                                                Eigen::Vector3d::UnitY(), 0.1, 360, 40));
    return p;
  }();
  return d;
}

std::string expect_error(const std::string& text) {
  try {
    (void)parse_scenario(text, "s.json", folder());
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

TEST(ScanScenario, ReadsWritesAndBuildsTheWorld) {
  const Scenario s = parse_scenario(
      R"({"surface": {"shape": "scan", "scan": {"file": "arm.ply"}}})", "s.json", folder());
  EXPECT_EQ(s.surface.scan.file, (folder() / "arm.ply").lexically_normal().string());
  const Scenario back = parse_scenario(to_json(s), "back.json");
  EXPECT_EQ(back.surface.scan.file, s.surface.scan.file);
  EXPECT_EQ(to_json(back), to_json(s));
  const auto nominal = make_nominal_surface(s);
  EXPECT_EQ(nominal->kind(), "mesh");
  const auto truth = make_true_surface(s, nominal);
  // The true skin is 2 mm lower at the pivot (the default calibration error).
  EXPECT_NEAR(truth->signed_distance(Eigen::Vector3d(0.45, 0, 0.40)), 0.002, 1e-5);
  const ppfc::problems::Path path = make_path(s);
  // The default 28 x 28 mm raster in the projection frame: its lines span 28 mm of x,
  // 28.9 mm of arc on the 40 mm cylinder, hence 30 points per line, not 29.
  EXPECT_EQ(path.num_points(), 15u * 30u);
}

TEST(ScanScenario, BadKeysAndFilesAreNamed) {
  EXPECT_NE(expect_error(R"({"surface": {"shape": "scan"}})").find("surface.scan.file: required"),
            std::string::npos);
  EXPECT_NE(expect_error(R"({"surface": {"shape": "scan", "scan": {"file": "arm.ply", "x": 1}}})")
                .find("surface.scan.x: unknown key"),
            std::string::npos);
  const std::string missing =
      expect_error(R"({"surface": {"shape": "scan", "scan": {"file": "none.stl"}}})");
  EXPECT_NE(missing.find("none.stl"), std::string::npos) << missing;
  const std::string frame = expect_error(
      R"({"surface": {"shape": "scan", "scan": {"file": "arm.ply", "frame": {"u_direction": [0, 0, 2]}}}})");
  EXPECT_NE(frame.find("surface.scan.frame.u_direction"), std::string::npos) << frame;
  // A raster reaching past the arm's side (x up to 44 mm, radius 40 mm) is refused when
  // it is planned (building the world), naming path.raster.
  const Scenario s = parse_scenario(
      R"({"surface": {"shape": "scan", "scan": {"file": "arm.ply"}}, "path": {"raster": {"center_u": 0.03}}})",
      "s.json", folder());
  try {
    (void)make_path(s);
    ADD_FAILURE() << "planned";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("path.raster: the raster area leaves"), std::string::npos)
        << e.what();
  }
}

}  // namespace
