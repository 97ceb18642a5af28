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
#include "scratch_dir.hpp"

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
    const auto file = ::ppfc::testing::scratch_dir() / "ppfc_planner_path.csv";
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

// A flat fan of `n` triangles (an annulus when r_in > 0) around (cu, cv) at height z:
// a region patch whose outline is known exactly (a 256-gon: within 0.8 um of the circle).
TriangleMesh disc_patch(double cu, double cv, double z, double r_out, double r_in = 0.0,
                        int n = 256) {
  TriangleMesh m;
  const auto ring = [&](double r) {
    for (int k = 0; k < n; ++k) {
      const double t = 2 * M_PI * k / n;
      m.vertices.emplace_back(cu + r * std::cos(t), cv + r * std::sin(t), z);
    }
  };
  const auto idx = [&](int ring_index, int k) {
    return static_cast<std::uint32_t>(ring_index * n + (k % n) + (r_in > 0.0 ? 0 : 1));
  };
  if (r_in > 0.0) {
    ring(r_in);
    ring(r_out);
    for (int k = 0; k < n; ++k) {
      m.triangles.push_back({idx(0, k), idx(1, k), idx(1, k + 1)});
      m.triangles.push_back({idx(0, k), idx(1, k + 1), idx(0, k + 1)});
    }
  } else {
    m.vertices.emplace_back(cu, cv, z);
    ring(r_out);
    for (int k = 0; k < n; ++k) m.triangles.push_back({0, idx(0, k), idx(0, k + 1)});
  }
  return m;
}

// A region given as a mesh patch (issue 19): the raster's lines end on the patch's
// outline (here a 256-gon of radius 10.5 mm off the frame's origin, so the line ends are
// known: u = cu +- sqrt(r^2 - (v - cv)^2)), `spacing` apart and centred across it, in
// alternate directions from the start corner with right-angle turns, on the main surface (a sphere)
// at the print height. A ring-shaped patch (two pieces under a line) and a spiral are refused.
TEST(Planner, RegionFromAMeshPatchEndsTheLinesOnItsOutline) {
  const Vector3d c(0.45, 0.0, 0.35);
  const ProjectionFrame frame{c, Vector3d::UnitZ(), Vector3d::UnitX()};
  const MeshSurface sphere(make_sphere_mesh(c, 0.05, 40), frame);
  const double cu = 0.003, cv = 0.002, r = 0.0105;
  PlanOptions o;
  o.region_patch =
      std::make_shared<MeshSurface>(disc_patch(c.x() + cu, c.y() + cv, c.z() + 0.06, r), frame);
  const Raster plan = plan_pattern(sphere, o);
  ASSERT_EQ(plan.num_lines, 11);  // floor(21 mm / 2 mm) gaps: v = cv - 10 mm ... cv + 10 mm
  for (int l = 0; l < plan.num_lines; ++l) {
    std::vector<std::size_t> at;
    for (std::size_t i = 0; i < plan.line.size(); ++i) {
      if (plan.line[i] == l) at.push_back(i);
    }
    ASSERT_GE(at.size(), 2u) << "line " << l;
    // Line l's half length, and at each turn the shorter of the two lines' (right-angle
    // turns: the longer line gives up the difference).
    const auto half_of = [&](int k) {
      const double dv = -0.010 + 0.002 * k;
      return std::sqrt(r * r - dv * dv);
    };
    const double v = cv - 0.010 + 0.002 * l;
    const double half_start = l == 0 ? half_of(0) : std::min(half_of(l), half_of(l - 1));
    const double half_end = l == 10 ? half_of(10) : std::min(half_of(l), half_of(l + 1));
    const Eigen::Vector2d first = plan.uv[at.front()], last = plan.uv[at.back()];
    EXPECT_NEAR(first.y(), v, 1e-9) << "line " << l;
    EXPECT_NEAR(last.y(), v, 1e-9) << "line " << l;
    const double start = l % 2 == 0 ? cu - half_start : cu + half_start;
    const double end = l % 2 == 0 ? cu + half_end : cu - half_end;
    // The 256-gon lies up to r (1 - cos(pi / 256)) inside the circle: along the line that
    // is r / (half length) times more; plus the outline's bisection (1e-7 m).
    const double poly = r * (1 - std::cos(M_PI / 256)) * r;
    EXPECT_NEAR(first.x(), start, poly / half_start + 2e-7) << "line " << l;
    EXPECT_NEAR(last.x(), end, poly / half_end + 2e-7) << "line " << l;
    if (l > 0) {  // the step from the previous line's end runs straight across
      EXPECT_NEAR(plan.uv[at.front() - 1].x(), first.x(), 1e-12) << "line " << l;
    }
    for (std::size_t i : at) {
      EXPECT_NEAR(sphere.signed_distance(plan.points[i]), o.height, 2e-5) << "line " << l;
    }
  }
  o.region_patch = std::make_shared<MeshSurface>(
      disc_patch(c.x() + cu, c.y() + cv, c.z() + 0.06, r, 0.004), frame);
  try {
    (void)plan_pattern(sphere, o);
    ADD_FAILURE() << "a ring-shaped patch was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("two or more pieces"), std::string::npos) << e.what();
  }
  o.pattern = PlanPattern::kSpiral;
  EXPECT_THROW((void)plan_pattern(sphere, o), std::invalid_argument);
}

}  // namespace
