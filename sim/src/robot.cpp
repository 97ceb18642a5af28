#include "ppfc/sim/robot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ppfc::sim {

namespace {
// Relative tolerance of the limit checks: a command exactly at a limit is not a violation.
constexpr double kRounding = 1e-9;
}  // namespace

void RobotOptions::validate() const {
  if (!std::isfinite(dt) || !(dt > 0.0)) throw std::invalid_argument("robot dt must be > 0");
  if (!std::isfinite(time_constant) || time_constant < 0.0) {
    throw std::invalid_argument("robot time_constant must be finite and >= 0");
  }
  for (Eigen::Index j = 0; j < jerk_limits.size(); ++j) {
    if (!(jerk_limits[j] > 0.0)) {
      throw std::invalid_argument("robot jerk limit " + std::to_string(j) + " must be > 0");
    }
  }
}

JointLimitMonitor::JointLimitMonitor(const kinematics::Chain& chain,
                                     const Eigen::VectorXd& jerk_limits)
    : q_min_(chain.position_lower()),
      q_max_(chain.position_upper()),
      qd_max_(chain.velocity_limits()),
      qdd_max_(chain.acceleration_limits()) {
  // None given: the URDF's (extension attributes; +infinity where it has none).
  qdj_max_ = jerk_limits.size() == 0 ? chain.jerk_limits() : jerk_limits;
  if (qdj_max_.size() != chain.num_joints()) {
    throw std::invalid_argument("robot: expected " + std::to_string(chain.num_joints()) +
                                " jerk limits, got " + std::to_string(qdj_max_.size()));
  }
}

void JointLimitMonitor::reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0) {
  const Eigen::Index n = q_min_.size();
  violations_ = 0;
  joint_violations_ = Eigen::VectorXi::Zero(n);
  min_margin_ = margin(q0);
  max_acc_ratio_ = 0.0;
  qd_old_ = qd0;
  acc_ = Eigen::VectorXd::Zero(n);
  have_acc_ = false;
  velocity_violations_ = acceleration_violations_ = jerk_violations_ = 0;
  max_vel_ratio_ = max_jerk_ratio_ = 0.0;
}

// q'' and q''' by differences of the robot's own samples, as its 1 kHz loop sees them.
bool JointLimitMonitor::check_derivatives(const Eigen::VectorXd& qd, double h) {
  bool active = false;
  for (Eigen::Index j = 0; j < qd.size(); ++j) {
    const double vr = std::abs(qd[j]) / qd_max_[j];
    max_vel_ratio_ = std::max(max_vel_ratio_, vr);
    if (vr > 1.0 + kRounding) ++velocity_violations_;
    active = active || vr >= kActiveRatio;
    const double acc = (qd[j] - qd_old_[j]) / h;
    if (std::isfinite(qdd_max_[j])) {
      const double ar = std::abs(acc) / qdd_max_[j];
      max_acc_ratio_ = std::max(max_acc_ratio_, ar);
      if (ar > 1.0 + kRounding) ++acceleration_violations_;
      active = active || ar >= kActiveRatio;
    }
    if (have_acc_ && std::isfinite(qdj_max_[j])) {
      const double jr = std::abs(acc - acc_[j]) / h / qdj_max_[j];
      max_jerk_ratio_ = std::max(max_jerk_ratio_, jr);
      if (jr > 1.0 + kRounding) ++jerk_violations_;
    }
    acc_[j] = acc;
  }
  have_acc_ = true;
  qd_old_ = qd;
  return active;
}

double JointLimitMonitor::margin(const Eigen::VectorXd& q) const {
  double m = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    m = std::min({m, q[j] - q_min_[j], q_max_[j] - q[j]});
  }
  return m;
}

void JointLimitMonitor::sample(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double h,
                               StepReport& rep) {
  if (check_derivatives(qd, h)) rep.limit_active = true;
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    if (q[j] < q_min_[j] || q[j] > q_max_[j]) {
      ++violations_;
      ++joint_violations_[j];
      rep.limit_violated = true;
    }
  }
  const double m = margin(q);
  rep.min_limit_margin = std::min(rep.min_limit_margin, m);
  if (m <= kActiveMargin) rep.limit_active = true;
  min_margin_ = std::min(min_margin_, m);
}

RobotSimulator::RobotSimulator(const kinematics::Chain& chain, const Eigen::VectorXd& q0,
                               const RobotOptions& options)
    : RobotSimulator(chain, q0, Eigen::VectorXd::Zero(chain.num_joints()), options) {}

RobotSimulator::RobotSimulator(const kinematics::Chain& chain, const Eigen::VectorXd& q0,
                               const Eigen::VectorXd& qd0, const RobotOptions& options)
    : options_(options), monitor_((options.validate(), chain), options.jerk_limits) {
  reset(q0, qd0);
}

void RobotSimulator::reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0) {
  const Eigen::Index n = monitor_.position_lower().size();
  if (q0.size() != n || qd0.size() != n) {
    throw std::invalid_argument("robot state: expected " + std::to_string(n) +
                                " joints, got q of size " + std::to_string(q0.size()) +
                                " and q' of size " + std::to_string(qd0.size()));
  }
  if (!q0.allFinite() || !qd0.allFinite()) throw std::invalid_argument("robot state not finite");
  q_ = q0;
  qd_ = qd0;
  cmd_ = Eigen::VectorXd::Zero(n);
  time_ = 0.0;
  saturated_steps_ = 0;
  max_ratio_ = 0.0;
  monitor_.reset(q0, qd0);
}

StepReport RobotSimulator::step(const Eigen::VectorXd& qd_cmd, double dt_step) {
  const Eigen::Index n = q_.size();
  if (qd_cmd.size() != n) {
    throw std::invalid_argument("robot step: command of size " + std::to_string(qd_cmd.size()) +
                                ", expected " + std::to_string(n));
  }
  if (!qd_cmd.allFinite()) throw std::invalid_argument("robot step: non-finite command");
  if (!std::isfinite(dt_step) || !(dt_step > 0.0)) {
    throw std::invalid_argument("robot step: dt must be > 0");
  }
  const Eigen::VectorXd& qd_max = monitor_.velocity_limits();
  StepReport rep;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double ratio = std::abs(qd_cmd[j]) / qd_max[j];
    rep.max_command_ratio = std::max(rep.max_command_ratio, ratio);
    if (ratio > 1.0) {
      ++rep.saturated_joints;
      cmd_[j] = options_.saturate ? std::copysign(qd_max[j], qd_cmd[j]) : qd_cmd[j];
    } else {
      cmd_[j] = qd_cmd[j];
    }
  }
  rep.command_saturated = rep.saturated_joints > 0;
  if (rep.command_saturated) ++saturated_steps_;
  max_ratio_ = std::max(max_ratio_, rep.max_command_ratio);

  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_step / options_.dt - 1e-9)));
  const double h = dt_step / substeps;
  const double tau = options_.time_constant;
  const double decay = tau > 0.0 ? std::exp(-h / tau) : 0.0;
  rep.substeps = substeps;
  rep.min_limit_margin = std::numeric_limits<double>::infinity();
  for (int s = 0; s < substeps; ++s) {
    if (tau > 0.0) {
      // Exact solution of tau q'' = c - q' over h.
      for (Eigen::Index j = 0; j < n; ++j) {
        const double e0 = qd_[j] - cmd_[j];
        q_[j] += h * cmd_[j] + tau * e0 * (1.0 - decay);
        qd_[j] = cmd_[j] + e0 * decay;
      }
    } else {
      qd_ = cmd_;
      q_ += h * qd_;
    }
    time_ += h;
    monitor_.sample(q_, qd_, h, rep);
  }
  return rep;
}

}  // namespace ppfc::sim
