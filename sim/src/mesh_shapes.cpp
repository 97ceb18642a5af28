// The project's own meshes and scans (ppfc/sim/mesh_shapes.hpp).
#include "ppfc/sim/mesh_shapes.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "ppfc/sim/mesh_surface.hpp"

namespace ppfc::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// A tube from a section radius r(phi, s), s in [0, 1] along the axis: the grid of
// `around` x (`along` + 1) vertices, quads split along alternating diagonals.
template <class Point>
TriangleMesh tube(int around, int along, Point point) {
  if (around < 3 || along < 1) throw std::invalid_argument("tube mesh: around >= 3, along >= 1");
  TriangleMesh m;
  for (int j = 0; j <= along; ++j) {
    for (int i = 0; i < around; ++i)
      m.vertices.push_back(point(2 * kPi * i / around, double(j) / along));
  }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * around + (i % around)); };
  for (int j = 0; j < along; ++j) {
    for (int i = 0; i < around; ++i) {
      // Outward for a section ordered counter-clockwise about +axis.
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  m.report.triangles_read = m.triangles.size();
  clean_mesh(m, "tube mesh");
  return m;
}

}  // namespace

TriangleMesh make_cylinder_mesh(double radius, const Eigen::Vector3d& center,
                                const Eigen::Vector3d& axis, double length, int around, int along) {
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d r =
      (std::abs(a.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX())
          .cross(a)
          .cross(a)
          .normalized() *
      -1.0;
  const Eigen::Vector3d b = a.cross(r);
  return tube(around, along, [&](double phi, double s) {
    return Eigen::Vector3d(center + (s - 0.5) * length * a +
                           radius * (std::cos(phi) * r + std::sin(phi) * b));
  });
}

TriangleMesh make_sphere_mesh(const Eigen::Vector3d& center, double radius, int n) {
  if (n < 1) throw std::invalid_argument("sphere mesh: n >= 1");
  TriangleMesh m;
  for (int face = 0; face < 6; ++face) {
    const int axis = face / 2;
    const double sign = face % 2 ? -1.0 : 1.0;
    // (e1, e2, sign e_axis) right handed, so the quads run counter-clockwise outside.
    // Grid values (2i - n) / n: -s(i) == s(n - i) exactly, so the faces' shared edges
    // have bit-identical vertices (merged by clean_mesh).
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        Eigen::Vector3d c;
        c[axis] = sign;
        c[a1] = static_cast<double>(2 * i - n) / n;
        c[a2] = sign * static_cast<double>(2 * j - n) / n;
        m.vertices.push_back(center + radius * c.normalized());
      }
    }
    auto id = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  }
  m.report.triangles_read = m.triangles.size();
  clean_mesh(m, "sphere mesh");  // merges the cube's shared edges
  return m;
}

TriangleMesh make_forearm_mesh(const Eigen::Vector3d& center, int around, int along) {
  constexpr double kLength = 0.2, kA = 0.045, kB = 0.035, kTaper = 0.15;
  return tube(around, along, [&](double phi, double s) {
    const double y = (s - 0.5) * kLength;
    const double taper = 1.0 - kTaper * s;
    // Angle measured from +z towards +x (counter-clockwise about +y).
    auto bump = [&](double phi0, double y0, double amp, double wphi, double wy) {
      const double dphi = std::remainder(phi - phi0, 2 * kPi);
      return amp * std::exp(-0.5 * (dphi * dphi / (wphi * wphi) + (y - y0) * (y - y0) / (wy * wy)));
    };
    const double scale =
        taper * (1.0 + bump(0.0, -0.02, 0.06, 0.5, 0.04) + bump(1.4, 0.04, 0.04, 0.35, 0.03));
    return Eigen::Vector3d(
        center + Eigen::Vector3d(scale * kA * std::sin(phi), y, scale * kB * std::cos(phi)));
  });
}

PointCloud scan_from_above(const TriangleMesh& mesh, double x0, double x1, double y0, double y1,
                           double spacing, double noise, std::uint64_t seed) {
  const MeshSurface surface{TriangleMesh(mesh)};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  PointCloud cloud;
  double top = -1e300;
  for (const auto& v : mesh.vertices) top = std::max(top, v.z());
  for (double y = y0; y <= y1 + 1e-12; y += spacing) {
    for (double x = x0; x <= x1 + 1e-12; x += spacing) {
      double t = 0.0;
      Eigen::Vector3d p, n;
      if (!surface.intersect_ray({x, y, top + 0.01}, -Eigen::Vector3d::UnitZ(), t, p, n)) continue;
      cloud.points.push_back(p + Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)));
    }
  }
  return cloud;
}

}  // namespace ppfc::sim
