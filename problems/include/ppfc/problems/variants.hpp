#pragma once
// Cost terms of the process variants (docs/variants.md), each written once as a
// ToolSpaceResidual function (automatic derivatives) and registered by name in a
// CostTermRegistry by register_variant_terms(), each with the process metrics it implies
// (ProcessTargets: torch angles, weave fit, tilt vs the cone):
//
//   torch_angles  {work_angle_deg, travel_angle_deg}         welding, 3 residuals
//       n_w(p) = R(e_k, work) R(w_k, travel) n_d(p),   r = n - n_w
//     i.e. the path's desired axis tilted by the travel (lead/lag) angle about the
//     path's lateral direction w_k and by the work angle about the tangent e_k. With
//     (e_k, n_m,k, w_k) right-handed, R(w_k, travel) n_m = cos(travel) n_m - sin(travel)
//     e_k: a positive travel angle turns the axis' tip against the travel direction
//     (the torch body leans forward: "push"), a positive work angle turns it toward +w_k.
//   weave_lateral {amplitude_mm, wavelength_mm}              welding, 1 residual
//       r = w_k . (p - p_d,k) - A sin(2 pi s / lambda_w),
//       s = arc_start_k + e_k . (p - p_d,k)
//     the lateral reference oscillates along the path; with k = k_i frozen, s is the
//     arc length of the projection of p onto segment k (continued beyond its ends), so
//     the residual is smooth in p (it replaces lateral_error).
//   axis_cone     {half_angle_deg}                           polishing, 1 residual
//       c = n . n_d(p),  r = max(0, cos(half_angle) - c)
//     zero inside the cone of the given half angle around n_d, growing like the
//     alignment term outside; the cost r^2 is C1 (continuous gradient) across the cone.
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/problems/tool_residual.hpp"

namespace ppfc::problems {

struct TorchAngles {
  static constexpr int kDimension = 3;
  double work_angle = 0.0;    // [rad]
  double travel_angle = 0.0;  // [rad]
  template <class T>
  void operator()(const ToolQuantities<T>& x, const SegmentFrame& s,
                  Eigen::Matrix<T, 3, 1>& r) const {
    const Eigen::Matrix3d M = rotation_matrix(s.e, work_angle) * rotation_matrix(s.w, travel_angle);
    r = x.n - M.cast<T>() * s.desired_axis(x.p);
  }
};

struct WeaveLateral {
  static constexpr int kDimension = 1;
  double amplitude = 0.0;   // [m]
  double wavelength = 1.0;  // [m]
  template <class T>
  void operator()(const ToolQuantities<T>& x, const SegmentFrame& s,
                  Eigen::Matrix<T, 1, 1>& r) const {
    using std::sin;
    const Eigen::Matrix<T, 3, 1> d = x.p - s.segment->p.cast<T>();
    const T arc = s.segment->arc_start + d.dot(s.e.cast<T>());
    r[0] = d.dot(s.w.cast<T>()) - amplitude * sin(2.0 * std::numbers::pi * arc / wavelength);
  }
};

struct AxisCone {
  static constexpr int kDimension = 1;
  double cos_half_angle = 1.0;
  template <class T>
  void operator()(const ToolQuantities<T>& x, const SegmentFrame& s,
                  Eigen::Matrix<T, 1, 1>& r) const {
    const T excess = T(cos_half_angle) - x.n.dot(s.desired_axis(x.p));
    r[0] = excess > T(0) ? excess : T(0);
  }
};

/// Registers torch_angles, weave_lateral and axis_cone in `registry`. Idempotent: names
/// already present are left alone.
void register_variant_terms(CostTermRegistry& registry);

/// Every built-in term: the letter's six (letter_term_registry()), ppfc's unbiased forms
/// (register_unbiased_terms()) and the variants'.
[[nodiscard]] CostTermRegistry builtin_term_registry();

/// The desired torch axis of torch_angles at a tracked point: n_d rotated by the
/// travel angle about w and the work angle about e (angles in radians).
[[nodiscard]] Eigen::Vector3d torch_axis(const Eigen::Vector3d& n_d, const Eigen::Vector3d& e,
                                         const Eigen::Vector3d& w, double work_angle,
                                         double travel_angle);

/// Work and travel angles [rad] of the tool axis n in the path frame (e, w, n_d): with
/// n_p = unit(n_d - (n_d.e) e) and w_p = e x n_p, travel = asin(-n.e) and
/// work = atan2(n.w_p, n.n_p) (the inverse of torch_axis for n_d _|_ e).
struct TorchAnglesMeasured {
  double work = 0.0, travel = 0.0;
};
[[nodiscard]] TorchAnglesMeasured measure_torch_angles(const Eigen::Vector3d& n,
                                                       const Eigen::Vector3d& e,
                                                       const Eigen::Vector3d& n_d);

}  // namespace ppfc::problems
