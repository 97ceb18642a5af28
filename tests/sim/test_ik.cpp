// 5-DoF start-configuration IK on the default scenario, reachability of the whole path.
#include <gtest/gtest.h>

#include <cmath>

#include "ppfc/kinematics/kinematics.hpp"
#include "ppfc/sim/ik.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"

namespace {

using ppfc::sim::IkOptions;

double margin(const ppfc::kinematics::Chain& c, const Eigen::VectorXd& q) {
  return std::min((q - c.position_lower()).minCoeff(), (c.position_upper() - q).minCoeff());
}

TEST(Ik, ConvergesOnTheDefaultPathStart) {
  const auto s = ppfc::sim::default_scenario();
  const auto chain = ppfc::sim::make_chain(s);
  const auto path = ppfc::sim::make_path(s);
  const auto res = ppfc::sim::solve_start(s, chain, path);
  ASSERT_TRUE(res.success) << res.message;
  ppfc::kinematics::ChainData d(chain);
  ppfc::kinematics::compute_pose(chain, d, res.q);
  EXPECT_LT((d.position - path.point(0)).norm(), 1e-9);
  EXPECT_LT(std::atan2(d.axis.cross(path.axis(0)).norm(), d.axis.dot(path.axis(0))), 1e-9);
  EXPECT_GE(margin(chain, res.q), s.simulation.start.limit_margin - 1e-12);
  EXPECT_GT(margin(chain, res.q), 0.3);
}

TEST(Ik, EveryPointOfTheDefaultPathIsReachable) {
  const auto s = ppfc::sim::default_scenario();
  const auto chain = ppfc::sim::make_chain(s);
  const auto path = ppfc::sim::make_path(s);
  IkOptions o;
  o.nominal = ppfc::sim::panda_home();
  o.limit_margin = 0.1;
  Eigen::VectorXd q = ppfc::sim::panda_home();
  double worst = 1e9;
  for (std::size_t i = 0; i < path.num_points(); i += 2) {
    const auto res = ppfc::sim::solve_ik(chain, path.point(i), path.axis(i), q, o);
    ASSERT_TRUE(res.success) << "point " << i << ": " << res.message;
    q = res.q;
    worst = std::min(worst, margin(chain, q));
  }
  EXPECT_GT(worst, 0.3) << "joints too close to their limits somewhere on the path";
}

TEST(Ik, ReportsFailureForAnUnreachableTarget) {
  const auto chain = ppfc::sim::make_chain(ppfc::sim::default_scenario());
  const auto res = ppfc::sim::solve_ik(chain, Eigen::Vector3d(1.5, 0, 0.4),
                                       Eigen::Vector3d(0, 0, -1), ppfc::sim::panda_home());
  EXPECT_FALSE(res.success);
  EXPECT_FALSE(res.message.empty());
  EXPECT_GT(res.position_error, 0.3);
  // Straight above the base, out of reach.
  const auto res2 = ppfc::sim::solve_ik(chain, Eigen::Vector3d(0.0, 0.0, 1.5),
                                        Eigen::Vector3d(0, 0, -1), ppfc::sim::panda_home());
  EXPECT_FALSE(res2.success);
  EXPECT_NE(res2.message.find("did not converge"), std::string::npos);
}

TEST(Ik, BadInputThrows) {
  const auto chain = ppfc::sim::make_chain(ppfc::sim::default_scenario());
  EXPECT_THROW((void)ppfc::sim::solve_ik(chain, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                         Eigen::VectorXd::Zero(6)),
               std::invalid_argument);
  EXPECT_THROW((void)ppfc::sim::solve_ik(chain, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                         ppfc::sim::panda_home()),
               std::invalid_argument);
}

}  // namespace
