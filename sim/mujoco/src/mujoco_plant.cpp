#include "ppfc/sim/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ppfc/sim/mujoco_surface.hpp"

namespace ppfc::sim {

using Eigen::VectorXd;

void JointFriction::torque(const VectorXd& qd, VectorXd& out) const {
  for (Eigen::Index j = 0; j < qd.size(); ++j) {
    out[j] = phi1[j] / (1.0 + std::exp(-phi2[j] * (qd[j] + phi3[j]))) -
             phi1[j] / (1.0 + std::exp(-phi2[j] * phi3[j]));
  }
}

namespace {

MujocoModelOptions controller_model(const MujocoModelOptions& plant) {
  MujocoModelOptions o = plant;
  o.payload_mass = 0.0;  // not in the joint controller's model
  o.surface = nullptr;   // nor the world
  o.tool_contact.radius = 0.0;
  return o;
}

void check(const MujocoPlantOptions& o, Eigen::Index n) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("mujoco plant: " + what); };
  if (!(o.model.timestep > 0.0) || !std::isfinite(o.model.timestep)) fail("timestep must be > 0");
  if (!(o.stiffness >= 0.0) || !(o.damping >= 0.0)) fail("stiffness and damping must be >= 0");
  if (!(o.torque_rate_limit > 0.0)) fail("torque_rate_limit must be > 0");
  if (!(o.latency >= 0.0) || !std::isfinite(o.latency)) fail("latency must be >= 0");
  if (!(o.noise_q >= 0.0) || !(o.noise_qd >= 0.0)) fail("noise must be >= 0");
  const ToolContactOptions& c = o.model.tool_contact;
  if (!(c.radius >= 0.0) || !std::isfinite(c.radius)) fail("tool contact radius must be >= 0");
  if (!(c.stiffness > 0.0) || !std::isfinite(c.stiffness) || !(c.damping_ratio >= 0.0) ||
      !(c.impedance > 0.0 && c.impedance < 1.0)) {
    fail("tool contact: stiffness > 0, damping_ratio >= 0 and impedance in (0, 1) expected");
  }
  if (o.torque_limits.size() != n) fail("expected " + std::to_string(n) + " torque limits");
  for (const JointFriction* f : {&o.friction, &o.friction_model}) {
    if (!f->empty() && (f->phi1.size() != n || f->phi2.size() != n || f->phi3.size() != n)) {
      fail("expected " + std::to_string(n) + " friction parameters per kind");
    }
  }
}

}  // namespace

bool MujocoRayCaster::cast(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double& t,
                           Eigen::Vector3d& hit) const {
  mjtByte groups[mjNGROUP] = {};
  groups[kSurfaceGeomGroup] = 1;
  const Eigen::Vector3d start = p - kBackoff * n;
  int geom = -1;
  const double s =
      mj_ray(model_->model(), model_->data(), start.data(), n.data(), groups, 1, -1, &geom);
  if (s < 0.0) return false;
  t = s - kBackoff;
  hit = p + t * n;
  return true;
}

MujocoPlant::MujocoPlant(const kinematics::Chain& chain, const VectorXd& q0,
                         const MujocoPlantOptions& options)
    : options_(options),
      plant_(chain, options.model),
      model_(chain, controller_model(options.model)),
      monitor_(chain, options.jerk_limits),
      qd_max_(chain.velocity_limits()),
      rng_(options.seed) {
  const Eigen::Index n = chain.num_joints();
  check(options_, n);
  if (q0.size() != n || !q0.allFinite()) {
    throw std::invalid_argument("mujoco plant: q0 must hold " + std::to_string(n) +
                                " finite values");
  }
  mjData* d = plant_.data();
  for (Eigen::Index j = 0; j < n; ++j) d->qpos[j] = q0[j];
  mj_forward(plant_.model(), d);
  q_ = q0;
  qd_ = VectorXd::Zero(n);
  q_ref_ = q0;
  qd_ref_ = qdd_ref_ = cmd_ = tau_ = acc_ = mtau_ = friction_ = VectorXd::Zero(n);
  monitor_.reset(q_, qd_);
  const auto ring =
      static_cast<std::size_t>(std::llround(options_.latency / options_.model.timestep)) + 1;
  queue_.assign(ring, VectorXd::Zero(n));
  stamps_.assign(ring, 0.0);
  // The joint controller's first torque: gravity held (the arm starts at rest, its
  // brakes released with the torque already there: no rate limit).
  control(std::numeric_limits<double>::infinity());
  figures_ = {};
  sense();
  sense_contact();
}

void MujocoPlant::sense() {
  const mjData* d = plant_.data();
  const Eigen::Index n = q_.size();
  q_meas_.resize(n);
  qd_meas_.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    q_[j] = d->qpos[j];
    qd_[j] = d->qvel[j];
    q_meas_[j] = q_[j] + (options_.noise_q > 0.0 ? options_.noise_q * normal_(rng_) : 0.0);
    qd_meas_[j] = qd_[j] + (options_.noise_qd > 0.0 ? options_.noise_qd * normal_(rng_) : 0.0);
  }
  // Every entry but the one applied now (at head_) is still in flight.
  if (!options_.latency_compensation || queue_.size() < 2) return;
  const double h = plant_.model()->opt.timestep;
  for (std::size_t k = 1; k < queue_.size(); ++k) {
    q_meas_ += h * queue_[(head_ + k) % queue_.size()];
  }
  qd_meas_ = queue_[(head_ + queue_.size() - 1) % queue_.size()];  // the newest
}

void MujocoPlant::sense_contact() {
  const int tool = plant_.tool_geom();
  if (tool < 0) return;
  const mjModel* m = plant_.model();
  const mjData* d = plant_.data();
  contact_ = {};
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != tool && c.geom2 != tool) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    contact_.force += f[0];  // the normal force (contact frame x)
    contact_.penetration = std::max(contact_.penetration, -c.dist);
    contact_.contact = true;
  }
}

// The impedance law on the controller's own model at the plant's state; `h`: the time
// since the last torque (for its rate limit).
void MujocoPlant::control(double h) {
  const mjModel* m = model_.model();
  mjData* c = model_.data();
  const Eigen::Index n = q_.size();
  for (Eigen::Index j = 0; j < n; ++j) {
    c->qpos[j] = q_[j];
    c->qvel[j] = qd_[j];
    acc_[j] = qdd_ref_[j] + options_.damping * (qd_ref_[j] - qd_[j]) +
              options_.stiffness * (q_ref_[j] - q_[j]);
  }
  mj_forward(m, c);  // M(q) and b(q, q') of the controller's model
  mj_mulM(m, c, mtau_.data(), acc_.data());
  const JointFriction& model =
      options_.friction_model.empty() ? options_.friction : options_.friction_model;
  if (!model.empty() && options_.friction_compensation) {
    model.torque(qd_ref_, friction_);
  } else {
    friction_.setZero();
  }
  const double max_step = options_.torque_rate_limit * h;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double demand = mtau_[j] + c->qfrc_bias[j] + friction_[j];
    const double limit = options_.torque_limits[j];
    figures_.max_torque_ratio = std::max(figures_.max_torque_ratio, std::abs(demand) / limit);
    double tau = demand;
    if (std::abs(tau - tau_[j]) > max_step) {
      tau = tau_[j] + std::copysign(max_step, tau - tau_[j]);
      ++figures_.torque_rate_limited;
    }
    if (std::abs(tau) > limit) {
      tau = std::copysign(limit, tau);
      ++figures_.torque_limit_violations;
    }
    tau_[j] = tau;
  }
}

StepReport MujocoPlant::step(const VectorXd& qd_cmd, double dt_step) {
  const Eigen::Index n = q_.size();
  if (qd_cmd.size() != n || !qd_cmd.allFinite()) {
    throw std::invalid_argument("mujoco plant step: the command must hold " + std::to_string(n) +
                                " finite values");
  }
  if (!(dt_step > 0.0) || !std::isfinite(dt_step)) {
    throw std::invalid_argument("mujoco plant step: dt must be > 0");
  }
  StepReport rep;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double ratio = std::abs(qd_cmd[j]) / qd_max_[j];
    rep.max_command_ratio = std::max(rep.max_command_ratio, ratio);
    if (ratio > 1.0) ++rep.saturated_joints;
    cmd_[j] = ratio > 1.0 && options_.saturate ? std::copysign(qd_max_[j], qd_cmd[j]) : qd_cmd[j];
  }
  rep.command_saturated = rep.saturated_joints > 0;
  if (rep.command_saturated) ++saturated_steps_;
  const mjModel* m = plant_.model();
  mjData* d = plant_.data();
  const double h = m->opt.timestep;
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_step / h - 1e-9)));
  rep.substeps = substeps;
  rep.min_limit_margin = std::numeric_limits<double>::infinity();
  for (int s = 0; s < substeps; ++s) {
    // The command enters the ring now and leaves it `latency` later.
    queue_[head_] = cmd_;
    stamps_[head_] = time_;
    head_ = (head_ + 1) % queue_.size();
    const VectorXd& delayed = queue_[head_];
    delay_ = time_ - stamps_[head_];
    qdd_ref_ = (delayed - qd_ref_) / h;
    qd_ref_ = delayed;
    q_ref_ += h * qd_ref_;
    control(h);
    if (!options_.friction.empty()) options_.friction.torque(qd_, friction_);
    for (Eigen::Index j = 0; j < n; ++j) {
      d->qfrc_applied[j] = tau_[j] - (options_.friction.empty() ? 0.0 : friction_[j]);
    }
    mj_step(m, d);
    time_ += h;
    sense();
    sense_contact();
    monitor_.sample(q_, qd_, h, rep);
  }
  return rep;
}

}  // namespace ppfc::sim
