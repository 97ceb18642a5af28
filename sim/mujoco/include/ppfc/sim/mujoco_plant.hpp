#pragma once
// The MuJoCo plant (docs/simulation.md "The MuJoCo plant"): the arm's rigid-body
// dynamics in MuJoCo behind the interface of the real arm. The joint-velocity command
// reaches the 1 kHz joint controller `latency` later; the controller integrates it to a
// reference (q_r, q'_r, q''_r) and applies the computed-torque impedance law
//   tau = M(q) (q''_r + D (q'_r - q') + K (q_r - q)) + b(q, q') + tau_f(q'_r)
// with M and the bias b (gravity, Coriolis) of its own model (the arm and the tool;
// not an unmodelled payload), tau_f the friction model it compensates. The torque is
// clipped to the torque-rate and torque limits (every clip counted); the plant adds the
// arm's joint friction (Gaz et al. 2019) and integrates; the controller outside reads
// q and q' with noise, predicted over the latency by the commands in flight.
#include <Eigen/Core>

#include <memory>
#include <random>
#include <vector>

#include "ppfc/sim/mujoco_model.hpp"
#include "ppfc/sim/plant.hpp"

namespace ppfc::sim {

// Joint friction, per joint the sigmoid model of ppfc::kinematics::PandaFriction; empty
// vectors: none.
struct JointFriction {
  Eigen::VectorXd phi1, phi2, phi3;
  [[nodiscard]] bool empty() const { return phi1.size() == 0; }
  /// tau_f(q') [N m], the torque friction takes (opposes motion: subtract it).
  void torque(const Eigen::VectorXd& qd, Eigen::VectorXd& out) const;
};

struct MujocoPlantOptions {
  MujocoModelOptions model;           // timestep: the joint controller's period too
  double stiffness = 2500.0;          // K [1/s^2]
  double damping = 100.0;             // D [1/s]
  Eigen::VectorXd torque_limits;      // [N m] per joint (+inf: none)
  double torque_rate_limit = 1000.0;  // [N m/s]
  JointFriction friction;             // the plant's
  bool friction_compensation = true;  // the controller adds `friction`'s torque at q'_r
  // The friction model the controller compensates with; empty: `friction` (it knows the
  // plant's). Another one is a friction mismatch.
  JointFriction friction_model;
  double latency = 0.01;  // [s] command latency (rounded to timesteps)
  // The controller's predictor: the measured state is advanced over the latency by the
  // commands still in flight (the controller sent them, so it knows them).
  bool latency_compensation = true;
  double noise_q = 0.0, noise_qd = 0.0;  // [rad], [rad/s] standard deviations
  std::uint64_t seed = 1;
  bool saturate = true;         // clip commands to the velocity limits
  Eigen::VectorXd jerk_limits;  // for the limit counters (empty: the chain's)
};

// The distance sensor's ray by mj_ray on the true-surface geom group only (the robot's
// own geoms, the tool, are not seen). It starts kBackoff behind p along -n, so that a
// tool point inside the surface reads its (negative) penetration: t = hit - kBackoff.
class MujocoRayCaster final : public RayCaster {
 public:
  static constexpr double kBackoff = 0.05;  // [m] deepest penetration read
  explicit MujocoRayCaster(const MujocoModel& model) : model_(&model) {}
  [[nodiscard]] bool cast(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double& t,
                          Eigen::Vector3d& hit) const override;

 private:
  const MujocoModel* model_;
};

class MujocoPlant final : public Plant {
 public:
  /// Throws std::invalid_argument for a chain without inertial data (naming the link)
  /// or bad options, std::runtime_error if MuJoCo refuses the model.
  MujocoPlant(const kinematics::Chain& chain, const Eigen::VectorXd& q0,
              const MujocoPlantOptions& options);

  StepReport step(const Eigen::VectorXd& qd_cmd, double dt_step) override;
  [[nodiscard]] const Eigen::VectorXd& q() const override { return q_; }
  [[nodiscard]] const Eigen::VectorXd& qd() const override { return qd_; }
  [[nodiscard]] const Eigen::VectorXd& measured_q() const override { return q_meas_; }
  [[nodiscard]] const Eigen::VectorXd& measured_qd() const override { return qd_meas_; }
  [[nodiscard]] double command_delay() const override { return delay_; }
  [[nodiscard]] const JointLimitMonitor& limits() const override { return monitor_; }
  [[nodiscard]] PlantFigures figures() const override { return figures_; }
  [[nodiscard]] long saturated_steps() const override { return saturated_steps_; }

  /// mj_ray onto the true surface's geoms (null without them): see MujocoRayCaster.
  [[nodiscard]] const RayCaster* ray_caster() const override {
    return plant_.has_surface() ? &caster_ : nullptr;
  }
  [[nodiscard]] bool simulates_contact() const override {
    return plant_.tool_geom() >= 0 && plant_.has_surface();
  }
  /// The tool geom's contacts of the last timestep (mj_contactForce's normal forces).
  [[nodiscard]] PlantContact contact() const override { return contact_; }

  /// The torque applied in the last timestep [N m] (after the limits).
  [[nodiscard]] const Eigen::VectorXd& torque() const { return tau_; }
  [[nodiscard]] const MujocoModel& plant_model() const { return plant_; }
  [[nodiscard]] double time() const { return time_; }

 private:
  void control(double h);  // one joint-controller period: tau_ from the reference
  void sense();            // q_, qd_ and the noisy measurement from the plant's data
  void sense_contact();    // contact_ from the plant's contacts

  MujocoPlantOptions options_;
  MujocoModel plant_;  // the true arm (with the payload)
  MujocoModel model_;  // the joint controller's model of it (without)
  MujocoRayCaster caster_{plant_};
  PlantContact contact_;
  JointLimitMonitor monitor_;
  Eigen::VectorXd qd_max_;
  Eigen::VectorXd q_, qd_, q_meas_, qd_meas_;
  Eigen::VectorXd q_ref_, qd_ref_, qdd_ref_, cmd_;
  Eigen::VectorXd tau_, acc_, mtau_, friction_;
  // Commands in flight (one per timestep), a ring of latency / timestep + 1 entries.
  std::vector<Eigen::VectorXd> queue_;
  std::vector<double> stamps_;
  std::size_t head_ = 0;
  double time_ = 0.0, delay_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  PlantFigures figures_;
  long saturated_steps_ = 0;
};

/// The plant factory of plant.kind "mujoco" (RunOptions::plants): the scenario's plant
/// section on the world's chain from the start configuration.
[[nodiscard]] PlantFactory mujoco_plant_factory();

}  // namespace ppfc::sim
