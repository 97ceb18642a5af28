// The planner on meshes the test makes (a cylinder and a sphere) reproduces the
// analytic raster (issue 19: within 0.01 mm and 0.1 degree); spiral and contour stay
// on the surface at the print height; bad regions and sparse clouds are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "ppfc/problems/path.hpp"
#include "ppfc/sim/mesh_shapes.hpp"
#include "ppfc/sim/planner.hpp"
#include "ppfc/sim/raster.hpp"

namespace {

using namespace ppfc::sim;  // NOLINT
using Eigen::Vector3d;

struct Deviation {
  double position = 0.0;  // [m]
  double axis_deg = 0.0;
};

// Infinite when the point counts differ.
Deviation compare(const Raster& a, const Raster& b) {
  Deviation d;
  if (a.points.size() != b.points.size()) return {1e300, 1e300};
  for (std::size_t i = 0; i < std::min(a.points.size(), b.points.size()); ++i) {
    d.position = std::max(d.position, (a.points[i] - b.points[i]).norm());
    d.axis_deg = std::max(d.axis_deg, angle_between_deg(a.axes[i], b.axes[i]));
  }
  return d;
}

TEST(Planner, CylinderMeshReproducesTheAnalyticRaster) {
  const double R = 0.04;
  const Vector3d axis_point(0.45, 0.0, 0.36);
  const Cylinder exact(R, axis_point, Vector3d::UnitY());  // u = 0 on top, u towards +x
  const RasterOptions ro;                                  // the default 28 x 28 mm raster
  const Raster reference = generate_raster(exact, ro);
  const MeshSurface mesh(
      make_cylinder_mesh(R, axis_point, Vector3d::UnitY(), 0.08, 720, 80),
      ProjectionFrame{Vector3d(0.45, 0, 0.40), Vector3d::UnitZ(), Vector3d::UnitX()});
  PlanOptions po;
  // The same lines: u is arc length on the cylinder, x = R sin(u / R) in the frame.
  po.width = 2 * R * std::sin(ro.area_width / (2 * R));
  po.length = ro.area_length;
  const Raster planned = plan_pattern(mesh, po);
  const Deviation d = compare(planned, reference);
  EXPECT_EQ(planned.points.size(), reference.points.size());
  EXPECT_LT(d.position, 1e-5);
  EXPECT_LT(d.axis_deg, 0.1);
  EXPECT_GT(d.position, 0.0);  // a mesh, not the cylinder
  std::cout << "cylinder mesh: " << d.position * 1e3 << " mm, " << d.axis_deg << " deg\n";
  // The coarser the mesh the larger the deviation: a 60-facet tube misses the bound.
  const MeshSurface coarse(
      make_cylinder_mesh(R, axis_point, Vector3d::UnitY(), 0.08, 60, 8),
      ProjectionFrame{Vector3d(0.45, 0, 0.40), Vector3d::UnitZ(), Vector3d::UnitX()});
  EXPECT_GT(compare(plan_pattern(coarse, po), reference).position, 1e-5);
}

TEST(Planner, SphereMeshReproducesTheAnalyticRaster) {
  const Vector3d c(0.45, 0.0, 0.35);
  const double R = 0.05;
  const Ellipsoid exact(c, Vector3d::Constant(R));  // (u, v): the local x, y, as the frame
  const RasterOptions ro;
  const Raster reference = generate_raster(exact, ro);
  const MeshSurface mesh(make_sphere_mesh(c, R, 150),
                         ProjectionFrame{c, Vector3d::UnitZ(), Vector3d::UnitX()});
  const Raster planned = plan_pattern(mesh, PlanOptions{});
  const Deviation d = compare(planned, reference);
  EXPECT_EQ(planned.points.size(), reference.points.size());
  std::cout << "sphere mesh: " << d.position * 1e3 << " mm, " << d.axis_deg << " deg\n";
  // Lines along v from another corner, on a 20 x 28 mm region: the same correspondence.
  RasterOptions rv;
  rv.lines_along = LineDirection::kV;
  rv.start_corner = StartCorner::kMaxUMinV;
  rv.area_width = 0.028;   // along the lines (v)
  rv.area_length = 0.020;  // across (u)
  PlanOptions pv;
  pv.lines_along = LineDirection::kV;
  pv.start_corner = StartCorner::kMaxUMinV;
  pv.width = 0.020;   // along u
  pv.length = 0.028;  // along v
  const Deviation dv = compare(plan_pattern(mesh, pv), generate_raster(exact, rv));
  EXPECT_LT(dv.position, 1e-5);
  EXPECT_LT(dv.axis_deg, 0.1);
  EXPECT_LT(d.position, 1e-5);
  EXPECT_LT(d.axis_deg, 0.1);
}

void expect_on_surface(const Raster& r, const Surface& exact, const PlanOptions& o) {
  ASSERT_GT(r.points.size(), 10u);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_NEAR(exact.signed_distance(r.points[i]), o.height, 5e-6);
    EXPECT_LT(angle_between_deg(-r.axes[i], exact.normal_at(r.points[i])), 0.1);
    if (i > 0 && r.line[i] == r.line[i - 1]) {  // spaced on the surface, not at the height
      const Vector3d a = r.points[i] + o.height * r.axes[i];
      const Vector3d b = r.points[i - 1] + o.height * r.axes[i - 1];
      EXPECT_LE((a - b).norm(), o.point_spacing * (1 + 1e-4));
    }
  }
}

TEST(Planner, SpiralAndContourLieOnTheSurfaceAndLoadAsPaths) {
  const Vector3d c(0.45, 0.0, 0.35);
  const Ellipsoid exact(c, Vector3d::Constant(0.05));
  const MeshSurface mesh(make_sphere_mesh(c, 0.05, 150),
                         ProjectionFrame{c, Vector3d::UnitZ(), Vector3d::UnitX()});
  for (PlanPattern p : {PlanPattern::kSpiral, PlanPattern::kContour}) {
    PlanOptions o;
    o.pattern = p;
    const Raster r = plan_pattern(mesh, o);
    expect_on_surface(r, exact, o);
    // The spiral ends on the inscribed circle, the contour starts on the boundary.
    const Eigen::Vector2d uv = p == PlanPattern::kSpiral ? r.uv.back() : r.uv.front();
    EXPECT_NEAR(p == PlanPattern::kSpiral ? uv.norm() : uv.cwiseAbs().maxCoeff(), 0.014, 1e-9);
    const auto file = std::filesystem::temp_directory_path() / "ppfc_planner_path.csv";
    ppfc::problems::write_path_csv(plan_path(mesh, o), file);
    EXPECT_EQ(ppfc::problems::load_path_csv(file).num_points(), r.points.size());
  }
}

TEST(Planner, RegionsOffTheSurfaceAndSparseCloudsAreRefused) {
  const Vector3d c(0.45, 0.0, 0.35);
  const MeshSurface mesh(make_sphere_mesh(c, 0.05, 40),
                         ProjectionFrame{c, Vector3d::UnitZ(), Vector3d::UnitX()});
  PlanOptions o;
  o.center_u = 0.045;  // the region reaches past the sphere's rim
  try {
    (void)plan_pattern(mesh, o);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leaves the"), std::string::npos) << e.what();
  }
  const PointCloud cloud = scan_from_above(
      make_cylinder_mesh(0.04, Vector3d(0.45, 0, 0.36), Vector3d::UnitY(), 0.1, 360, 50), 0.43,
      0.47, -0.02, 0.02, 0.002, 0.0, 1);
  const PointCloudSurface sparse(
      cloud, ProjectionFrame{Vector3d(0.45, 0, 0.40), Vector3d::UnitZ(), Vector3d::UnitX()});
  o = PlanOptions{};
  o.width = o.length = 0.01;
  try {
    (void)plan_pattern(sparse, o);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too sparse"), std::string::npos) << e.what();
  }
  o.point_spacing = 0.003;  // coarser than the cloud: planned
  EXPECT_NO_THROW((void)plan_pattern(sparse, o));
}

}  // namespace
