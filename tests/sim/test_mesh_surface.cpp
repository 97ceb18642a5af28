// MeshSurface / PointCloudSurface against the analytic surfaces they were made from:
// closest point, signed distance, normals and rays within the mesh's chordal error; the
// readers' refusals and repairs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "ppfc/sim/mesh.hpp"
#include "ppfc/sim/mesh_shapes.hpp"
#include "ppfc/sim/mesh_surface.hpp"
#include "ppfc/sim/surface.hpp"
#include "scratch_dir.hpp"

namespace {

using namespace ppfc::sim;  // NOLINT
using Eigen::Vector3d;

constexpr double kR = 0.04;
const Vector3d kAxisPoint(0.45, 0.0, 0.36);

std::filesystem::path temp(const std::string& name) {
  return ::ppfc::testing::scratch_dir() / ("ppfc_mesh_test_" + name);
}

// Points near the top of the cylinder, 0-3 mm off it, and directions for rays.
std::vector<Vector3d> probes(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.6, 0.6), y(-0.03, 0.03), d(-0.003, 0.003);
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double phi = u(rng);
    const double r = kR + d(rng);
    out.push_back(kAxisPoint + Vector3d(r * std::sin(phi), y(rng), r * std::cos(phi)));
  }
  return out;
}

TEST(MeshSurface, CylinderMatchesTheAnalyticOneWithinTheChordalError) {
  constexpr int kAround = 720;
  const MeshSurface mesh(make_cylinder_mesh(kR, kAxisPoint, Vector3d::UnitY(), 0.1, kAround, 50));
  const Cylinder exact(kR, kAxisPoint, Vector3d::UnitY());
  const double chordal = kR * (1 - std::cos(std::numbers::pi / kAround));  // 0.38 um
  double worst_d = 0, worst_n = 0, worst_ray = 0;
  for (const Vector3d& p : probes(500, 1)) {
    worst_d = std::max(worst_d, std::abs(mesh.signed_distance(p) - exact.signed_distance(p)));
    worst_n = std::max(worst_n, angle_between_deg(mesh.normal_at(p), exact.normal_at(p)));
    // A ray from 5 mm above towards the axis, off the normal by up to ~30 degrees.
    const Vector3d o = p + 0.005 * exact.normal_at(p);
    const Vector3d dir = -exact.normal_at(p) + Vector3d(0.3, 0.2, 0.0);
    double t1 = 0, t2 = 0;
    Vector3d h1, h2, n1, n2;
    ASSERT_TRUE(mesh.intersect_ray(o, dir, t1, h1, n1));
    ASSERT_TRUE(exact.intersect_ray(o, dir, t2, h2, n2));
    worst_ray = std::max(worst_ray, (h1 - h2).norm() * std::abs(n2.dot(dir.normalized())));
    worst_n = std::max(worst_n, angle_between_deg(n1, n2));
  }
  EXPECT_LE(worst_d, chordal * 1.01);
  EXPECT_GT(worst_d, 0.0);  // a mesh is not the cylinder: the check can fail
  EXPECT_LE(worst_ray, chordal * 1.01 + 1e-9);
  // Interpolated vertex normals are exact at the vertices; 3 mm off the surface the foot
  // on a flat facet shifts by d / R of the half facet angle (0.25 deg): 0.019 deg.
  EXPECT_LT(worst_n, 0.25 * 0.003 / kR * 1.1 + 0.001);
}

// The largest distance of a triangle from the sphere through its vertices.
double sphere_chordal_error(const TriangleMesh& m, const Vector3d& c, double R) {
  double worst = 0;
  for (const auto& t : m.triangles) {
    const Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &d = m.vertices[t[2]];
    const Vector3d n = (b - a).cross(d - a).normalized();
    worst = std::max(worst, R - std::abs(n.dot(a - c)));  // centre to the triangle's plane
  }
  return worst;
}

TEST(MeshSurface, SphereClosestPointsNormalsAndRays) {
  const Vector3d c(0.45, 0.0, 0.35);
  constexpr double R = 0.05;
  TriangleMesh m = make_sphere_mesh(c, R, 120);
  EXPECT_EQ(m.report.boundary_edges, 0u);  // closed: the cube's seams were merged
  EXPECT_EQ(m.report.components, 1u);
  const double chordal = sphere_chordal_error(m, c, R);
  const MeshSurface mesh(std::move(m));
  const Ellipsoid exact(c, Vector3d::Constant(R));
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  double worst_d = 0, worst_n = 0, worst_ray = 0;
  for (int i = 0; i < 500; ++i) {
    const Vector3d dir = Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Vector3d p = c + (R + 0.004 * (i % 5 - 2) / 2.0) * dir;
    worst_d = std::max(worst_d, std::abs(mesh.signed_distance(p) - exact.signed_distance(p)));
    worst_n = std::max(worst_n, angle_between_deg(mesh.normal_at(p), exact.normal_at(p)));
    const MeshSurface::ClosestPoint cp = mesh.closest_point(p);
    EXPECT_NEAR((cp.point - c).norm(), R, chordal * 1.01);
    double t = 0;
    Vector3d h, n;
    const Vector3d o = c + 1.2 * R * dir;
    ASSERT_TRUE(mesh.intersect_ray(o, -dir, t, h, n));
    worst_ray = std::max(worst_ray, std::abs((h - c).norm() - R));
  }
  EXPECT_LE(worst_d, chordal * 1.01);
  EXPECT_LE(worst_ray, chordal * 1.01);
  EXPECT_LT(worst_n, 0.05);
  EXPECT_LT(mesh.signed_distance(c), -0.9 * R);  // the centre is inside
}

TEST(MeshSurface, ProjectionParametrisationIsTheHeightField) {
  const Vector3d c(0.45, 0.0, 0.35);
  const MeshSurface mesh(make_sphere_mesh(c, 0.05, 100),
                         ProjectionFrame{c, Vector3d::UnitZ(), Vector3d::UnitX()});
  const Ellipsoid exact(c, Vector3d::Constant(0.05));  // point(u, v): the same height field
  for (double u : {-0.02, 0.0, 0.013}) {
    for (double v : {-0.015, 0.0, 0.02}) {
      EXPECT_LT((mesh.point(u, v) - exact.point(u, v)).norm(), 5e-6);
      EXPECT_LT(angle_between_deg(mesh.normal(u, v), exact.normal(u, v)), 0.05);
    }
  }
  EXPECT_FALSE(mesh.point(0.06, 0.0).allFinite());  // off the sphere: NaN
}

TEST(MeshIo, FormatsRoundTripAndRepairsAreCounted) {
  const TriangleMesh m = make_cylinder_mesh(kR, kAxisPoint, Vector3d::UnitY(), 0.05, 36, 4);
  write_ply(temp("c.ply"), m);
  write_stl(temp("c.stl"), m);
  write_obj(temp("c.obj"), m);
  for (const char* f : {"c.ply", "c.stl", "c.obj"}) {
    const TriangleMesh r = read_mesh(temp(f));
    EXPECT_EQ(r.triangles.size(), m.triangles.size()) << f;
    EXPECT_EQ(r.vertices.size(), m.vertices.size()) << f;  // the STL soup is welded
    EXPECT_EQ(r.report.triangles_flipped, 0u) << f;
    EXPECT_EQ(r.report.boundary_edges, 2u * 36u) << f;  // the two open ends
  }
  // Ascii STL with a duplicate, a degenerate and a flipped triangle.
  std::ofstream(temp("bad.stl")) << "solid x\n"
                                    "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 "
                                    "0\nvertex 0 1 0\nendloop\nendfacet\n"
                                    "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 "
                                    "0\nvertex 0 1 0\nendloop\nendfacet\n"
                                    "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 2 0 "
                                    "0\nvertex 2 1 0\nendloop\nendfacet\n"
                                    "facet normal 0 0 1\nouter loop\nvertex 1 1 0\nvertex 2 1 "
                                    "0\nvertex 1 0 0\nendloop\nendfacet\n"
                                    "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 "
                                    "0\nvertex 0 1 0\nendloop\nendfacet\n"
                                    "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 0 "
                                    "0\nvertex 0 1 0\nendloop\nendfacet\n"
                                    "endsolid x\n";
  const TriangleMesh r = read_mesh(temp("bad.stl"));
  EXPECT_EQ(r.report.duplicates_removed, 1u);
  EXPECT_EQ(r.report.degenerate_removed, 1u);
  EXPECT_EQ(r.report.triangles_flipped, 1u);  // the 4th ran clockwise
  EXPECT_EQ(r.triangles.size(), 4u);
  for (const auto& t : r.triangles) {
    const Vector3d n =
        (r.vertices[t[1]] - r.vertices[t[0]]).cross(r.vertices[t[2]] - r.vertices[t[0]]);
    EXPECT_GT(n.z(), 0.0);
  }
}

void expect_refused(const std::string& name, const std::string& content, const std::string& what) {
  std::ofstream(temp(name), std::ios::binary) << content;
  try {
    (void)read_mesh(temp(name));
    ADD_FAILURE() << name << " was accepted";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find(temp(name).string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(MeshIo, BadFilesAreRefusedNamingFileAndProblem) {
  expect_refused("empty.stl", "", "empty");
  expect_refused("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "not finite");
  expect_refused("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "out of range");
  expect_refused("noface.obj", "v 0 0 0\nv 1 0 0\n", "no triangles");
  expect_refused("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "degenerate");
  std::string stl(80, ' ');
  const std::uint32_t huge = 4000000000u;
  stl.append(reinterpret_cast<const char*>(&huge), 4);  // NOLINT
  expect_refused("huge.stl", stl, "more than the limit");
  const std::uint32_t ten = 10;
  std::string truncated(80, ' ');
  truncated.append(reinterpret_cast<const char*>(&ten), 4);  // NOLINT
  truncated.append(100, '\0');
  expect_refused("truncated.stl", truncated, "truncated");
  expect_refused("short.ply",
                 "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\n"
                 "property float y\nproperty float z\nend_header\nabc",
                 "truncated");
  expect_refused("x.dae", "<xml/>", "unknown mesh format");
}

TEST(MeshIo, ObjPolygonsNegativeIndicesNonManifoldEdges) {
  // A quad (fan-split), a triangle by negative indices, and three triangles on one edge.
  std::ofstream(temp("poly.obj")) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2/2 3/3 4/4\n"
                                     "v 0 0 1\nf -5 -4 -1\nv 1 0 -1\nf 1 2 6\n";
  const TriangleMesh m = read_mesh(temp("poly.obj"));
  EXPECT_EQ(m.report.triangles_read, 4u);
  EXPECT_EQ(m.report.non_manifold_edges, 1u);  // edge 1-2 has three triangles
}

TEST(MeshIo, PointCloudFiles) {
  PointCloud c;
  for (int i = 0; i < 20; ++i) {
    c.points.emplace_back(0.001 * i, 0.002 * (i % 3), 0.0);
    c.normals.push_back(Vector3d::UnitZ());
  }
  write_ply(temp("cloud.ply"), c);
  const PointCloud r = read_point_cloud(temp("cloud.ply"));
  ASSERT_EQ(r.points.size(), 20u);
  EXPECT_EQ(r.normals.size(), 20u);
  EXPECT_EQ(r.points[7], c.points[7]);
  {
    std::ofstream xyz(temp("cloud.xyz"));
    for (int i = 0; i < 20; ++i) xyz << i << " " << i % 3 << " 0   # mm\n";
  }
  const PointCloud mm = read_point_cloud(temp("cloud.xyz"), 1e-3);
  EXPECT_DOUBLE_EQ(mm.points[5].x(), 0.005);
  EXPECT_TRUE(mm.normals.empty());
  auto refused = [](const std::string& name, const std::string& text, const std::string& what) {
    std::ofstream(temp(name)) << text;
    try {
      (void)read_point_cloud(temp(name));
      ADD_FAILURE() << name;
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  {  // ascii PLY, columns in another order, an extra property
    std::ofstream ply(temp("ascii.ply"));
    ply << "ply\nformat ascii 1.0\ncomment x\nelement vertex 16\nproperty float nz\nproperty float "
           "z\n"
           "property uchar red\nproperty float y\nproperty float x\nproperty float nx\n"
           "property float ny\nend_header\n";
    for (int i = 0; i < 16; ++i) ply << "2 " << i << " 255 0.5 0.25 0 0\n";
  }
  const PointCloud a = read_point_cloud(temp("ascii.ply"));
  EXPECT_EQ(a.points[3], Vector3d(0.25, 0.5, 3.0));
  EXPECT_EQ(a.normals[3], Vector3d::UnitZ());
  refused("few.xyz", "0 0 0\n1 0 0\n", "at least 16 points");
  refused("bad.xyz", "0 0 0\n1 0\n", "line 2: expected 3 or 6 numbers");
  refused("zero.xyz", "0 0 0 0 0 0\n", "zero or non-finite normal");
  refused("mixed.xyz", "0 0 0 0 0 1\n1 0 0\n", "normals on some lines only");
}

TEST(PointCloudSurface, EstimatedNormalsAreOrientedAndTheSurfaceAveragesNoise) {
  const TriangleMesh m = make_cylinder_mesh(kR, kAxisPoint, Vector3d::UnitY(), 0.1, 720, 100);
  const Cylinder exact(kR, kAxisPoint, Vector3d::UnitY());
  PointCloud cloud = scan_from_above(m, 0.42, 0.48, -0.03, 0.03, 0.0005, 1e-4, 7);
  ASSERT_GT(cloud.points.size(), 10000u);
  const PointCloudSurface s(
      cloud, ProjectionFrame{Vector3d(0.45, 0, 0.40), Vector3d::UnitZ(), Vector3d::UnitX()});
  EXPECT_NEAR(s.spacing(), 0.0005, 0.0002);
  int flipped = 0;
  for (std::size_t i = 0; i < s.cloud().points.size(); ++i) {
    flipped += s.cloud().normals[i].dot(exact.normal_at(s.cloud().points[i])) < 0;
  }
  EXPECT_EQ(flipped, 0);
  double sum2 = 0;
  int n = 0;
  for (double u = -0.01; u <= 0.01; u += 0.002) {
    for (double v = -0.01; v <= 0.01; v += 0.002) {
      const Vector3d p = s.point(u, v);
      ASSERT_TRUE(p.allFinite());
      sum2 += std::pow(exact.signed_distance(p), 2);
      ++n;
      EXPECT_LT(angle_between_deg(s.normal(u, v), exact.normal_at(p)), 3.0);
    }
  }
  // 0.1 mm of noise per point, averaged over ~32 neighbours: well below it.
  EXPECT_LT(std::sqrt(sum2 / n), 4e-5);
  EXPECT_FALSE(s.point(0.05, 0.0).allFinite());  // beyond the scanned strip
}

}  // namespace
