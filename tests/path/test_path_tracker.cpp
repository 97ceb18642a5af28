// Algorithm 1 (ppfc::problems::track_segment / SegmentTracker): forward-only tracking,
// a self-intersecting figure eight, termination, start and end behaviour, and no
// allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "ppfc/problems/path.hpp"
#include "ppfc/testing/allocation_counter.hpp"  // this executable's operator new: counted

namespace {

using Eigen::Vector3d;
using ppfc::problems::Path;
using ppfc::problems::Segment;
using ppfc::problems::segment_switching_from_string;
using ppfc::problems::SegmentSwitching;
using ppfc::problems::SegmentTracker;
using ppfc::problems::to_string;
using ppfc::problems::track_segment;
using ppfc::problems::TrackedPoint;

constexpr double kPi = std::numbers::pi;

// Figure eight (lemniscate of Gerono) on the parabolic cylinder z = 2 x^2, axes the
// surface normals. It passes through the origin at t = 0 and t = pi.
Vector3d eight(double t) {
  const double x = 0.1 * std::sin(t);
  const double y = 0.1 * std::sin(t) * std::cos(t);
  return {x, y, 2.0 * x * x};
}
Vector3d eight_normal(double t) {
  const double x = 0.1 * std::sin(t);
  return Vector3d(-4.0 * x, 0.0, 1.0).normalized();
}

struct Eight {
  double t0 = -0.5;
  double t1 = 2 * kPi - 1.0;
  int n = 2000;
  double t_of(double i) const { return t0 + (t1 - t0) * i / (n - 1); }
  Path path() const {
    std::vector<Vector3d> pts, axes;
    for (int i = 0; i < n; ++i) {
      pts.push_back(eight(t_of(i)));
      axes.push_back(eight_normal(t_of(i)));
    }
    return Path::from_points(pts, axes);
  }
};

TEST(SegmentTracker, FigureEightPointsOnTheChordsAreTrackedExactly) {
  const Eight eight8;
  const Path path = eight8.path();
  SegmentTracker tracker(path);
  std::size_t previous = 0;
  for (std::size_t k = 0; k < path.num_segments(); ++k) {
    const Segment& s = path.segment(k);
    for (double f : {0.05, 0.3, 0.5, 0.7, 0.95}) {
      // Offsets across (w) and along the axis (n_m) do not change lambda.
      const Vector3d p = s.p + f * s.length * s.e + 2e-4 * s.w - 3e-4 * s.n_mid;
      const TrackedPoint t = tracker.update(p);
      ASSERT_EQ(t.k, k) << "f=" << f;
      EXPECT_NEAR(t.lambda, f * s.length, 1e-12);
      EXPECT_NEAR(t.gamma, f, 1e-9);
      EXPECT_NEAR(t.arc_length, s.arc_start + f * s.length, 1e-12);
      EXPECT_GE(t.k, previous);
      EXPECT_FALSE(t.before_start);
      EXPECT_FALSE(t.past_end);
      previous = t.k;
    }
  }
  EXPECT_FALSE(tracker.finished());
}

TEST(SegmentTracker, FigureEightSmoothMotionNeverJumpsLobes) {
  const Eight e8;
  const Path path = e8.path();
  SegmentTracker tracker(path);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-1e-5, 1e-5);
  std::size_t previous = 0;
  int crossings_checked = 0;
  const int steps = 20000;
  for (int j = 0; j < steps; ++j) {
    // Continuous parameter in index units, strictly inside [0, n-1].
    const double i = 0.01 + (e8.n - 1 - 0.02) * j / (steps - 1);
    const double t = e8.t_of(i);
    const Vector3d p = eight(t) + Vector3d(noise(rng), noise(rng), noise(rng));
    const TrackedPoint tp = tracker.update(p);
    const auto truth = static_cast<std::size_t>(std::floor(i));
    ASSERT_GE(tp.k, previous) << "index decreased at step " << j;
    ASSERT_LE(tp.k, truth + 1) << "jumped ahead at step " << j << " t=" << t;
    ASSERT_GE(tp.k + 1, truth) << "fell behind at step " << j << " t=" << t;
    previous = tp.k;
    if (std::abs(t - kPi) < 1e-3 || std::abs(t) < 1e-3) ++crossings_checked;
  }
  EXPECT_GT(crossings_checked, 10);
  // At the crossing both lobes pass through the origin: tracked from the segment of
  // the first passage, the origin stays there; from the second, it stays there.
  const double i_first = (0.0 - e8.t0) / (e8.t1 - e8.t0) * (e8.n - 1);
  const double i_second = (kPi - e8.t0) / (e8.t1 - e8.t0) * (e8.n - 1);
  const auto k_first = static_cast<std::size_t>(std::floor(i_first));
  const auto k_second = static_cast<std::size_t>(std::floor(i_second));
  const Vector3d origin = Vector3d::Zero();
  EXPECT_LE(track_segment(path, origin, k_first - 1).k, k_first + 1);
  EXPECT_GE(track_segment(path, origin, k_second - 1).k, k_second - 1);
  EXPECT_LE(track_segment(path, origin, k_second - 1).k, k_second + 1);
}

TEST(SegmentTracker, TerminatesAndStaysInRangeForArbitraryPoints) {
  const Path path = Eight{}.path();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t k0 = static_cast<std::size_t>(rng() % path.num_segments());
    const Vector3d p = (trial % 2 == 0 ? 0.15 : 100.0) * Vector3d(u(rng), u(rng), u(rng));
    const TrackedPoint t = track_segment(path, p, k0);
    EXPECT_GE(t.k, k0);
    EXPECT_LT(t.k, path.num_segments());
    if (t.k > k0) {
      EXPECT_GE(t.lambda, 0.0);  // clamped by Algorithm 1 after a move
    }
    if (t.k < path.last_segment()) {
      EXPECT_LE(t.lambda, path.segment(t.k).length);
    }
  }
  EXPECT_THROW((void)track_segment(path, Vector3d::Zero(), path.num_segments()), std::out_of_range);
  EXPECT_THROW(SegmentTracker(path, path.num_segments()), std::out_of_range);
}

Path straight() {
  const Vector3d z = Vector3d::UnitZ();
  return Path::from_points({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {4, 0, 0}}, {z, z, z, z});
}

TEST(SegmentTracker, BeforeTheStartLambdaStaysNegative) {
  const Path path = straight();
  SegmentTracker tracker(path);
  const TrackedPoint t = tracker.update(Vector3d(-0.25, 0.1, 0.2));
  EXPECT_EQ(t.k, 0u);
  EXPECT_DOUBLE_EQ(t.lambda, -0.25);
  EXPECT_DOUBLE_EQ(t.gamma, -0.25);
  EXPECT_DOUBLE_EQ(t.arc_length, -0.25);
  EXPECT_TRUE(t.before_start);
  EXPECT_FALSE(t.past_end);
  EXPECT_FALSE(tracker.finished());
  // The geometry clamps gamma: n_d = n_d,0 and its derivative is zero.
  const auto g = path.local_geometry(t.k, Vector3d(-0.25, 0.1, 0.2));
  EXPECT_TRUE(g.gamma_clamped);
  // lambda < 0 on a later start segment (no move) is also returned unchanged, but is
  // not "before_start".
  const TrackedPoint t2 = track_segment(path, Vector3d(0.5, 0, 0), 1);
  EXPECT_EQ(t2.k, 1u);
  EXPECT_DOUBLE_EQ(t2.lambda, -0.5);
  EXPECT_FALSE(t2.before_start);
}

TEST(SegmentTracker, AfterTheEndLambdaExceedsTheLastSegment) {
  const Path path = straight();
  SegmentTracker tracker(path);
  // A point far ahead: Algorithm 1 walks through every segment in one call.
  TrackedPoint t = tracker.update(Vector3d(3.0, 0.1, 0));
  EXPECT_EQ(t.k, 2u);
  EXPECT_DOUBLE_EQ(t.lambda, 1.0);
  EXPECT_FALSE(t.past_end);
  t = tracker.update(Vector3d(4.0, 0, 0));  // exactly the last point
  EXPECT_EQ(t.k, 2u);
  EXPECT_DOUBLE_EQ(t.lambda, 2.0);
  EXPECT_TRUE(t.past_end);
  EXPECT_TRUE(tracker.finished());
  t = tracker.update(Vector3d(5.5, 0, 0));
  EXPECT_EQ(t.k, 2u);
  EXPECT_DOUBLE_EQ(t.lambda, 3.5);
  EXPECT_DOUBLE_EQ(t.gamma, 1.75);
  EXPECT_DOUBLE_EQ(t.arc_length, 5.5);
  EXPECT_TRUE(t.past_end);
  // finished() is sticky until reset.
  (void)tracker.update(Vector3d(3.0, 0, 0));
  EXPECT_TRUE(tracker.finished());
  EXPECT_EQ(tracker.index(), 2u);  // never goes back
  tracker.reset();
  EXPECT_FALSE(tracker.finished());
  EXPECT_EQ(tracker.index(), 0u);
}

TEST(SegmentTracker, ClampsLambdaToZeroAfterAMoveOntoABackwardSegment) {
  const Vector3d z = Vector3d::UnitZ();
  const Path path = Path::from_points({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}}, {z, z, z});
  // lambda_0 = 1.2 > 1 -> k = 1, where e_1 . (p - p_1) < 0 -> lambda = 0, stop.
  const TrackedPoint t = track_segment(path, Vector3d(1.2, -0.5, 0), 0);
  EXPECT_EQ(t.k, 1u);
  EXPECT_EQ(t.lambda, 0.0);
  EXPECT_FALSE(t.past_end);
  EXPECT_FALSE(t.before_start);
}

TEST(SegmentSwitching, BisectorLetsATurnAtASharpCornerSwitch) {
  // A corner turning by 120 degrees at (1, 0, 0): e_0 = x, e_1 = (cos 120, sin 120, 0).
  const Vector3d z = Vector3d::UnitZ();
  const double c = std::cos(2.0 * std::numbers::pi / 3.0),
               s = std::sin(2.0 * std::numbers::pi / 3.0);
  Path path = Path::from_points({{0, 0, 0}, {1, 0, 0}, {1 + c, s, 0}}, {z, z, z});
  // A tool that turned 1 mm before the corner and went 0.2 along e_1: still before the
  // letter's end plane (lambda_0 = 0.999 - 0.1 < 1), past the bisecting plane.
  const Vector3d p = Vector3d(0.999, 0, 0) + 0.2 * Vector3d(c, s, 0);
  EXPECT_EQ(path.segment_switching(), SegmentSwitching::kEndPlane);  // the letter's default
  EXPECT_EQ(track_segment(path, p, 0).k, 0u);
  path.set_segment_switching(SegmentSwitching::kBisector);
  const TrackedPoint t = track_segment(path, p, 0);
  EXPECT_EQ(t.k, 1u);
  EXPECT_NEAR(t.lambda, 0.2 - 0.001 * c, 1e-12);
  // Just before the bisecting plane: stays.
  EXPECT_EQ(track_segment(path, Vector3d(0.9, 0, 0), 0).k, 0u);
  EXPECT_EQ(to_string(SegmentSwitching::kBisector), std::string("bisector"));
  EXPECT_EQ(segment_switching_from_string("end_plane"), SegmentSwitching::kEndPlane);
  EXPECT_THROW((void)segment_switching_from_string("diagonal"), std::invalid_argument);
}

TEST(SegmentSwitching, BisectorEqualsTheLettersRuleOnStraightPathsAndUTurns) {
  const Vector3d z = Vector3d::UnitZ();
  Path straight_path = straight();
  Path u_turn = Path::from_points({{0, 0, 0}, {1, 0, 0}, {0, 1e-3, 0}}, {z, z, z});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-1.0, 4.0), y(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Vector3d p(x(rng), y(rng), 0.0);
    for (Path* path : {&straight_path, &u_turn}) {
      path->set_segment_switching(SegmentSwitching::kEndPlane);
      const TrackedPoint a = track_segment(*path, p, 0);
      path->set_segment_switching(SegmentSwitching::kBisector);
      const TrackedPoint b = track_segment(*path, p, 0);
      EXPECT_EQ(a.k, b.k) << p.transpose();
      EXPECT_NEAR(a.lambda, b.lambda, 1e-12);
    }
  }
}

TEST(SegmentSwitching, BisectorIgnoresTheOffsetAlongTheCornersAxis) {
  // A 90-degree corner of a raster on a sphere of r = 50 mm: 1 mm along x into the corner
  // (0, 0, r), then 4 mm along y. The chords dip below the tangent plane by half their
  // angle, the long one more, so normalize(e_0 + e_1) tilts against the corner's axis;
  // a tool 3 mm above the path (calibration error plus layer height, the external
  // controller's DoF) then switched 0.07 mm late and overshot the corner. The plane
  // contains the axis now: the switch happens where the tool's projection crosses it.
  const double r = 0.05, a = 1e-3 / r, b = 4e-3 / r;
  const Vector3d p0(-r * std::sin(a), 0, r * std::cos(a)), p1(0, 0, r),
      p2(0, r * std::sin(b), r * std::cos(b));
  Path path = Path::from_points({p0, p1, p2}, {p0 / r, p1 / r, p2 / r});
  path.set_segment_switching(SegmentSwitching::kBisector);
  const Vector3d diagonal = Vector3d(1, 1, 0).normalized(), n1 = Vector3d::UnitZ();
  for (double h : {0.0, 1e-3, 3e-3, -2e-3}) {
    EXPECT_EQ(track_segment(path, p1 + 1e-5 * diagonal + h * n1, 0).k, 1u) << "h " << h;
    EXPECT_EQ(track_segment(path, p1 - 1e-5 * diagonal + h * n1, 0).k, 0u) << "h " << h;
  }
  EXPECT_NEAR(path.segment(0).switch_normal.dot(n1), 0.0, 1e-15);
}

TEST(SegmentTracker, PeekDoesNotMoveTheIndex) {
  const Path path = straight();
  SegmentTracker tracker(path);
  EXPECT_EQ(tracker.peek(Vector3d(2.5, 0, 0)).k, 2u);
  EXPECT_EQ(tracker.index(), 0u);
  EXPECT_EQ(&tracker.path(), &path);
}

TEST(SegmentTracker, TrackingAndGeometryDoNotAllocate) {
  const Path path = Eight{}.path();
  SegmentTracker tracker(path);
  double sink = 0.0;
  const auto count = ppfc::testing::count_allocations([&] {
    for (std::size_t k = 0; k < path.num_segments(); ++k) {
      const Segment& s = path.segment(k);
      const Vector3d p = s.p + 0.5 * s.length * s.e;
      const TrackedPoint t = tracker.update(p);
      const auto g = path.local_geometry(t.k, p);
      sink += g.n_d.sum() + g.dn_d_dp.sum() + g.lateral_error + t.lambda;
      sink += path.desired_axis_at(t.k, p).sum() + path.desired_axis_jacobian(t.k, p).sum();
      sink += path.arc_length(t.k, t.lambda) + path.desired_point(t.k, t.lambda).sum();
    }
  });
  EXPECT_EQ(count.operator_new, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
