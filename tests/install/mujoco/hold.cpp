// Linked against the installed ppfc::sim_mujoco only: the MuJoCo plant holds the Panda
// at its home posture for 2 s against gravity (a torque that is not zero).
#include <cstdio>

#include "ppfc/kinematics/panda.hpp"
#include "ppfc/sim/mujoco_plant.hpp"
#include "ppfc/sim/scenario.hpp"

int main() {
  const ppfc::kinematics::Chain chain = ppfc::kinematics::panda_chain();
  const Eigen::VectorXd q0 = ppfc::sim::panda_home();
  ppfc::sim::MujocoPlantOptions o;
  o.torque_limits = Eigen::VectorXd::Constant(chain.num_joints(), 87.0);
  ppfc::sim::MujocoPlant plant(chain, q0, o);
  for (int k = 0; k < 200; ++k) plant.step(Eigen::VectorXd::Zero(chain.num_joints()), 0.01);
  const double drift = (plant.q() - q0).cwiseAbs().maxCoeff();
  const double torque = plant.torque().cwiseAbs().maxCoeff();
  std::printf("MuJoCo plant: drift %.2e rad after %.1f s, max |tau| %.1f N m\n", drift,
              plant.time(), torque);
  return drift < 1e-4 && torque > 10.0 ? 0 : 1;
}
