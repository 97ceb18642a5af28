// Surfaces: analytic ray intersection against brute-force ray marching, normals unit and
// orthogonal to the tangents, signed distances, the transformed (calibrated) surface.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "ppfc/sim/surface.hpp"

namespace {

using Eigen::Vector3d;
using ppfc::sim::Cylinder;
using ppfc::sim::Ellipsoid;
using ppfc::sim::Plane;
using ppfc::sim::Surface;
using ppfc::sim::TransformedSurface;

std::vector<std::shared_ptr<const Surface>> shapes() {
  auto cyl = std::make_shared<Cylinder>(0.04, Vector3d(0.45, 0.0, 0.36), Vector3d(0, 1, 0));
  auto ell = std::make_shared<Ellipsoid>(
      Vector3d(0.45, 0.0, 0.32), Vector3d(0.05, 0.07, 0.08),
      Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix());
  auto pla = std::make_shared<Plane>(Vector3d(0.4, 0.1, 0.3), Vector3d(0.1, -0.2, 1.0));
  auto tra = std::make_shared<TransformedSurface>(
      cyl, ppfc::sim::calibration_error(2.0, 1.0, Vector3d(0, 0, -1), Vector3d(1, 0, 0),
                                        Vector3d(0.45, 0, 0.40)));
  return {cyl, ell, pla, tra};
}

// First sign change of the signed distance along the ray, refined by bisection.
bool march(const Surface& s, const Vector3d& o, const Vector3d& d, double t_max, double& t) {
  const double h = 5e-5 / d.norm();
  double t0 = 0.0;
  double f0 = s.signed_distance(o);
  for (double t1 = h; t1 <= t_max; t1 += h) {
    const double f1 = s.signed_distance(o + t1 * d);
    if ((f0 > 0) != (f1 > 0)) {
      double a = t0;
      double b = t1;
      for (int i = 0; i < 100; ++i) {
        const double m = 0.5 * (a + b);
        if ((s.signed_distance(o + m * d) > 0) == (f0 > 0)) {
          a = m;
        } else {
          b = m;
        }
      }
      t = 0.5 * (a + b);
      return true;
    }
    t0 = t1;
    f0 = f1;
  }
  return false;
}

TEST(Surface, IntersectionMatchesRayMarching) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const auto& s : shapes()) {
    int hits = 0;
    int misses = 0;
    for (int k = 0; k < 100; ++k) {
      // Origins around the region of interest, directions towards it plus scatter.
      const Vector3d target = Vector3d(0.45, 0.0, 0.38) + 0.06 * Vector3d(U(rng), U(rng), U(rng));
      const Vector3d o = target + 0.12 * Vector3d(U(rng), U(rng), U(rng)).normalized();
      const Vector3d d = (target - o).normalized() * (0.5 + 0.5 * std::abs(U(rng)));
      double t = -1;
      Vector3d p, n;
      const bool hit = s->intersect_ray(o, d, t, p, n);
      double tm = -1;
      const double t_max = 0.4 / d.norm();
      // For a hit, marching a little beyond it is enough to find any earlier crossing.
      const bool mhit = march(*s, o, d, hit ? std::min(t_max, t + 1e-3) : t_max, tm);
      if (hit && t < t_max) {
        const double grazing = std::abs(n.dot(d.normalized()));
        if (grazing < 0.05) continue;  // the marching may step over a grazing chord
        ASSERT_TRUE(mhit) << s->kind() << " ray " << k;
        EXPECT_NEAR(t, tm, 1e-9) << s->kind() << " ray " << k;
        EXPECT_LT((p - (o + t * d)).norm(), 1e-15 + 1e-12 * t);
        EXPECT_NEAR(s->signed_distance(p), 0.0, 1e-12) << s->kind();
        EXPECT_NEAR(n.norm(), 1.0, 1e-12);
        ++hits;
      } else if (!hit) {
        EXPECT_FALSE(mhit) << s->kind() << " ray " << k << " marched hit at " << tm;
        ++misses;
      }
    }
    EXPECT_GT(hits, 20) << s->kind();
    (void)misses;
  }
}

TEST(Surface, FirstHitWithNonNegativeT) {
  Cylinder c(0.04, Vector3d::Zero(), Vector3d::UnitY());
  double t = 0;
  Vector3d p, n;
  // From above, pointing down: the near (top) side.
  ASSERT_TRUE(c.intersect_ray(Vector3d(0, 0, 0.1), Vector3d(0, 0, -1), t, p, n));
  EXPECT_NEAR(t, 0.06, 1e-15);
  EXPECT_NEAR((n - Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  // From inside: the exit point.
  ASSERT_TRUE(c.intersect_ray(Vector3d(0, 0, 0.0), Vector3d(0, 0, -1), t, p, n));
  EXPECT_NEAR(t, 0.04, 1e-15);
  EXPECT_NEAR((n + Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  // Pointing away, and parallel to the axis.
  EXPECT_FALSE(c.intersect_ray(Vector3d(0, 0, 0.1), Vector3d(0, 0, 1), t, p, n));
  EXPECT_FALSE(c.intersect_ray(Vector3d(0, 0, 0.1), Vector3d(0, 1, 0), t, p, n));
  Plane pl(Vector3d::Zero(), Vector3d::UnitZ());
  EXPECT_FALSE(pl.intersect_ray(Vector3d(0, 0, 0.1), Vector3d(1, 0, 0), t, p, n));
  EXPECT_FALSE(pl.intersect_ray(Vector3d(0, 0, 0.1), Vector3d(0, 0, 1), t, p, n));
  ASSERT_TRUE(pl.intersect_ray(Vector3d(0, 0, 0.1), Vector3d(0, 0, -2), t, p, n));
  EXPECT_NEAR(t, 0.05, 1e-15);
}

TEST(Surface, NormalsUnitOutwardAndOrthogonalToTangents) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const auto& s : shapes()) {
    for (int k = 0; k < 100; ++k) {
      // Stay well inside the (ellipsoid) domain.
      const double u = 0.03 * U(rng);
      const double v = 0.03 * U(rng);
      const Vector3d n = s->normal(u, v);
      const Vector3d p = s->point(u, v);
      const double h = 1e-6;
      const Vector3d pu = (s->point(u + h, v) - s->point(u - h, v)) / (2 * h);
      const Vector3d pv = (s->point(u, v + h) - s->point(u, v - h)) / (2 * h);
      EXPECT_NEAR(n.norm(), 1.0, 1e-12) << s->kind();
      EXPECT_NEAR(n.dot(pu.normalized()), 0.0, 1e-8) << s->kind();
      EXPECT_NEAR(n.dot(pv.normalized()), 0.0, 1e-8) << s->kind();
      EXPECT_LT((n - s->normal_at(p)).norm(), 1e-12) << s->kind();
      EXPECT_NEAR(s->signed_distance(p), 0.0, 1e-12) << s->kind();
      EXPECT_GT(s->signed_distance(p + 1e-4 * n), 0.0) << s->kind();
      EXPECT_LT(s->signed_distance(p - 1e-4 * n), 0.0) << s->kind();
      // Right-handed parametrisation: p_u x p_v along the outward normal.
      EXPECT_GT(pu.cross(pv).dot(n), 0.0) << s->kind();
    }
  }
}

TEST(Surface, CylinderParametrisationIsArcLength) {
  Cylinder c(0.04, Vector3d(0.45, 0, 0.36), Vector3d(0, 1, 0));
  EXPECT_LT((c.point(0, 0) - Vector3d(0.45, 0, 0.40)).norm(), 1e-15);
  // u > 0 moves towards +x (b = a x r = y x z = x), v along the axis.
  EXPECT_GT(c.point(0.01, 0).x(), 0.45);
  EXPECT_NEAR(c.point(0, 0.01).y(), 0.01, 1e-15);
  const double phi = 0.3;
  EXPECT_LT((c.normal(0.04 * phi, 0) - Vector3d(std::sin(phi), 0, std::cos(phi))).norm(), 1e-15);
  EXPECT_NEAR(c.signed_distance(Vector3d(0.45, 0.3, 0.36 + 0.05)), 0.01, 1e-15);
}

TEST(Surface, EllipsoidDistanceApproximation) {
  // Exact for a sphere.
  Ellipsoid sphere(Vector3d(0.1, 0.2, 0.3), Vector3d(0.05, 0.05, 0.05));
  EXPECT_NEAR(sphere.signed_distance(Vector3d(0.1, 0.2, 0.3 + 0.08)), 0.03, 1e-15);
  EXPECT_NEAR(sphere.signed_distance(Vector3d(0.1, 0.2 + 0.02, 0.3)), -0.03, 1e-15);
  // Near an ellipsoid: within a few percent of the true distance (brute force).
  Ellipsoid e(Vector3d::Zero(), Vector3d(0.05, 0.07, 0.08));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const double u = 0.04 * U(rng);
    const double v = 0.05 * U(rng);
    const double d = 0.002 * U(rng);
    const Vector3d q = e.point(u, v) + d * e.normal(u, v);
    double best = 1e9;
    for (int i = 0; i <= 200; ++i) {
      for (int j = 0; j <= 200; ++j) {
        const double uu = u + 0.004 * (i / 100.0 - 1.0);
        const double vv = v + 0.004 * (j / 100.0 - 1.0);
        best = std::min(best, (e.point(uu, vv) - q).norm());
      }
    }
    EXPECT_NEAR(std::abs(e.signed_distance(q)), best, 0.05 * std::abs(d) + 2e-6);
    EXPECT_EQ(e.signed_distance(q) > 0, d > 0);
  }
}

TEST(Surface, TransformedSurfaceConsistency) {
  auto base = std::make_shared<Cylinder>(0.04, Vector3d(0.45, 0, 0.36), Vector3d(0, 1, 0));
  const Eigen::Isometry3d T = ppfc::sim::calibration_error(
      2.0, 1.0, Vector3d(0, 0, -1), Vector3d(1, 0, 0), Vector3d(0.45, 0, 0.40));
  TransformedSurface s(base, T);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const double u = 0.02 * U(rng);
    const double v = 0.02 * U(rng);
    EXPECT_LT((s.point(u, v) - T * base->point(u, v)).norm(), 1e-15);
    EXPECT_LT((s.normal(u, v) - T.linear() * base->normal(u, v)).norm(), 1e-15);
    const Vector3d p = Vector3d(0.45, 0, 0.40) + 0.05 * Vector3d(U(rng), U(rng), U(rng));
    EXPECT_NEAR(s.signed_distance(T * p), base->signed_distance(p), 1e-15);
    double t1 = 0, t2 = 0;
    Vector3d p1, p2, n1, n2;
    const Vector3d d(U(rng), U(rng), -1.0);
    const bool h1 = base->intersect_ray(p + Vector3d(0, 0, 0.1), d, t1, p1, n1);
    const bool h2 = s.intersect_ray(T * (p + Vector3d(0, 0, 0.1)), T.linear() * d, t2, p2, n2);
    ASSERT_EQ(h1, h2);
    if (h1) {
      EXPECT_NEAR(t1, t2, 1e-14);
      EXPECT_LT((T * p1 - p2).norm(), 1e-14);
      EXPECT_LT((T.linear() * n1 - n2).norm(), 1e-12);
    }
  }
}

TEST(Surface, CalibrationError) {
  const Vector3d pivot(0.45, 0, 0.40);
  const Eigen::Isometry3d T =
      ppfc::sim::calibration_error(2.0, 1.0, Vector3d(0, 0, -3), Vector3d(2, 0, 0), pivot);
  // The pivot moves by exactly the translation; the rotation is 1 degree about x.
  EXPECT_LT((T * pivot - (pivot + Vector3d(0, 0, -0.002))).norm(), 1e-15);
  const Eigen::AngleAxisd aa(T.linear());
  EXPECT_NEAR(aa.angle() * 180 / std::numbers::pi, 1.0, 1e-12);
  EXPECT_LT((aa.axis() - Vector3d::UnitX()).norm(), 1e-12);
  // Zero magnitudes accept zero directions; non-zero ones do not.
  EXPECT_NO_THROW(
      (void)ppfc::sim::calibration_error(0.0, 0.0, Vector3d::Zero(), Vector3d::Zero(), pivot));
  EXPECT_THROW(
      (void)ppfc::sim::calibration_error(1.0, 0.0, Vector3d::Zero(), Vector3d::UnitX(), pivot),
      ppfc::sim::SurfaceError);
  // Random directions: unit and deterministic.
  const auto a = ppfc::sim::random_calibration_directions(5);
  const auto b = ppfc::sim::random_calibration_directions(5);
  const auto c = ppfc::sim::random_calibration_directions(6);
  EXPECT_NEAR(a.translation_direction.norm(), 1.0, 1e-15);
  EXPECT_NEAR(a.rotation_axis.norm(), 1.0, 1e-15);
  EXPECT_EQ(a.translation_direction, b.translation_direction);
  EXPECT_NE(a.translation_direction, c.translation_direction);
}

TEST(Surface, InvalidParameters) {
  EXPECT_THROW(Cylinder(0.0, Vector3d::Zero(), Vector3d::UnitY()), ppfc::sim::SurfaceError);
  EXPECT_THROW(Cylinder(0.1, Vector3d::Zero(), Vector3d::Zero()), ppfc::sim::SurfaceError);
  EXPECT_THROW(Cylinder(0.1, Vector3d::Zero(), Vector3d::UnitZ(), Vector3d::UnitZ()),
               ppfc::sim::SurfaceError);
  EXPECT_THROW(Ellipsoid(Vector3d::Zero(), Vector3d(0.1, -0.1, 0.1)), ppfc::sim::SurfaceError);
  EXPECT_THROW(Plane(Vector3d::Zero(), Vector3d::Zero()), ppfc::sim::SurfaceError);
  EXPECT_THROW(TransformedSurface(nullptr, Eigen::Isometry3d::Identity()), ppfc::sim::SurfaceError);
}

}  // namespace
