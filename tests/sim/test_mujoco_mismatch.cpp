// The MuJoCo plant's mismatch options (docs/simulation.md "Mismatch studies"): a
// friction model in the joint controller other than the plant's friction leaves a
// tracking error that the matching model does not; the scenario key round-trips and is
// checked.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/kinematics/panda.hpp"
#include "ppfc/sim/mujoco_plant.hpp"
#include "ppfc/sim/scenario.hpp"

namespace {

using ppfc::sim::JointFriction;
using ppfc::sim::MujocoPlant;
using ppfc::sim::MujocoPlantOptions;

JointFriction panda_friction(double scale) {
  const auto& f = ppfc::kinematics::kPandaFriction;
  JointFriction out;
  out.phi1 = scale * Eigen::Map<const Eigen::VectorXd>(f.phi1.data(), 7);
  out.phi2 = Eigen::Map<const Eigen::VectorXd>(f.phi2.data(), 7);
  out.phi3 = Eigen::Map<const Eigen::VectorXd>(f.phi3.data(), 7);
  return out;
}

// q - q_commanded of joint 1 after 0.5 s at 0.2 rad/s (no latency: the commanded
// position is q0 + 0.2 t), with the plant's friction x3 and the controller's `model`.
double friction_tracking_error(const JointFriction& model) {
  const ppfc::kinematics::Chain chain = ppfc::kinematics::panda_chain();
  MujocoPlantOptions o;
  o.torque_limits = Eigen::VectorXd::Constant(7, 87.0);
  o.latency = 0.0;
  o.friction = panda_friction(3.0);
  o.friction_model = model;
  const Eigen::VectorXd q0 = ppfc::sim::panda_home();
  MujocoPlant plant(chain, q0, o);
  Eigen::VectorXd cmd = Eigen::VectorXd::Zero(7);
  cmd[0] = 0.2;
  for (int k = 0; k < 50; ++k) plant.step(cmd, 0.01);
  return plant.q()[0] - (q0[0] + 0.2 * plant.time());
}

TEST(MujocoMismatch, AFrictionModelOtherThanThePlantsLeavesATrackingError) {
  const double matched = friction_tracking_error({});  // empty: the plant's own
  const double same = friction_tracking_error(panda_friction(3.0));
  const double nominal = friction_tracking_error(panda_friction(1.0));
  EXPECT_NEAR(same, matched, 1e-12);
  // Two thirds of the friction torque uncompensated: only the impedance holds the
  // reference, the joint lags it further (tau_f / (M K): 1e-4 rad order).
  // (Measured: 2.0e-4 matched (one 1 ms step ahead of q0 + 0.2 t), -1.7e-4 nominal.)
  EXPECT_LT(nominal - matched, -1e-4) << nominal << " vs " << matched;
}

TEST(MujocoMismatch, AFrictionModelOfAnotherSizeIsRefused) {
  const ppfc::kinematics::Chain chain = ppfc::kinematics::panda_chain();
  MujocoPlantOptions o;
  o.torque_limits = Eigen::VectorXd::Constant(7, 87.0);
  o.friction_model.phi1 = o.friction_model.phi2 = o.friction_model.phi3 = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(MujocoPlant(chain, ppfc::sim::panda_home(), o), std::invalid_argument);
}

TEST(MujocoMismatch, TheFrictionModelScaleRoundTripsAndIsChecked) {
  ppfc::sim::Scenario s = ppfc::sim::default_scenario();
  s.plant.kind = ppfc::sim::PlantKind::kMujoco;
  const std::string without = ppfc::sim::to_json(s);
  EXPECT_EQ(without.find("friction_model_scale"), std::string::npos);
  EXPECT_FALSE(ppfc::sim::parse_scenario(without, "t.json").plant.friction_model_scale);
  s.plant.friction_scale = 2.0;
  s.plant.friction_model_scale = 1.0;
  const ppfc::sim::Scenario r = ppfc::sim::parse_scenario(ppfc::sim::to_json(s), "t.json");
  ASSERT_TRUE(r.plant.friction_model_scale);
  EXPECT_EQ(*r.plant.friction_model_scale, 1.0);
  EXPECT_EQ(r.plant.friction_scale, 2.0);
  try {
    (void)ppfc::sim::parse_scenario(R"({"plant": {"kind": "mujoco", "friction_model_scale": -1}})",
                                    "t.json");
    FAIL() << "no error";
  } catch (const ppfc::sim::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.friction_model_scale"), std::string::npos)
        << e.what();
  }
}

}  // namespace
