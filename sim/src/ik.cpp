#include "ppfc/sim/ik.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/problems/path.hpp"

namespace ppfc::sim {

IkResult solve_ik(const kinematics::Chain& chain, const Eigen::Vector3d& target_point,
                  const Eigen::Vector3d& target_axis, const Eigen::VectorXd& seed,
                  const IkOptions& options) {
  const int n = chain.num_joints();
  if (seed.size() != n) {
    throw std::invalid_argument("solve_ik: seed of size " + std::to_string(seed.size()) +
                                ", the chain has " + std::to_string(n) + " joints");
  }
  if (options.nominal.size() != 0 && options.nominal.size() != n) {
    throw std::invalid_argument("solve_ik: nominal posture of size " +
                                std::to_string(options.nominal.size()) + ", expected " +
                                std::to_string(n));
  }
  if (!seed.allFinite() || !target_point.allFinite() || !target_axis.allFinite() ||
      target_axis.norm() < 1e-12) {
    throw std::invalid_argument("solve_ik: non-finite input or zero target axis");
  }
  const Eigen::Vector3d nt = target_axis.normalized();
  const Eigen::VectorXd lo = chain.position_lower().array() + options.limit_margin;
  const Eigen::VectorXd hi = chain.position_upper().array() - options.limit_margin;
  if ((lo.array() > hi.array()).any()) {
    throw std::invalid_argument("solve_ik: limit_margin larger than half a joint range");
  }
  const Eigen::VectorXd nominal = options.nominal.size() == n ? options.nominal : seed;

  IkResult res;
  res.q = seed.cwiseMax(lo).cwiseMin(hi);
  kinematics::ChainData d(chain);
  Eigen::Matrix<double, 5, Eigen::Dynamic> J(5, n);
  Eigen::Matrix<double, 5, 1> e;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (int it = 0;; ++it) {
    kinematics::compute_jacobian(chain, d, res.q);
    const Eigen::Vector3d ep = target_point - d.position;
    const Eigen::Vector3d& na = d.axis;
    const Eigen::Vector3d cross = na.cross(nt);
    const double angle = std::atan2(cross.norm(), na.dot(nt));
    res.position_error = ep.norm();
    res.axis_error = angle;
    res.iterations = it;
    if (res.position_error <= options.position_tolerance && angle <= options.axis_tolerance) {
      res.success = true;
      res.message = "converged in " + std::to_string(it) + " iterations";
      return res;
    }
    if (it >= options.max_iterations) break;
    // Rotation vector taking n to n_t (a perpendicular axis when antiparallel).
    Eigen::Vector3d rot_axis = cross.norm() > 1e-12 ? Eigen::Vector3d(cross.normalized())
                                                    : problems::perpendicular_unit(na);
    const Eigen::Vector3d ea = angle * rot_axis;
    const Eigen::Vector3d b1 = problems::perpendicular_unit(na);
    const Eigen::Vector3d b2 = na.cross(b1);
    J.topRows<3>() = d.jacobian.topRows<3>();
    J.row(3) = b1.transpose() * d.jacobian.bottomRows<3>();
    J.row(4) = b2.transpose() * d.jacobian.bottomRows<3>();
    e.head<3>() = ep;
    e[3] = b1.dot(ea);
    e[4] = b2.dot(ea);
    const double scale = std::min(1.0, e.norm() / 1e-2);
    const double lambda2 = std::pow(options.damping * scale, 2);
    const Eigen::Matrix<double, 5, 5> JJt = J * J.transpose();
    const Eigen::Matrix<double, 5, 5> A = JJt + lambda2 * Eigen::Matrix<double, 5, 5>::Identity();
    Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
    const Eigen::Matrix<double, 5, 5> A0 = JJt + 1e-12 * Eigen::Matrix<double, 5, 5>::Identity();
    const Eigen::MatrixXd N = I - J.transpose() * A0.ldlt().solve(J);
    dq += options.null_space_gain * (N * (nominal - res.q));
    const double step = dq.lpNorm<Eigen::Infinity>();
    if (step > options.max_step) dq *= options.max_step / step;
    res.q = (res.q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  res.success = false;
  res.message = "did not converge in " + std::to_string(options.max_iterations) +
                " iterations: position error " + std::to_string(res.position_error) +
                " m, axis error " + std::to_string(res.axis_error) +
                " rad (target unreachable inside the limits minus the margin?)";
  return res;
}

}  // namespace ppfc::sim
