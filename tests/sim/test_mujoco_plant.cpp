// The MuJoCo plant (issue 18, docs/simulation.md "Plants"): its model agrees with
// ppfc's kinematics, its joint controller holds the arm, the latency shows, the
// torque limits bind and are counted, bad robots are refused naming the link.
#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/kinematics/panda.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/mujoco_model.hpp"
#include "ppfc/sim/mujoco_plant.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "shared_dir.hpp"

namespace {

using ppfc::kinematics::Chain;
using ppfc::sim::MujocoPlant;
using ppfc::sim::MujocoPlantOptions;

Chain panda_with_tool() {
  Chain chain = ppfc::kinematics::panda_chain();
  chain.set_tool(0.01, -0.02, 0.1, 0.1, -0.2, 0.3);  // not the identity: exercises the tool
  return chain;
}

MujocoPlantOptions panda_options(const Chain& chain) {
  MujocoPlantOptions o;
  o.torque_limits.resize(chain.num_joints());
  for (int j = 0; j < chain.num_joints(); ++j) o.torque_limits[j] = chain.joints()[j].effort;
  const auto& f = ppfc::kinematics::kPandaFriction;
  o.friction.phi1 = Eigen::Map<const Eigen::VectorXd>(f.phi1.data(), 7);
  o.friction.phi2 = Eigen::Map<const Eigen::VectorXd>(f.phi2.data(), 7);
  o.friction.phi3 = Eigen::Map<const Eigen::VectorXd>(f.phi3.data(), 7);
  o.model.tool_mass = 0.3;
  return o;
}

TEST(MujocoModel, ForwardKinematicsEqualPpfcsAtRandomConfigurations) {
  const Chain chain = panda_with_tool();
  ppfc::sim::MujocoModel mj(chain, {});
  ppfc::kinematics::ChainData data(chain);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) {
      q[j] = std::uniform_real_distribution<double>(chain.position_lower()[j],
                                                    chain.position_upper()[j])(rng);
      mj.data()->qpos[j] = q[j];
    }
    mj_kinematics(mj.model(), mj.data());
    ppfc::kinematics::compute_pose(chain, data, q);
    const double* p = mj.data()->site_xpos + 3 * mj.tcp_site();
    const double* r = mj.data()->site_xmat + 9 * mj.tcp_site();
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(p[a], data.position[a], 1e-9) << "trial " << trial;
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(r[3 * a + b], data.rotation(a, b), 1e-9);
    }
  }
}

TEST(MujocoModel, CarriesTheIdentifiedMassesAndTheTool) {
  const Chain chain = panda_with_tool();
  ppfc::sim::MujocoModelOptions o;
  o.tool_mass = 0.3;
  o.payload_mass = 0.5;
  ppfc::sim::MujocoModel mj(chain, o);
  double total = 0.0;
  for (int b = 0; b < mj.model()->nbody; ++b) total += mj.model()->body_mass[b];
  // Gaz et al. 2019: links 1-7 sum to 17.06 kg; plus the tool and the payload.
  EXPECT_NEAR(
      total, 4.970684 + 0.646926 + 3.228604 + 3.587895 + 1.225946 + 1.666555 + 0.735522 + 0.3 + 0.5,
      1e-9);
}

TEST(MujocoPlant, GravityCompensationHoldsTheArmStillForTenSeconds) {
  const Chain chain = panda_with_tool();
  const Eigen::VectorXd q0 = ppfc::sim::panda_home();
  MujocoPlant plant(chain, q0, panda_options(chain));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  for (int k = 0; k < 1000; ++k) plant.step(zero, 0.01);
  EXPECT_NEAR(plant.time(), 10.0, 1e-9);
  EXPECT_LT((plant.q() - q0).cwiseAbs().maxCoeff(), 1e-4);
  // Not trivially: gravity loads the arm (the folded home posture: mostly the elbow).
  EXPECT_GT(plant.torque().cwiseAbs().maxCoeff(), 10.0) << plant.torque().transpose();
  EXPECT_EQ(plant.figures().torque_limit_violations, 0);
}

TEST(MujocoPlant, WithoutTheToolInItsModelTheControllerLetsTheArmSag) {
  // The plant carries a payload the controller does not know: only the impedance
  // holds it, with a steady error (the payload mismatch study's mechanism).
  const Chain chain = panda_with_tool();
  MujocoPlantOptions o = panda_options(chain);
  o.model.payload_mass = 2.0;
  MujocoPlant plant(chain, ppfc::sim::panda_home(), o);
  for (int k = 0; k < 200; ++k) plant.step(Eigen::VectorXd::Zero(7), 0.01);
  EXPECT_GT((plant.q() - ppfc::sim::panda_home()).cwiseAbs().maxCoeff(), 1e-3);
}

// The first time joint 1 moves at more than half the commanded speed.
double response_time(double latency) {
  const Chain chain = panda_with_tool();
  MujocoPlantOptions o = panda_options(chain);
  o.latency = latency;
  MujocoPlant plant(chain, ppfc::sim::panda_home(), o);
  Eigen::VectorXd cmd = Eigen::VectorXd::Zero(7);
  cmd[0] = 0.2;
  for (int k = 0; k < 200; ++k) {
    plant.step(cmd, 0.001);
    if (plant.qd()[0] > 0.1) return plant.time();
  }
  return INFINITY;
}

TEST(MujocoPlant, AnInjectedLatencyDelaysTheResponseByThatMuch) {
  const double t0 = response_time(0.0);
  const double t2 = response_time(0.02);
  EXPECT_LT(t0, 0.05);  // the torque-rate limit shapes the start
  EXPECT_NEAR(t2 - t0, 0.02, 1.5e-3);
}

TEST(MujocoPlant, TorqueLimitsBindAndAreCounted) {
  const Chain chain = panda_with_tool();
  MujocoPlantOptions o = panda_options(chain);
  o.torque_limits.setConstant(5.0);  // below the shoulder's gravity load
  MujocoPlant plant(chain, ppfc::sim::panda_home(), o);
  for (int k = 0; k < 20; ++k) plant.step(Eigen::VectorXd::Zero(7), 0.01);
  EXPECT_GT(plant.figures().torque_limit_violations, 0);
  EXPECT_GT(plant.figures().max_torque_ratio, 1.0);
  EXPECT_LE(plant.torque().cwiseAbs().maxCoeff(), 5.0);
}

TEST(MujocoPlant, MeasurementNoiseIsOnTheMeasuredStateOnly) {
  const Chain chain = panda_with_tool();
  MujocoPlantOptions o = panda_options(chain);
  o.noise_q = 1e-4;
  MujocoPlant plant(chain, ppfc::sim::panda_home(), o);
  plant.step(Eigen::VectorXd::Zero(7), 0.01);
  const double noise = (plant.measured_q() - plant.q()).cwiseAbs().maxCoeff();
  EXPECT_GT(noise, 1e-6);
  EXPECT_LT(noise, 1e-3);
}

TEST(MujocoModel, ARobotWithoutInertialDataIsRefusedNamingTheLink) {
  const Chain ur5e = Chain::from_urdf_file(ppfc::testing::source_dir() / "robots" / "ur5e.urdf",
                                           "base_link", "tool0");
  try {
    (void)ppfc::sim::mjcf_from_chain(ur5e, {});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("link 'link_1'"), std::string::npos) << e.what();
  }
}

TEST(PlantScenario, MujocoOnARobotWithoutInertialsIsRefusedNamingTheLink) {
  const std::string text = R"({"robot": {"urdf": ")" +
                           (ppfc::testing::source_dir() / "robots" / "ur5e.urdf").string() +
                           R"(", "base_link": "base_link", "tip_link": "tool0"},
      "plant": {"kind": "mujoco"}})";
  try {
    (void)ppfc::sim::parse_scenario(text, "t.json");
    FAIL() << "no error";
  } catch (const ppfc::sim::ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("plant.kind"), std::string::npos) << m;
    EXPECT_NE(m.find("link 'link_1'"), std::string::npos) << m;
  }
}

TEST(PlantScenario, AnUnknownKindListsTheKnownOnes) {
  try {
    (void)ppfc::sim::parse_scenario(R"({"plant": {"kind": "bullet"}})", "t.json");
    FAIL() << "no error";
  } catch (const ppfc::sim::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("known: kinematic, mujoco"), std::string::npos)
        << e.what();
  }
}

TEST(PlantScenario, TheSectionRoundTrips) {
  ppfc::sim::Scenario s = ppfc::sim::default_scenario();
  s.plant.kind = ppfc::sim::PlantKind::kMujoco;
  s.plant.payload_mass = 0.5;
  s.plant.latency_periods = 2.0;
  s.plant.torque_limits = {80, 80, 80, 80, 10, 10, 10};
  const ppfc::sim::Scenario r = ppfc::sim::parse_scenario(ppfc::sim::to_json(s), "t.json");
  EXPECT_EQ(r.plant.kind, ppfc::sim::PlantKind::kMujoco);
  EXPECT_EQ(r.plant.payload_mass, 0.5);
  EXPECT_EQ(r.plant.latency_periods, 2.0);
  EXPECT_EQ(r.plant.torque_limits, s.plant.torque_limits);
  // The kinematic plant's scenario is written as before (no plant section).
  EXPECT_EQ(ppfc::sim::to_json(ppfc::sim::default_scenario()).find("\"plant\""), std::string::npos);
}

TEST(MujocoClosedLoop, TheDefaultScenarioTracksOnTheMujocoPlantAndLogsTheDelay) {
  ppfc::sim::Scenario sc = ppfc::sim::default_scenario();
  sc.plant.kind = ppfc::sim::PlantKind::kMujoco;
  sc.plant.latency_periods = 2.0;
  sc.simulation.duration = 8.0;
  ppfc::sim::RunOptions ro;
  ro.plants[ppfc::sim::PlantKind::kMujoco] = ppfc::sim::mujoco_plant_factory();
  ro.record_timing = false;
  ppfc::sim::ClosedLoop loop(sc, ro);
  const ppfc::sim::RunSummary s = loop.run();
  EXPECT_EQ(s.plant, "mujoco");
  EXPECT_NEAR(s.mean_command_delay_ms, 20.0, 0.5);
  EXPECT_NEAR(loop.records().back().command_delay, 0.02, 1e-9);
  // The controller reads the state predicted over the latency: without that, the 20 ms
  // lag gave 0.29 mm here.
  EXPECT_LE(s.lateral_error_mm.rms, 0.01);
  EXPECT_LE(s.axis_error_deg.rms, 0.2);
  EXPECT_EQ(s.joint_limit_violations, 0);
  EXPECT_EQ(s.plant_figures.torque_limit_violations, 0);
}

TEST(MujocoClosedLoop, WithoutTheFactoryTheKindIsRefused) {
  ppfc::sim::Scenario sc = ppfc::sim::default_scenario();
  sc.plant.kind = ppfc::sim::PlantKind::kMujoco;
  EXPECT_THROW(ppfc::sim::ClosedLoop(sc, {}), ppfc::sim::ScenarioError);
}

}  // namespace
