// Raster print paths: coverage, spacing, heights, inward axes, zig-zag order, variation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ppfc/sim/raster.hpp"

namespace {

using Eigen::Vector3d;
using ppfc::sim::Cylinder;
using ppfc::sim::RasterOptions;

Cylinder forearm() {
  return Cylinder(0.04, Vector3d(0.45, 0, 0.36), Vector3d(0, 1, 0));
}

TEST(Raster, DefaultCoverageAndCounts) {
  const Cylinder c = forearm();
  const RasterOptions o;
  const auto r = ppfc::sim::generate_raster(c, o);
  EXPECT_EQ(r.num_lines, 15);
  EXPECT_DOUBLE_EQ(r.line_spacing, 0.002);
  EXPECT_EQ(r.points.size(), 15u * 29u);
  EXPECT_NEAR(ppfc::sim::raster_area(c, o), 0.028 * 0.028, 1e-10);  // 784 mm^2
  double umin = 1, umax = -1, vmin = 1, vmax = -1;
  for (const auto& uv : r.uv) {
    umin = std::min(umin, uv.x());
    umax = std::max(umax, uv.x());
    vmin = std::min(vmin, uv.y());
    vmax = std::max(vmax, uv.y());
  }
  EXPECT_NEAR(umin, -0.014, 1e-15);
  EXPECT_NEAR(umax, 0.014, 1e-15);
  EXPECT_NEAR(vmin, -0.014, 1e-15);
  EXPECT_NEAR(vmax, 0.014, 1e-15);
}

TEST(Raster, SpacingHeightsAndAxes) {
  const Cylinder c = forearm();
  const RasterOptions o;
  const auto r = ppfc::sim::generate_raster(c, o);
  const double scale = (0.04 + o.height) / 0.04;  // the offset curve is slightly longer
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_NEAR(c.signed_distance(r.points[i]), o.height, 1e-12);
    EXPECT_LT((r.axes[i] + c.normal_at(r.points[i])).norm(), 1e-12);
    EXPECT_NEAR(r.axes[i].norm(), 1.0, 1e-15);
    if (i + 1 < r.points.size()) {
      const double d = (r.points[i + 1] - r.points[i]).norm();
      if (r.line[i] == r.line[i + 1]) {
        EXPECT_LE(d, o.point_spacing * scale + 1e-12);
        EXPECT_GE(d, 0.95 * o.point_spacing);
      } else {
        // The turn between lines: line_spacing along the axis at the same u.
        EXPECT_NEAR(d, o.line_spacing, 1e-12);
        EXPECT_NEAR(r.uv[i].x(), r.uv[i + 1].x(), 1e-15);
      }
    }
  }
}

TEST(Raster, ZigZagOrderAndStartCorner) {
  const Cylinder c = forearm();
  RasterOptions o;
  auto r = ppfc::sim::generate_raster(c, o);
  EXPECT_NEAR(r.uv.front().x(), -0.014, 1e-15);
  EXPECT_NEAR(r.uv.front().y(), -0.014, 1e-15);
  for (std::size_t i = 0; i + 1 < r.points.size(); ++i) {
    if (r.line[i] != r.line[i + 1]) {
      EXPECT_EQ(r.line[i + 1], r.line[i] + 1);
      continue;
    }
    const double du = r.uv[i + 1].x() - r.uv[i].x();
    EXPECT_GT(r.line[i] % 2 == 0 ? du : -du, 0.0) << "point " << i;
    EXPECT_EQ(r.uv[i + 1].y(), r.uv[i].y());
  }
  o.start_corner = ppfc::sim::StartCorner::kMaxUMaxV;
  r = ppfc::sim::generate_raster(c, o);
  EXPECT_NEAR(r.uv.front().x(), 0.014, 1e-15);
  EXPECT_NEAR(r.uv.front().y(), 0.014, 1e-15);
  EXPECT_LT(r.uv[1].x(), r.uv[0].x());
  EXPECT_NEAR(r.uv.back().y(), -0.014, 1e-15);
  // Lines along v.
  o.start_corner = ppfc::sim::StartCorner::kMinUMinV;
  o.lines_along = ppfc::sim::LineDirection::kV;
  r = ppfc::sim::generate_raster(c, o);
  EXPECT_EQ(r.uv[1].x(), r.uv[0].x());
  EXPECT_GT(r.uv[1].y(), r.uv[0].y());
}

TEST(Raster, AxisVariationOfTheDefaultExceeds30Degrees) {
  const auto path = ppfc::sim::generate_raster_path(forearm());
  const double var = ppfc::sim::max_axis_variation_deg(path);
  EXPECT_GT(var, 30.0);
  EXPECT_NEAR(var, 0.028 / 0.04 * 180 / M_PI, 1e-9);  // 40.1 degrees
  EXPECT_EQ(path.num_points(), 435u);
  EXPECT_NEAR(path.length(), 0.456, 0.001);
}

TEST(Raster, NonIsometricSurfaceResampledByArcLength) {
  ppfc::sim::Ellipsoid e(Vector3d(0.45, 0, 0.32), Vector3d(0.05, 0.07, 0.08));
  RasterOptions o;
  o.area_width = 0.05;
  o.area_length = 0.03;
  const auto r = ppfc::sim::generate_raster(e, o);
  double dmin = 1, dmax = 0;
  for (std::size_t i = 0; i + 1 < r.points.size(); ++i) {
    if (r.line[i] != r.line[i + 1]) continue;
    const double d = (r.points[i + 1] - r.points[i]).norm();
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  // Equal spacing within a line (the height offset changes it by < 3 %).
  EXPECT_LE(dmax, o.point_spacing * 1.03);
  EXPECT_GT(dmin, 0.9 * o.point_spacing);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const Vector3d foot = e.point(r.uv[i].x(), r.uv[i].y());
    EXPECT_NEAR((r.points[i] - foot).norm(), o.height, 1e-12);
    EXPECT_NEAR(e.signed_distance(r.points[i]), o.height, 2e-6);  // approximate distance
  }
  EXPECT_GT(ppfc::sim::raster_area(e, o), 0.05 * 0.03);
}

TEST(Raster, BadOptionsAndDomain) {
  const Cylinder c = forearm();
  RasterOptions o;
  o.line_spacing = 0;
  EXPECT_THROW((void)ppfc::sim::generate_raster(c, o), std::invalid_argument);
  o = RasterOptions{};
  o.height = -1e-3;
  EXPECT_THROW((void)ppfc::sim::generate_raster(c, o), std::invalid_argument);
  o = RasterOptions{};
  o.area_width = 0.3;  // more than the circumference
  EXPECT_THROW((void)ppfc::sim::generate_raster(c, o), std::invalid_argument);
  ppfc::sim::Ellipsoid e(Vector3d::Zero(), Vector3d(0.01, 0.01, 0.01));
  EXPECT_THROW((void)ppfc::sim::generate_raster(e, RasterOptions{}), std::invalid_argument);
}

}  // namespace
