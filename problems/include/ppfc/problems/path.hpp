#pragma once
// The desired path of the PPFC and its local geometry (docs/method.md section 3,
// docs/path.md): points p_d,k with unit desired tool axes n_d,k, the per-segment
// quantities of eqs. 5-9 (e_k, dp_k, r_k, theta_k, n_m,k, w_k), Algorithm 1 (which
// segment, and how far along it) and the geometry the OCP needs at a tracked point
// with the segment index k frozen (eqs. 7, 10-11 and the derivative of eq. 7).
//
// Indexing: code is 0-based. Point i of the code is the paper's point i+1; segment k
// of the code joins points k and k+1 (the paper's segment k+1, joining p_d,k+1 and
// p_d,k+2). A path of N points has N-1 segments, k = 0 .. N-2.
//
// Nothing in the tracking / geometry functions allocates; only building a Path does.
#include <Eigen/Core>

#include <cstddef>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ppfc::problems {

/// Thrown for every invalid path (in code or in a CSV file). The message names the
/// source (file name or "from_points"), the line (CSV) and/or point index, and the
/// problem.
class PathError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Tolerances used when a Path is built. Defaults are documented in docs/path.md.
struct PathOptions {
  /// Consecutive points closer than this (metres) are refused: Algorithm 1 terminates
  /// only if every dp_k > 0, and gamma = lambda / dp_k divides by it.
  double min_segment_length = 1e-9;
  /// Axes shorter than this (before normalisation) are refused; longer ones are
  /// normalised.
  double min_axis_length = 1e-12;
  /// Consecutive axes whose angle theta_k satisfies pi - theta_k < this (radians) are
  /// refused as antiparallel (the rotation axis r_k is undefined).
  double antiparallel_tolerance = 1e-6;
  /// Consecutive axes whose angle is below this (radians) are treated as parallel:
  /// theta_k = 0 exactly and r_k is a deterministic unit vector perpendicular to
  /// n_d,k (see perpendicular_unit()).
  double parallel_tolerance = 1e-12;
  /// The mid axis n_m,k is refused (axis along the segment) when
  /// |(I - e_k e_k^T) R(r_k, theta_k / 2) n_d,k| < this.
  double min_mid_axis_projection = 1e-6;
};

/// Precomputed quantities of segment k (0-based), joining point k and point k+1.
struct Segment {
  Eigen::Vector3d p{Eigen::Vector3d::Zero()};       ///< p_d,k: start point
  Eigen::Vector3d n{Eigen::Vector3d::Zero()};       ///< n_d,k: unit axis at the start
  Eigen::Vector3d n_next{Eigen::Vector3d::Zero()};  ///< n_d,k+1: unit axis at the end
  Eigen::Vector3d e{Eigen::Vector3d::Zero()};       ///< e_k: unit direction
  double length = 0.0;                              ///< dp_k = |p_d,k+1 - p_d,k|
  Eigen::Vector3d r{Eigen::Vector3d::Zero()};       ///< r_k: unit rotation axis
  double theta = 0.0;                               ///< theta_k in [0, pi)
  Eigen::Vector3d n_mid{Eigen::Vector3d::Zero()};   ///< n_m,k: mid axis, unit, _|_ e_k
  Eigen::Vector3d w{Eigen::Vector3d::Zero()};       ///< w_k = e_k x n_m,k: plane normal
  double arc_start = 0.0;                           ///< arc length of the path at point k
  /// Where Algorithm 1 leaves this segment (SegmentSwitching): past the plane through
  /// the end point with this unit normal. e_k for the letter's rule.
  Eigen::Vector3d switch_normal{Eigen::Vector3d::Zero()};
};

/// Where Algorithm 1 moves from segment k to k + 1.
enum class SegmentSwitching {
  /// The letter's: when lambda > dp_k, i.e. past the plane through the end point
  /// perpendicular to e_k. At a corner that turns by more than 90 degrees a tool that
  /// turns at the corner never passes that plane, and the OCP's prediction of going
  /// straight on is penalised by segment k+1: the controller can stall at the corner
  /// (found by the randomised campaigns, docs/path.md).
  kEndPlane,
  /// Past the corner's bisecting plane: normal normalize(e_k + e_k+1) through the end
  /// point (e_k when the path turns back by more than ~170 degrees, and on the last
  /// segment). Identical to kEndPlane on straight continuations.
  kBisector,
};
const char* to_string(SegmentSwitching switching);  // "end_plane" | "bisector"
/// Throws std::invalid_argument listing the known names.
SegmentSwitching segment_switching_from_string(const std::string& name);

/// Result of Algorithm 1.
struct TrackedPoint {
  std::size_t k = 0;          ///< segment index (0-based)
  double lambda = 0;          ///< e_k . (p - p_d,k), not clamped except by Algorithm 1
  double gamma = 0;           ///< lambda / dp_k, NOT clamped (n_d clamps it to [0, 1])
  double arc_length = 0;      ///< arc_start_k + lambda (may be < 0 or > length())
  bool before_start = false;  ///< k == 0 and lambda < 0: p is behind the first point
  bool past_end = false;      ///< k is the last segment and lambda >= dp_k
};

/// How n_d (eq. 7) behaves outside the segment (gamma < 0 or > 1).
enum class AxisInterpolation {
  kClamped,       ///< gamma clamped to [0, 1]: n_d constant outside, dn_d/dp = 0 there
  kExtrapolated,  ///< the rotation continued: smooth everywhere
  /// Continuous across segment switches (ppfc, docs/ocp.md): eq. 7 extrapolated on each
  /// segment, blended near a corner with the neighbour segment's, by a C1 step in the
  /// signed distance sigma to the corner's switching plane (the plane where Algorithm 1
  /// switches), over |sigma| < kAxisBlendFraction min(dp_k, dp_k+1). Segment k and k+1
  /// give the same n_d at any p in the window, so n_d does not jump when the tracker
  /// switches with the tool off the nominal path. Smooth except where a point is in two
  /// windows at once (far off a short segment).
  kBlended,
};
/// Half-width of the corner blend of AxisInterpolation::kBlended, as a fraction of the
/// shorter of the two segments.
inline constexpr double kAxisBlendFraction = 0.25;

/// Everything the OCP needs at p with the segment index k frozen.
struct LocalGeometry {
  std::size_t k = 0;
  double lambda = 0;                           ///< progress along e_k from p_d,k
  double gamma = 0;                            ///< lambda / dp_k, unclamped
  bool gamma_clamped = false;                  ///< gamma outside [0, 1]: n_d constant, dn_d_dp = 0
  Eigen::Vector3d e{Eigen::Vector3d::Zero()};  ///< e_k (gradient of lambda)
  Eigen::Vector3d n_d{Eigen::Vector3d::Zero()};      ///< interpolated desired axis (eq. 7)
  Eigen::Matrix3d dn_d_dp{Eigen::Matrix3d::Zero()};  ///< d n_d / d p
  double lateral_error = 0;                          ///< signed d_k(p) = w_k . (p - p_d,k)
  Eigen::Vector3d w{Eigen::Vector3d::Zero()};        ///< w_k (gradient of lateral_error)
};

/// Rodrigues: the rotation of angle `angle` about the unit axis `axis` applied to v.
[[nodiscard]] Eigen::Vector3d rotate(const Eigen::Vector3d& axis, double angle,
                                     const Eigen::Vector3d& v);
/// Rodrigues: the rotation matrix R(axis, angle), axis unit.
[[nodiscard]] Eigen::Matrix3d rotation_matrix(const Eigen::Vector3d& axis, double angle);
/// A deterministic unit vector perpendicular to the unit vector v: v x c normalised,
/// c the coordinate axis along which |v| has its smallest component (first on ties).
[[nodiscard]] Eigen::Vector3d perpendicular_unit(const Eigen::Vector3d& v);

class Path;
namespace detail {
/// AxisInterpolation::kBlended at p with k frozen: n_d and d n_d / d p (path_blend.cpp).
void blended_axis(const Path& path, std::size_t k, const Eigen::Vector3d& p, Eigen::Vector3d& n_d,
                  Eigen::Matrix3d& dn_d_dp);
/// Internal: builds a Path; `lines[i]` (if not empty) is the source line of point i,
/// used in error messages. Use Path::from_points() or parse_path_csv() instead.
Path build_path(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> axes,
                const PathOptions& options, std::string_view source,
                std::span<const std::size_t> lines);
}  // namespace detail

class Path {
 public:
  /// Builds and validates a path. Axes are normalised (any length >=
  /// options.min_axis_length). Throws PathError (message names "from_points" and the
  /// 0-based point indices).
  [[nodiscard]] static Path from_points(std::vector<Eigen::Vector3d> points,
                                        std::vector<Eigen::Vector3d> axes,
                                        const PathOptions& options = {});

  [[nodiscard]] std::size_t num_points() const { return points_.size(); }
  [[nodiscard]] std::size_t num_segments() const { return segments_.size(); }
  [[nodiscard]] std::size_t last_segment() const { return segments_.size() - 1; }
  [[nodiscard]] const Eigen::Vector3d& point(std::size_t i) const { return points_.at(i); }
  /// Unit (normalised) axis of point i.
  [[nodiscard]] const Eigen::Vector3d& axis(std::size_t i) const { return axes_.at(i); }
  [[nodiscard]] const std::vector<Eigen::Vector3d>& points() const { return points_; }
  [[nodiscard]] const std::vector<Eigen::Vector3d>& axes() const { return axes_; }
  [[nodiscard]] const Segment& segment(std::size_t k) const { return segments_.at(k); }
  [[nodiscard]] std::span<const Segment> segments() const { return segments_; }
  [[nodiscard]] const PathOptions& options() const { return options_; }
  /// Algorithm 1's switching rule (default: the letter's kEndPlane).
  [[nodiscard]] SegmentSwitching segment_switching() const { return switching_; }
  void set_segment_switching(SegmentSwitching switching);

  /// Total length sum_k dp_k (polyline).
  [[nodiscard]] double length() const { return length_; }
  /// Arc length at (k, lambda): arc_start_k + lambda, NOT clamped (negative before the
  /// start, > length() past the end).
  [[nodiscard]] double arc_length(std::size_t k, double lambda) const;
  /// Point on the (extended) segment line: p_d,k + lambda e_k. For logging.
  [[nodiscard]] Eigen::Vector3d desired_point(std::size_t k, double lambda) const;

  /// lambda = e_k . (p - p_d,k), k frozen.
  [[nodiscard]] double progress(std::size_t k, const Eigen::Vector3d& p) const;
  /// e_k.
  [[nodiscard]] const Eigen::Vector3d& tangent(std::size_t k) const { return segment(k).e; }
  /// Eq. 7 at progress lambda: R(r_k, clamp(lambda/dp_k, 0, 1) theta_k) n_d,k.
  [[nodiscard]] Eigen::Vector3d desired_axis(std::size_t k, double lambda) const;
  /// Eq. 7 at position p (k frozen).
  [[nodiscard]] Eigen::Vector3d desired_axis_at(std::size_t k, const Eigen::Vector3d& p) const;
  /// d n_d / d p = (theta_k / dp_k) (r_k x n_d) e_k^T if 0 <= gamma <= 1, else 0.
  [[nodiscard]] Eigen::Matrix3d desired_axis_jacobian(std::size_t k,
                                                      const Eigen::Vector3d& p) const;
  /// Signed lateral error w_k . (p - p_d,k); eqs. 10-11 are its absolute value.
  [[nodiscard]] double lateral_error(std::size_t k, const Eigen::Vector3d& p) const;
  /// Gradient of lateral_error with respect to p: w_k.
  [[nodiscard]] const Eigen::Vector3d& lateral_error_gradient(std::size_t k) const {
    return segment(k).w;
  }
  /// All of the above in one pass. With AxisInterpolation::kExtrapolated, eq. 7 is
  /// continued beyond gamma in [0, 1] (n_d = R(r_k, gamma theta_k) n_d,k for any gamma),
  /// which keeps n_d smooth in p for a solve with k frozen (see docs/ocp.md).
  [[nodiscard]] LocalGeometry local_geometry(
      std::size_t k, const Eigen::Vector3d& p,
      AxisInterpolation interpolation = AxisInterpolation::kClamped) const;

 private:
  Path() = default;
  friend Path detail::build_path(std::vector<Eigen::Vector3d> points,
                                 std::vector<Eigen::Vector3d> axes, const PathOptions& options,
                                 std::string_view source, std::span<const std::size_t> lines);

  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector3d> axes_;
  std::vector<Segment> segments_;
  PathOptions options_;
  double length_ = 0.0;
  SegmentSwitching switching_ = SegmentSwitching::kEndPlane;
};

/// Algorithm 1 (method.md section 3), exactly (with the path's default
/// SegmentSwitching::kEndPlane; kBisector replaces the test lambda > dp_k by
/// switch_normal . (p - p_d,k+1) > 0): starting at segment k0, moves forward
/// while lambda > dp_k and k is not the last segment; after a move, lambda < 0 is set
/// to 0 and the search stops. lambda < 0 on segment k0 itself is returned unchanged.
/// Terminates after at most num_segments() - k0 steps. Throws std::out_of_range if
/// k0 >= num_segments(). Allocation-free.
[[nodiscard]] TrackedPoint track_segment(const Path& path, const Eigen::Vector3d& p,
                                         std::size_t k0);

/// Algorithm 1 with a remembered, forward-only index. Holds a reference to the Path,
/// which must outlive it. Allocation-free.
class SegmentTracker {
 public:
  explicit SegmentTracker(const Path& path, std::size_t k0 = 0);
  /// Runs Algorithm 1 from the current index and stores the new index.
  TrackedPoint update(const Eigen::Vector3d& p);
  /// Runs Algorithm 1 from the current index without storing it.
  [[nodiscard]] TrackedPoint peek(const Eigen::Vector3d& p) const;
  /// Current segment index (never decreases except through reset()).
  [[nodiscard]] std::size_t index() const { return k_; }
  /// True once an update() reported past_end (the controller should stop).
  [[nodiscard]] bool finished() const { return finished_; }
  void reset(std::size_t k0 = 0);
  [[nodiscard]] const Path& path() const { return *path_; }

 private:
  const Path* path_;
  std::size_t k_ = 0;
  bool finished_ = false;
};

/// Parses the CSV format of docs/path.md: one row `x,y,z,nx,ny,nz` per point
/// (metres), optional header line, `#` comments, blank lines. `source_name` is used in
/// error messages.
[[nodiscard]] Path parse_path_csv(std::string_view text, std::string_view source_name = "<text>",
                                  const PathOptions& options = {});
/// Reads and parses a CSV file (error messages name the file).
[[nodiscard]] Path load_path_csv(const std::filesystem::path& file,
                                 const PathOptions& options = {});
/// The CSV text of a path (header line, normalised axes, shortest round-trip digits).
[[nodiscard]] std::string format_path_csv(const Path& path);
/// Writes format_path_csv(path) to file; throws PathError if it cannot be written.
void write_path_csv(const Path& path, const std::filesystem::path& file);

}  // namespace ppfc::problems
