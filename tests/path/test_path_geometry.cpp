// Hand-computed geometry of ppfc::problems::Path (method.md section 3) and the
// derivative of the interpolated axis against central finite differences.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "ppfc/problems/path.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using ppfc::problems::Path;
using ppfc::problems::PathError;
using ppfc::problems::Segment;

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;

void expect_near(const Vector3d& a, const Vector3d& b, double tol = kTol) {
  EXPECT_LE((a - b).norm(), tol) << "got " << a.transpose() << "\nexpected " << b.transpose();
}

TEST(PathRotation, RodriguesMatchesEigenAngleAxis) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3d axis = Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double angle = 3.0 * u(rng);
    const Vector3d v(u(rng), u(rng), u(rng));
    const Matrix3d ref = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    expect_near(ppfc::problems::rotate(axis, angle, v), ref * v);
    EXPECT_LE((ppfc::problems::rotation_matrix(axis, angle) - ref).norm(), kTol);
  }
}

TEST(PathRotation, PerpendicularUnitIsDeterministicAndPerpendicular) {
  const Vector3d v = Vector3d(0.3, -0.2, 0.9).normalized();
  const Vector3d a = ppfc::problems::perpendicular_unit(v);
  EXPECT_NEAR(a.norm(), 1.0, kTol);
  EXPECT_NEAR(a.dot(v), 0.0, kTol);
  expect_near(a, ppfc::problems::perpendicular_unit(v), 0.0);
  // z axis: smallest component is x (first on ties) -> z x x = y.
  expect_near(ppfc::problems::perpendicular_unit(Vector3d::UnitZ()), Vector3d::UnitY());
}

TEST(PathGeometry, StraightPathOnAPlane) {
  const Path path = Path::from_points({{0, 0, 0}, {1, 0, 0}, {3, 0, 0}},
                                      {{0, 0, 1}, {0, 0, 2}, {0, 0, 0.5}});  // normalised
  ASSERT_EQ(path.num_points(), 3u);
  ASSERT_EQ(path.num_segments(), 2u);
  EXPECT_DOUBLE_EQ(path.length(), 3.0);
  EXPECT_DOUBLE_EQ(path.arc_length(1, 0.5), 1.5);
  for (std::size_t k = 0; k < 2; ++k) {
    const Segment& s = path.segment(k);
    expect_near(s.e, Vector3d::UnitX());
    EXPECT_EQ(s.theta, 0.0);
    EXPECT_NEAR(s.r.norm(), 1.0, kTol);
    EXPECT_NEAR(s.r.dot(s.n), 0.0, kTol);
    expect_near(s.n_mid, Vector3d::UnitZ());
    expect_near(s.w, Vector3d(0, -1, 0));  // e x n = x x z = -y
    expect_near(path.axis(k), Vector3d::UnitZ());
  }
  EXPECT_DOUBLE_EQ(path.segment(0).length, 1.0);
  EXPECT_DOUBLE_EQ(path.segment(1).length, 2.0);
  EXPECT_DOUBLE_EQ(path.segment(1).arc_start, 1.0);

  const Vector3d p(1.7, 0.2, 0.3);  // offset by +0.2 along y, +0.3 along the axis
  const auto g = path.local_geometry(1, p);
  EXPECT_NEAR(g.lambda, 0.7, kTol);
  EXPECT_NEAR(g.gamma, 0.35, kTol);
  EXPECT_FALSE(g.gamma_clamped);
  EXPECT_NEAR(g.lateral_error, -0.2, kTol);  // the axis offset does not count
  EXPECT_NEAR(path.lateral_error(1, p), -0.2, kTol);
  expect_near(g.w, Vector3d(0, -1, 0));
  expect_near(path.lateral_error_gradient(1), Vector3d(0, -1, 0));
  expect_near(g.n_d, Vector3d::UnitZ());
  expect_near(path.desired_axis_at(1, p), Vector3d::UnitZ());
  EXPECT_EQ(g.dn_d_dp.norm(), 0.0);
  EXPECT_NEAR(path.progress(1, p), 0.7, kTol);
  expect_near(path.tangent(1), Vector3d::UnitX());
  expect_near(path.desired_point(1, 0.7), Vector3d(1.7, 0, 0));
}

TEST(PathGeometry, AxesRotatingAboutTheTangentOfAStraightLine) {
  // n_i = R(x, i beta) z = (0, -sin, cos): r_k = x = e_k, theta_k = beta.
  const double beta = 0.4;
  std::vector<Vector3d> pts, axes;
  for (int i = 0; i < 4; ++i) {
    pts.emplace_back(0.5 * i, 0, 0);
    axes.emplace_back(0, -std::sin(i * beta), std::cos(i * beta));
  }
  const Path path = Path::from_points(pts, axes);
  for (std::size_t k = 0; k < 3; ++k) {
    const Segment& s = path.segment(k);
    const double a = static_cast<double>(k) * beta;
    EXPECT_NEAR(s.theta, beta, kTol);
    expect_near(s.r, Vector3d::UnitX());
    expect_near(s.n_mid, Vector3d(0, -std::sin(a + beta / 2), std::cos(a + beta / 2)));
    expect_near(s.w, Vector3d::UnitX().cross(s.n_mid));
    for (double gamma : {0.0, 0.25, 0.5, 1.0}) {
      expect_near(path.desired_axis(k, gamma * 0.5),
                  Vector3d(0, -std::sin(a + gamma * beta), std::cos(a + gamma * beta)));
    }
  }
}

TEST(PathGeometry, QuarterCircleWithRadialAxes) {
  // Radius 2 in the xy plane, 3 segments; axes radial (outward). Consecutive axes
  // rotate about +z by dphi; the chord midpoint direction is radial at phi + dphi/2.
  const double radius = 2.0;
  const int m = 3;
  const double dphi = (kPi / 2) / m;
  std::vector<Vector3d> pts, axes;
  for (int i = 0; i <= m; ++i) {
    const double phi = i * dphi;
    pts.emplace_back(radius * std::cos(phi), radius * std::sin(phi), 0);
    axes.emplace_back(std::cos(phi), std::sin(phi), 0);
  }
  const Path path = Path::from_points(pts, axes);
  EXPECT_NEAR(path.length(), m * 2 * radius * std::sin(dphi / 2), kTol);
  for (std::size_t k = 0; k < static_cast<std::size_t>(m); ++k) {
    const Segment& s = path.segment(k);
    const double phi = static_cast<double>(k) * dphi;
    const double mid = phi + dphi / 2;
    EXPECT_NEAR(s.theta, dphi, kTol);
    expect_near(s.r, Vector3d::UnitZ());
    expect_near(s.e, Vector3d(-std::sin(mid), std::cos(mid), 0));
    EXPECT_NEAR(s.length, 2 * radius * std::sin(dphi / 2), kTol);
    expect_near(s.n_mid, Vector3d(std::cos(mid), std::sin(mid), 0));
    expect_near(s.w, Vector3d(0, 0, -1));
    expect_near(path.desired_axis(k, 0.0), Vector3d(std::cos(phi), std::sin(phi), 0));
    expect_near(path.desired_axis(k, 0.5 * s.length), Vector3d(std::cos(mid), std::sin(mid), 0));
    expect_near(path.desired_axis(k, s.length),
                Vector3d(std::cos(phi + dphi), std::sin(phi + dphi), 0));
    // Lateral error: height above the circle's plane, with sign -z.
    const Vector3d p = s.p + 0.3 * s.length * s.e + 0.05 * Vector3d::UnitZ() + 0.01 * s.n_mid;
    EXPECT_NEAR(path.lateral_error(k, p), -0.05, kTol);
  }
}

TEST(PathGeometry, QuarterCircleWithTiltingAxes) {
  // Circle of radius 1 in the xy plane; axes tilt about the circle's tangent by
  // alpha_i = i * beta: n_i = cos(alpha_i) z + sin(alpha_i) radial_i.
  const int m = 4;
  const double dphi = (kPi / 2) / m;
  const double beta = 0.15;
  std::vector<Vector3d> pts, axes;
  for (int i = 0; i <= m; ++i) {
    const double phi = i * dphi;
    const Vector3d radial(std::cos(phi), std::sin(phi), 0);
    pts.push_back(radial);
    axes.push_back(std::cos(i * beta) * Vector3d::UnitZ() + std::sin(i * beta) * radial);
  }
  const Path path = Path::from_points(pts, axes);
  for (std::size_t k = 0; k < static_cast<std::size_t>(m); ++k) {
    const Segment& s = path.segment(k);
    const Vector3d& n0 = axes[k];
    const Vector3d& n1 = axes[k + 1];
    const double a0 = static_cast<double>(k) * beta;
    const double a1 = a0 + beta;
    // n0 . n1 = cos a0 cos a1 + sin a0 sin a1 cos dphi
    const double cos_theta =
        std::cos(a0) * std::cos(a1) + std::sin(a0) * std::sin(a1) * std::cos(dphi);
    EXPECT_NEAR(s.theta, std::acos(cos_theta), 1e-10);
    EXPECT_NEAR(s.r.dot(n0), 0.0, kTol);
    EXPECT_NEAR(s.r.dot(n1), 0.0, kTol);
    EXPECT_GT(s.r.dot(n0.cross(n1)), 0.0);
    // gamma = 0, 1/2, 1: n_k, the normalised bisector, n_k+1.
    expect_near(path.desired_axis(k, 0.0), n0);
    expect_near(path.desired_axis(k, 0.5 * s.length), (n0 + n1).normalized());
    expect_near(path.desired_axis(k, s.length), n1);
    // n_m: the bisector projected onto the plane orthogonal to e_k.
    const Vector3d bis = (n0 + n1).normalized();
    expect_near(s.n_mid, (bis - s.e.dot(bis) * s.e).normalized());
    EXPECT_NEAR(s.n_mid.dot(s.e), 0.0, kTol);
    expect_near(s.w, s.e.cross(s.n_mid));
    EXPECT_NEAR(s.w.norm(), 1.0, kTol);
  }
}

TEST(PathGeometry, GammaIsClampedOutsideTheSegment) {
  const double beta = 0.6;
  const Path path =
      Path::from_points({{0, 0, 0}, {2, 0, 0}}, {{0, 0, 1}, {0, -std::sin(beta), std::cos(beta)}});
  const auto before = path.local_geometry(0, Vector3d(-0.5, 0.1, 0));
  EXPECT_TRUE(before.gamma_clamped);
  EXPECT_NEAR(before.gamma, -0.25, kTol);
  expect_near(before.n_d, Vector3d::UnitZ(), 0.0);
  EXPECT_EQ(before.dn_d_dp.norm(), 0.0);
  const auto after = path.local_geometry(0, Vector3d(2.5, 0.1, 0));
  EXPECT_TRUE(after.gamma_clamped);
  EXPECT_NEAR(after.gamma, 1.25, kTol);
  expect_near(after.n_d, path.axis(1), 0.0);
  EXPECT_EQ(after.dn_d_dp.norm(), 0.0);
  const auto inside = path.local_geometry(0, Vector3d(1.0, 0.1, 0));
  EXPECT_FALSE(inside.gamma_clamped);
  EXPECT_GT(inside.dn_d_dp.norm(), 0.0);
}

Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(PathGeometry, AxisJacobianMatchesCentralDifferences) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A random wavy path with axes varying by up to ~60 degrees per segment.
  std::vector<Vector3d> pts, axes;
  Vector3d p = Vector3d::Zero();
  Vector3d n = Vector3d::UnitZ();
  for (int i = 0; i < 40; ++i) {
    pts.push_back(p);
    axes.push_back(n);
    p += (0.002 + 0.02 * u(rng)) * random_unit(rng);
    n = (n + 0.8 * random_unit(rng)).normalized();
  }
  const Path path = Path::from_points(pts, axes);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t k = static_cast<std::size_t>(rng() % path.num_segments());
    const Segment& s = path.segment(k);
    const double gamma = 0.02 + 0.96 * u(rng);
    const Vector3d v = random_unit(rng);
    const Vector3d x = s.p + gamma * s.length * s.e + 0.01 * (v - s.e.dot(v) * s.e);
    const auto g = path.local_geometry(k, x);
    ASSERT_FALSE(g.gamma_clamped);
    const double h = 1e-5 * s.length;
    Matrix3d fd;
    for (int j = 0; j < 3; ++j) {
      const Vector3d dx = h * Vector3d::Unit(j);
      fd.col(j) = (path.desired_axis_at(k, x + dx) - path.desired_axis_at(k, x - dx)) / (2 * h);
    }
    const double scale = std::max(g.dn_d_dp.norm(), 1e-300);
    EXPECT_LE((g.dn_d_dp - fd).norm() / scale, 1e-6) << "k=" << k << " gamma=" << g.gamma;
    EXPECT_LE((path.desired_axis_jacobian(k, x) - g.dn_d_dp).norm(), 0.0);
    // Rows of the Jacobian keep n_d unit: n_d^T dn_d/dp = 0.
    EXPECT_LE((g.n_d.transpose() * g.dn_d_dp).norm(), 1e-9 * scale);
    // Lateral error gradient.
    for (int j = 0; j < 3; ++j) {
      const Vector3d dx = h * Vector3d::Unit(j);
      const double fdl = (path.lateral_error(k, x + dx) - path.lateral_error(k, x - dx)) / (2 * h);
      EXPECT_NEAR(fdl, g.w(j), 1e-7);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 400);
}

TEST(PathGeometry, ParallelAxes) {
  const Vector3d n = Vector3d(1, 1, 1).normalized();
  const Path path = Path::from_points({{0, 0, 0}, {1, -1, 0}, {2, -1, 1}}, {n, 3 * n, n});
  for (std::size_t k = 0; k < 2; ++k) {
    const Segment& s = path.segment(k);
    EXPECT_EQ(s.theta, 0.0);
    EXPECT_NEAR(s.r.norm(), 1.0, kTol);
    EXPECT_NEAR(s.r.dot(n), 0.0, kTol);
    expect_near(s.r, ppfc::problems::perpendicular_unit(n), 0.0);
    expect_near(path.desired_axis(k, 0.37 * s.length), n);
    // n_m = n projected orthogonally to e.
    expect_near(s.n_mid, (n - s.e.dot(n) * s.e).normalized());
    const Vector3d x = s.p + 0.5 * s.length * s.e + Vector3d(0.01, 0.02, -0.03);
    EXPECT_EQ(path.desired_axis_jacobian(k, x).norm(), 0.0);
  }
}

TEST(PathValidation, FromPointsErrors) {
  const auto expect_error = [](std::vector<Vector3d> pts, std::vector<Vector3d> axes,
                               const std::string& needle) {
    try {
      (void)Path::from_points(std::move(pts), std::move(axes));
      ADD_FAILURE() << "no PathError, expected one containing '" << needle << "'";
    } catch (const PathError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("from_points"), std::string::npos) << e.what();
    }
  };
  const Vector3d z = Vector3d::UnitZ();
  expect_error({{0, 0, 0}}, {z}, "at least 2 points");
  expect_error({{0, 0, 0}, {1, 0, 0}}, {z}, "2 points but 1 axes");
  expect_error({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}}, {z, z, z}, "point 1 to point 2");
  expect_error({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {z, Vector3d::Zero(), z}, "point 1");
  expect_error({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {z, Vector3d(0, 0, 1e-13), z}, "zero axis");
  expect_error({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {z, z, -z}, "antiparallel");
  expect_error({{0, 0, 0}, {1, 0, 0}, {2, 0, std::nan("")}}, {z, z, z}, "point 2");
  expect_error({{0, 0, 0}, {1, 0, 0}}, {z, Vector3d(0, INFINITY, 0)}, "non-finite");
  expect_error({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {z, Vector3d::UnitY(), Vector3d::UnitY()},
               "mid axis is along the segment");
}

TEST(PathValidation, SmallButValidSegmentsAndTinyAxes) {
  const Vector3d z = Vector3d::UnitZ();
  const Path path = Path::from_points({{0, 0, 0}, {2e-9, 0, 0}}, {z, 1e-11 * z});
  EXPECT_NEAR(path.segment(0).length, 2e-9, 1e-20);
  expect_near(path.axis(1), z);
  ppfc::problems::PathOptions loose;
  loose.min_segment_length = 1e-3;
  EXPECT_THROW((void)Path::from_points({{0, 0, 0}, {5e-4, 0, 0}}, {z, z}, loose), PathError);
}

}  // namespace
