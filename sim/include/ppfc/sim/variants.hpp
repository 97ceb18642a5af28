#pragma once
// The world of the process variants (docs/variants.md):
//   - Fillet: two flat plates meeting at 90 degrees along a joint line (welding),
//   - generate_fillet_path: the weld path along the joint line, the desired axis
//     bisecting the plates, `height` (the contact-tip-to-work distance) above the joint,
//   - ContactForceSensor: a simulated contact (polishing): F = stiffness * penetration
//     (0 out of contact) + Gaussian noise, the penetration measured along the tool
//     axis n to the TRUE surface,
//   - ProcessMonitor: the per-variant metrics of a run (RunSummary::process_metrics).
#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/sim/sensor.hpp"
#include "ppfc/sim/surface.hpp"

namespace ppfc::sim {

/// Two half-planes (plates) through the joint line {origin + s a}, meeting at 90
/// degrees; the free space is the quarter-space around the unit bisector b (_|_ a)
/// between them. Plate normals (outward, into the free space): n_1 = R(a, +45 deg) b,
/// n_2 = R(a, -45 deg) b. Parameters: u = position along a [m]; v = distance from the
/// joint on the plate [m], v >= 0 on plate 1 (direction t_1 = n_1 x a... chosen with
/// t_1 . b > 0), v < 0 on plate 2. signed_distance = min(n_1.(x - o), n_2.(x - o)):
/// exact in the free space, correct in sign inside.
class FilletShape {
 public:
  static constexpr std::string_view kKind = "fillet";
  FilletShape(const Eigen::Vector3d& origin, const Eigen::Vector3d& joint_direction,
              const Eigen::Vector3d& bisector);

  [[nodiscard]] const Eigen::Vector3d& origin() const { return o_; }
  [[nodiscard]] const Eigen::Vector3d& joint_direction() const { return a_; }
  [[nodiscard]] const Eigen::Vector3d& bisector() const { return b_; }

 private:
  friend struct SurfaceGeometry<FilletShape>;
  Eigen::Vector3d o_, a_, b_, n1_, n2_, t1_, t2_;
};
using Fillet = BasicSurface<FilletShape>;
extern template class BasicSurface<FilletShape>;

/// The weld path along the joint of a Fillet: from origin + start a to origin +
/// (start + length) a, points at most point_spacing apart (both ends included), each
/// `height` above the joint along the bisector, desired axis -b (pointing into the
/// corner, bisecting the plates).
struct FilletPathOptions {
  double length = 0.06;          // [m]
  double start = -0.03;          // [m] along the joint from the origin
  double point_spacing = 0.002;  // [m]
  double height = 0.012;         // [m] contact-tip-to-work distance above the joint
  void validate() const;         // throws std::invalid_argument
};
[[nodiscard]] problems::Path generate_fillet_path(const Fillet& fillet,
                                                  const FilletPathOptions& options);

/// The simulated contact of a polishing tool: penetration = max(0, -d) with d the
/// distance along n from the tool point to the TRUE surface (negative inside, as the
/// distance sensor reports it), F = stiffness * penetration, measured with Gaussian
/// noise of noise_std (also out of contact: the sensor's noise floor).
struct ContactForceOptions {
  double stiffness = 5000.0;  // [N/m]
  double noise_std = 0.1;     // [N]
  std::uint64_t seed = 7;
};
struct ContactReading {
  bool contact = false;
  double penetration = 0.0;  // [m]
  double force_true = 0.0;   // [N]
  double force = 0.0;        // [N] measured
};
class ContactForceSensor {
 public:
  /// `true_surface` must outlive the sensor.
  ContactForceSensor(const Surface& true_surface, const ContactForceOptions& options);
  ContactReading measure(double time, const Eigen::Vector3d& tool_point,
                         const Eigen::Vector3d& tool_axis);
  /// The same noise on a contact a physics plant computed (its penetration [m] and
  /// normal force [N]) instead of the spring's.
  ContactReading measure(bool contact, double penetration, double force);

 private:
  const Surface* surface_;
  ContactForceOptions options_;
  DistanceSensor ray_;  // noise-free, wide range, reports penetration
  std::mt19937_64 rng_;
};

/// Accumulates the process metrics of a run. Which ones are filled depends on the
/// targets (problems::ProcessTargets): the cost terms declare theirs in their registry
/// entry (torch angles, weave fit, tilt vs the cone), a simulated contact force adds the
/// force figures. All angles in degrees, lengths in mm.
using ProcessTargets = problems::ProcessTargets;

class ProcessMonitor {
 public:
  explicit ProcessMonitor(ProcessTargets targets) : targets_(targets) {}
  const ProcessTargets& targets() const { return targets_; }
  /// One period. `in_statistics`: the period counts (settled, not stopped). e and n_d:
  /// the path tangent and desired axis at the tracked point; lateral error [m], arc
  /// length [m]; the contact reading (if a contact is simulated).
  void add(double dt, bool in_statistics, const Eigen::Vector3d& axis, const Eigen::Vector3d& e,
           const Eigen::Vector3d& n_d, double lateral_error, double arc_length,
           const ContactReading* contact);
  /// The metrics (empty when the run has no process targets).
  [[nodiscard]] std::map<std::string, double> metrics() const;

 private:
  ProcessTargets targets_;
  std::vector<double> work_err_, travel_err_, tilt_, force_err_;
  std::vector<double> lateral_, arc_;
  double contact_time_ = 0.0, stats_time_ = 0.0;
  long outside_cone_ = 0;
};

}  // namespace ppfc::sim
