// AxisInterpolation::kBlended: a desired axis that is continuous across segment
// switches (docs/ocp.md). On its own segment, eq. 7 continued beyond gamma in [0, 1];
// near corner c (point c, between segments c-1 and c) the two segments' axes are blended
// by a C1 step in sigma = s_c-1 . (p - p_d,c), the signed distance to the switching plane
// of Algorithm 1 (normal s_c-1 = switch_normal of segment c-1). The blend only depends on
// the corner, not on which of its two segments is frozen, so n_d is the same on both
// sides of a switch.
#include <Eigen/Geometry>

#include <algorithm>

#include "ppfc/problems/path.hpp"

namespace ppfc::problems::detail {

namespace {

// Eq. 7 continued on segment s at p, and its derivative (theta/dp) (r x n) e^T.
void extrapolated(const Segment& s, const Eigen::Vector3d& p, Eigen::Vector3d& n,
                  Eigen::Matrix3d& dn) {
  const double gamma = s.e.dot(p - s.p) / s.length;
  n = rotate(s.r, gamma * s.theta, s.n);
  if (s.theta == 0.0) {
    dn.setZero();
  } else {
    dn.noalias() = (s.theta / s.length) * s.r.cross(n) * s.e.transpose();
  }
}

}  // namespace

void blended_axis(const Path& path, std::size_t k, const Eigen::Vector3d& p, Eigen::Vector3d& n_d,
                  Eigen::Matrix3d& dn_d_dp) {
  auto sigma = [&](std::size_t c) {
    return path.segment(c - 1).switch_normal.dot(p - path.point(c));
  };
  auto delta = [&](std::size_t c) {
    return kAxisBlendFraction * std::min(path.segment(c - 1).length, path.segment(c).length);
  };
  // The corner whose window p is in (or behind): the start corner k, else the end
  // corner k+1; none on a segment's middle part.
  std::size_t c = 0;
  if (k >= 1 && sigma(k) < delta(k)) {
    c = k;
  } else if (k + 1 < path.num_segments() && sigma(k + 1) > -delta(k + 1)) {
    c = k + 1;
  }
  if (c == 0) {
    extrapolated(path.segment(k), p, n_d, dn_d_dp);
    return;
  }
  const double d = delta(c);
  const double x = sigma(c) / d;
  if (x <= -1.0 || x >= 1.0) {
    extrapolated(path.segment(x <= -1.0 ? c - 1 : c), p, n_d, dn_d_dp);
    return;
  }
  // beta = smoothstep on [-1, 1]: 0 and 1 with zero slope at the ends.
  const double beta = 0.5 + 0.75 * x - 0.25 * x * x * x;
  const double dbeta_dsigma = 0.75 * (1.0 - x * x) / d;
  Eigen::Vector3d na, nb;
  Eigen::Matrix3d dna, dnb;
  extrapolated(path.segment(c - 1), p, na, dna);
  extrapolated(path.segment(c), p, nb, dnb);
  const Eigen::Vector3d m = (1.0 - beta) * na + beta * nb;
  Eigen::Matrix3d dm = (1.0 - beta) * dna + beta * dnb;
  dm.noalias() += (nb - na) * (dbeta_dsigma * path.segment(c - 1).switch_normal.transpose());
  // n_d = m / |m|: d n_d = (I - n_d n_d^T) dm / |m|.
  const double norm = m.norm();
  n_d = m / norm;
  dn_d_dp.noalias() = (Eigen::Matrix3d::Identity() - n_d * n_d.transpose()) * dm / norm;
}

}  // namespace ppfc::problems::detail
