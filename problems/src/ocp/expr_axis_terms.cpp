// The blended axis_cross term through the modelling layer (expr_axis_terms.hpp).
#include "ppfc/problems/expr_axis_terms.hpp"

#include <algorithm>
#include <memory>

namespace ppfc::problems {

namespace {

using nlp::Expr;
using Vec3 = Eigen::Matrix<Expr, 3, 1>;

Vec3 parameter3(int first) {
  return Vec3(Expr::parameter(first), Expr::parameter(first + 1), Expr::parameter(first + 2));
}

// Eq. 7 continued on the segment whose parameters start at `first` (Rodrigues).
Vec3 extrapolated(int first, const Vec3& p) {
  const Vec3 p_d = parameter3(first), e = parameter3(first + 3), n0 = parameter3(first + 6),
             r_x_n0 = parameter3(first + 9), r = parameter3(first + 12);
  const Expr r_dot_n0 = Expr::parameter(first + 15);
  const Expr theta_per_length = Expr::parameter(first + 16);
  const Expr a = theta_per_length * e.dot(p - p_d);
  const Expr c = cos(a), s = sin(a);
  return n0 * c + r_x_n0 * s + r * (r_dot_n0 * (1.0 - c));
}

Vec3 normalized(const Vec3& m) {
  const Expr inv = 1.0 / sqrt(m.dot(m));
  return m * inv;
}

void segment_data(const Segment& s, double* p) {
  Eigen::Map<Eigen::Matrix<double, ExprBlendedAxisCross::kSegmentParameters, 1>> out(p);
  out << s.p, s.e, s.n, s.r.cross(s.n), s.r, s.r.dot(s.n), s.theta / s.length;
}

}  // namespace

ExprBlendedAxisCross::ExprBlendedAxisCross(const kinematics::Chain& chain)
    : n_(chain.num_joints()), p_(kNumParameters, 0.0), x_(static_cast<std::size_t>(2 * n_), 0.0) {
  constexpr int kPrev = 0, kOwn = kSegmentParameters, kNext = 2 * kSegmentParameters;
  constexpr int kStart = 3 * kSegmentParameters, kEnd = kStart + kCornerParameters;
  nlp::ExprVector x(2 * n_);
  for (int j = 0; j < 2 * n_; ++j) x[j] = Expr::variable(j);
  const nlp::ExprVector y = nlp::call(std::make_shared<ToolKinematicsFunction>(chain, false), x);
  const Vec3 p = y.segment<3>(0), n = y.segment<3>(3);
  const Vec3 n_prev = extrapolated(kPrev, p), n_own = extrapolated(kOwn, p),
             n_next = extrapolated(kNext, p);
  // A corner's blend: beta = smoothstep of sigma / delta clamped to [-1, 1] (0 and 1 at
  // the window's ends, with zero slope), then normalised.
  auto corner = [&](int first, const Vec3& before, const Vec3& after, Expr& sigma, Expr& delta) {
    sigma = parameter3(first + 3).dot(p - parameter3(first));
    delta = Expr::parameter(first + 6);
    const Expr t = min(max(sigma / delta, -1.0), 1.0);
    const Expr beta = 0.5 + 0.75 * t - 0.25 * t * t * t;
    return normalized(before * (1.0 - beta) + after * beta);
  };
  Expr sigma_start, delta_start, sigma_end, delta_end;
  const Vec3 start = corner(kStart, n_prev, n_own, sigma_start, delta_start);
  const Vec3 end = corner(kEnd, n_own, n_next, sigma_end, delta_end);
  // detail::blended_axis: the start corner's window when sigma < delta there, else the
  // end corner's when sigma > -delta, else the segment's own extrapolation.
  const Expr in_start = Expr::parameter(kStart + 7) * (1.0 - step(sigma_start - delta_start));
  const Expr in_end = Expr::parameter(kEnd + 7) * (1.0 - step(-(sigma_end + delta_end)));
  const Vec3 n_d = start * in_start + (end * in_end + n_own * (1.0 - in_end)) * (1.0 - in_start);
  const Vec3 r = n.cross(n_d);
  r_ = {r[0], r[1], r[2]};
  tapes_ = StageResidualTapes(r_, n_, kNumParameters);
  dr_dqd_.setZero(3, n_);
}

void ExprBlendedAxisCross::stage_parameters(const Path& path, std::size_t k, double* p) {
  const std::size_t m = path.num_segments();
  const Segment& own = path.segment(k);
  segment_data(k >= 1 ? path.segment(k - 1) : own, p);
  segment_data(own, p + kSegmentParameters);
  segment_data(k + 1 < m ? path.segment(k + 1) : own, p + 2 * kSegmentParameters);
  // Corner c lies between segments c - 1 and c (path_blend.cpp).
  auto corner = [&](std::size_t c, bool exists, double* out) {
    Eigen::Map<Eigen::Matrix<double, kCornerParameters, 1>> o(out);
    if (!exists) {
      o << own.p, own.e, 1.0, 0.0;
      return;
    }
    const double delta =
        kAxisBlendFraction * std::min(path.segment(c - 1).length, path.segment(c).length);
    o << path.point(c), path.segment(c - 1).switch_normal, delta, 1.0;
  };
  corner(k, k >= 1, p + 3 * kSegmentParameters);
  corner(k + 1, k + 1 < m, p + 3 * kSegmentParameters + kCornerParameters);
}

void ExprBlendedAxisCross::load(const Eigen::VectorXd& q) {
  std::copy(q.data(), q.data() + n_, x_.begin());  // q' is not read: r depends on q only
}

void ExprBlendedAxisCross::calc(const Eigen::VectorXd& q, Eigen::Ref<Eigen::Vector3d> r) {
  load(q);
  tapes_.residual.evaluate(x_.data(), p_.data(), nullptr, r.data());
}

void ExprBlendedAxisCross::calc_diff(const Eigen::VectorXd& q, Eigen::Ref<Eigen::MatrixXd> dr_dq) {
  load(q);
  tapes_.jacobian(x_.data(), p_.data(), dr_dq, dr_dqd_);
}

}  // namespace ppfc::problems
