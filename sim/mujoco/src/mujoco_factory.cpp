// plant.kind "mujoco": the scenario's plant section (docs/scenario.md "plant") as
// MujocoPlantOptions.
#include "ppfc/kinematics/panda.hpp"
#include "ppfc/sim/mujoco_plant.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::sim {

namespace {

// The polishing tool's contact sphere [m] (the pad's front: its centre this far behind
// the TCP).
constexpr double kToolRadius = 0.005;

// The identified Panda friction (Gaz et al. 2019), phi1 (the torque amplitude) x scale.
JointFriction panda_friction(double scale) {
  const auto& f = kinematics::kPandaFriction;
  const Eigen::Index n = kinematics::kPandaJoints;
  JointFriction out;
  out.phi1 = scale * Eigen::Map<const Eigen::VectorXd>(f.phi1.data(), n);
  out.phi2 = Eigen::Map<const Eigen::VectorXd>(f.phi2.data(), n);
  out.phi3 = Eigen::Map<const Eigen::VectorXd>(f.phi3.data(), n);
  return out;
}

MujocoPlantOptions plant_options(const Scenario& s, const World& world) {
  const kinematics::Chain& chain = world.chain;
  const PlantConfig& p = s.plant;
  MujocoPlantOptions o;
  o.model.timestep = s.simulation.dt;
  // The true surface as MuJoCo geometry: the distance sensor's mj_ray; under a
  // contact_force external controller the tool touches it, with the scenario's contact
  // stiffness (the spring model of the kinematic plant).
  o.model.surface = world.true_surface.get();
  if (s.external_controller.kind == ExternalControllerKind::kContactForce) {
    o.model.tool_contact.radius = kToolRadius;
    o.model.tool_contact.stiffness = s.external_controller.stiffness;
  }
  o.model.tool_mass = p.tool_mass;
  o.model.payload_mass = p.payload_mass;
  o.stiffness = p.stiffness;
  o.damping = p.damping;
  const Eigen::Index n = chain.num_joints();
  o.torque_limits.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    o.torque_limits[j] = p.torque_limits.empty()
                             ? chain.joints()[static_cast<std::size_t>(j)].effort
                             : p.torque_limits[static_cast<std::size_t>(j)];
  }
  o.torque_rate_limit = p.torque_rate_limit;
  // The identified friction belongs to the embedded Panda; other arms have none.
  if (s.robot.urdf == "embedded:panda" && n == kinematics::kPandaJoints) {
    if (p.friction_scale > 0.0) o.friction = panda_friction(p.friction_scale);
    // A model scale of its own: the joint controller compensates another friction.
    if (p.friction_model_scale) {
      o.friction_model = panda_friction(*p.friction_model_scale);
    }
  }
  // A model scale of 0 is no model (an empty one would read as "the plant's").
  o.friction_compensation =
      p.friction_compensation && !(p.friction_model_scale && *p.friction_model_scale == 0.0);
  o.latency = p.latency_periods * s.ocp.dt;
  o.noise_q = p.noise_q;
  o.noise_qd = p.noise_qd;
  o.seed = p.seed;
  o.saturate = s.robot.saturate_velocity;
  o.jerk_limits = make_robot_options(s).jerk_limits;
  return o;
}

}  // namespace

PlantFactory mujoco_plant_factory() {
  return [](const Scenario& s, const World& world) -> std::unique_ptr<Plant> {
    try {
      return std::make_unique<MujocoPlant>(world.chain, world.q0, plant_options(s, world));
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(std::string("plant: ") + e.what());
    }
  };
}

}  // namespace ppfc::sim
