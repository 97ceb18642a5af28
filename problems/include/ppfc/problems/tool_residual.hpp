#pragma once
// Automatic derivatives for new cost terms written in tool space. A process variant
// (welding, polishing, ...) usually wants a cost on the tool point p, the tool axis n
// and the tool velocity v = J_p q' relative to the path; writing its derivatives through
// the kinematics by hand is where mistakes happen. Here the user writes the residual
// once, as a template over the scalar type,
//
//   struct TravelAngle {
//     static constexpr int kDimension = 1;
//     template <class T>
//     void operator()(const ToolQuantities<T>& x, const SegmentFrame& s,
//                     Eigen::Matrix<T, 1, 1>& r) const {
//       r[0] = x.n.dot(s.e) - std::sin(0.2);   // lead angle of 0.2 rad
//     }
//   };
//   auto term = std::make_shared<ToolSpaceResidual<TravelAngle>>("travel_angle");
//
// and ToolSpaceResidual differentiates it with respect to (p, n, v) by forward-mode AD
// (9 fixed-size directions, no allocation), then chains through the analytic kinematics:
//   dr/dq = dr/dp J_p + dr/dn dn/dq + dr/dv d(J_p q')/dq,   dr/dq' = dr/dv J_p.
// Eigen's AutoDiff module does not include Eigen/Core itself: it must come first.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <string>
#include <utility>

#include "ppfc/problems/stage.hpp"

namespace ppfc::problems {

// Tool-space quantities at one prediction step, as AD (or plain) scalars.
template <class T>
struct ToolQuantities {
  Eigen::Matrix<T, 3, 1> p;  // tool point
  Eigen::Matrix<T, 3, 1> n;  // tool axis (unit)
  Eigen::Matrix<T, 3, 1> v;  // tool linear velocity J_p q'
};

// The frozen segment k_i and the step, as constants.
struct SegmentFrame {
  const Segment* segment = nullptr;
  Eigen::Vector3d e, w, n_mid;  // tangent, plane normal, mid axis
  int step = 0;                 // i (1-based)
  double dt = 0.0, v_d = 0.0;
  // Eq. 7 continued beyond the segment (as the OCP uses it), for any scalar type.
  template <class T>
  Eigen::Matrix<T, 3, 1> desired_axis(const Eigen::Matrix<T, 3, 1>& p) const {
    using std::cos;
    using std::sin;
    const Segment& s = *segment;
    const T gamma = (p - s.p.cast<T>()).dot(s.e.cast<T>()) / s.length;
    const T a = gamma * s.theta;
    const Eigen::Matrix<T, 3, 1> n0 = s.n.cast<T>();
    const Eigen::Matrix<T, 3, 1> r = s.r.cast<T>();
    // Rodrigues.
    return n0 * cos(a) + r.cross(n0) * sin(a) + r * (r.dot(n0)) * (T(1) - cos(a));
  }
};

template <class F>
class ToolSpaceResidual final : public StageResidual {
 public:
  static constexpr int kDim = F::kDimension;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;

  explicit ToolSpaceResidual(std::string name, F f = F{}, bool reads_velocity = true)
      : name_(std::move(name)), f_(std::move(f)), reads_velocity_(reads_velocity) {}

  std::string name() const override { return name_; }
  int dimension(int) const override { return kDim; }
  unsigned reads() const override { return reads_velocity_ ? (kReadsQ | kReadsQd) : kReadsQ; }
  kinematics::Level kinematics_level() const override {
    return reads_velocity_ ? kinematics::Level::kSecondOrder : kinematics::Level::kJacobian;
  }

  void calc(const StageContext& ctx, const StageData& d,
            Eigen::Ref<Eigen::VectorXd> r) const override {
    const SegmentFrame s = frame(ctx, d);
    ToolQuantities<double> x{d.kin.position, d.kin.axis,
                             reads_velocity_ ? d.kin.linear_velocity : Eigen::Vector3d::Zero()};
    Eigen::Matrix<double, kDim, 1> out;
    f_(x, s, out);
    r = out;
  }

  void calc_diff(const StageContext& ctx, const StageData& d, StagePartials& J) const override {
    const SegmentFrame s = frame(ctx, d);
    ToolQuantities<AD> x;
    for (int k = 0; k < 3; ++k) {
      x.p[k] = AD(d.kin.position[k], 9, k);
      x.n[k] = AD(d.kin.axis[k], 9, 3 + k);
      x.v[k] = AD(reads_velocity_ ? d.kin.linear_velocity[k] : 0.0, 9, 6 + k);
    }
    Eigen::Matrix<AD, kDim, 1> out;
    f_(x, s, out);
    Eigen::Matrix<double, kDim, 9> D;
    for (int i = 0; i < kDim; ++i) D.row(i) = out[i].derivatives().transpose();
    const auto Jp = d.kin.jacobian.template topRows<3>();
    J.dq.noalias() = D.template leftCols<3>() * Jp;
    J.dq.noalias() += D.template middleCols<3>(3) * d.kin.dn_dq;
    if (reads_velocity_) {
      J.dq.noalias() += D.template rightCols<3>() * d.kin.djp_qd_dq;
      J.dqd.noalias() = D.template rightCols<3>() * Jp;
    }
  }

  const F& function() const { return f_; }

 private:
  static SegmentFrame frame(const StageContext& ctx, const StageData& d) {
    SegmentFrame s;
    s.segment = &ctx.path->segment(d.k);
    s.e = s.segment->e;
    s.w = s.segment->w;
    s.n_mid = s.segment->n_mid;
    s.step = d.step;
    s.dt = ctx.dt;
    s.v_d = ctx.v_d;
    return s;
  }

  std::string name_;
  F f_;
  bool reads_velocity_;
};

}  // namespace ppfc::problems
