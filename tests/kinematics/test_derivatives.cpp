// Every analytic derivative against central finite differences and against Eigen
// AutoDiff of an independent templated forward kinematics.
#include <gtest/gtest.h>

#include <functional>

#include "kinematics_test_util.hpp"
#include "ppfc/kinematics/kinematics.hpp"

// After Eigen/Core (the AutoDiff module does not include it itself).
#include <unsupported/Eigen/AutoDiff>

namespace ppfc::kinematics {
namespace {

// Relative error of an analytic matrix against a reference, scaled by the reference.
double relative_error(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& reference) {
  return (analytic - reference).norm() / std::max(1.0, reference.norm());
}

// Central finite differences of f: R^n -> R^m at q.
Eigen::MatrixXd central_fd(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                           const Eigen::VectorXd& q, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(q);
  Eigen::MatrixXd d(f0.size(), q.size());
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    d.col(j) = (f(qp) - f(qm)) / (2 * h);
  }
  return d;
}

Eigen::Vector3d unskew(const Eigen::Matrix3d& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

struct ChainCase {
  const char* name;
  Chain (*make)();
};

class kinematicsDerivatives : public ::testing::TestWithParam<ChainCase> {};

TEST_P(kinematicsDerivatives, AgainstCentralFiniteDifferences) {
  const Chain chain = GetParam().make();
  const int n = chain.num_joints();
  ChainData data(chain);
  ChainData probe(chain);
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 25; ++trial) {
    const Eigen::VectorXd q = test::random_q(chain, rng);
    const Eigen::VectorXd qd = test::random_vector(n, 2.0, rng);
    compute_second_order(chain, data, q, qd);
    ASSERT_EQ(data.level, Level::kSecondOrder);

    auto position = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      compute_pose(chain, probe, x);
      return probe.position;
    };
    auto axis = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      compute_pose(chain, probe, x);
      return probe.axis;
    };
    auto rotation = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      compute_pose(chain, probe, x);
      return Eigen::Map<const Eigen::VectorXd>(probe.rotation.data(), 9);
    };
    auto jp_qd = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      compute_jacobian(chain, probe, x);
      return probe.jacobian.topRows<3>() * qd;
    };
    auto jw_qd = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      compute_jacobian(chain, probe, x);
      return probe.jacobian.bottomRows<3>() * qd;
    };

    EXPECT_LE(relative_error(data.jacobian.topRows<3>(), central_fd(position, q)), 1e-6)
        << "J_p, trial " << trial;
    // J_w from dR/dq_j R^T = [J_w,j]x.
    const Eigen::MatrixXd drot = central_fd(rotation, q);
    Eigen::Matrix3Xd jw_fd(3, n);
    for (int j = 0; j < n; ++j) {
      const Eigen::Matrix3d dr = Eigen::Map<const Eigen::Matrix3d>(drot.col(j).data());
      jw_fd.col(j) = unskew(dr * data.rotation.transpose());
    }
    EXPECT_LE(relative_error(data.jacobian.bottomRows<3>(), jw_fd), 1e-6) << "J_w, trial " << trial;
    EXPECT_LE(relative_error(data.dn_dq, central_fd(axis, q)), 1e-6) << "dn/dq, trial " << trial;
    EXPECT_LE(relative_error(data.djp_qd_dq, central_fd(jp_qd, q)), 1e-6)
        << "d(J_p qd)/dq, trial " << trial;
    EXPECT_LE(relative_error(data.djw_qd_dq, central_fd(jw_qd, q)), 1e-6)
        << "d(J_w qd)/dq, trial " << trial;
    EXPECT_LE((data.linear_velocity - data.jacobian.topRows<3>() * qd).norm(), 1e-14);
    EXPECT_LE((data.angular_velocity - data.jacobian.bottomRows<3>() * qd).norm(), 1e-14);
    // The tool axis is a unit vector and dn/dq is orthogonal to it.
    EXPECT_NEAR(data.axis.norm(), 1.0, 1e-14);
    EXPECT_LE((data.axis.transpose() * data.dn_dq).norm(), 1e-13);
  }
}

// Second derivative check of d(J_p qd)/dq along qd itself: d/dt (J_p q') at q + t q'
// equals the tool acceleration for zero joint acceleration.
TEST_P(kinematicsDerivatives, SecondOrderIsToolAccelerationAtZeroJointAcceleration) {
  const Chain chain = GetParam().make();
  ChainData data(chain);
  std::mt19937 rng(99);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = test::random_q(chain, rng);
    const Eigen::VectorXd qd = test::random_vector(chain.num_joints(), 1.0, rng);
    compute_second_order(chain, data, q, qd);
    const Eigen::Vector3d accel = data.djp_qd_dq * qd;
    const double h = 1e-4;
    const Eigen::Vector3d p0 = tool_pose(chain, q).translation();
    const Eigen::Vector3d pp = tool_pose(chain, q + h * qd).translation();
    const Eigen::Vector3d pm = tool_pose(chain, q - h * qd).translation();
    const Eigen::Vector3d accel_fd = (pp - 2 * p0 + pm) / (h * h);
    EXPECT_LE((accel - accel_fd).norm() / std::max(1.0, accel_fd.norm()), 1e-5);
  }
}

// Forward-mode AutoDiff of an independent templated FK: J_p, J_w, dn/dq exactly, and
// d(J_p qd)/dq, d(J_w qd)/dq by differentiating the geometric Jacobian formula.
TEST_P(kinematicsDerivatives, AgainstAutoDiff) {
  using Ad = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const Chain chain = GetParam().make();
  const int n = chain.num_joints();
  ChainData data(chain);
  std::mt19937 rng(4321);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = test::random_q(chain, rng);
    const Eigen::VectorXd qd = test::random_vector(n, 2.0, rng);
    compute_second_order(chain, data, q, qd);

    Eigen::Matrix<Ad, Eigen::Dynamic, 1> qa(n);
    for (int j = 0; j < n; ++j) qa[j] = Ad(q[j], n, j);
    const auto fk = test::generic_fk<Ad>(chain, qa);

    Eigen::Matrix3Xd jp(3, n), dn(3, n), jw(3, n), djp(3, n), djw(3, n);
    Eigen::Matrix3d rot;
    for (int r = 0; r < 3; ++r) {
      jp.row(r) = fk.position[r].derivatives().transpose();
      dn.row(r) = fk.rotation(r, 2).derivatives().transpose();
      for (int c = 0; c < 3; ++c) rot(r, c) = fk.rotation(r, c).value();
    }
    for (int j = 0; j < n; ++j) {
      Eigen::Matrix3d dr;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) dr(r, c) = fk.rotation(r, c).derivatives()[j];
      jw.col(j) = unskew(dr * rot.transpose());
    }
    // Geometric Jacobian in AD scalars, then J q'.
    test::Vec3<Ad> v = test::Vec3<Ad>::Zero();
    test::Vec3<Ad> w = test::Vec3<Ad>::Zero();
    for (int j = 0; j < n; ++j) {
      const auto& z = fk.axes[static_cast<std::size_t>(j)];
      if (fk.prismatic[j]) {
        v += Ad(qd[j]) * z;
      } else {
        v += Ad(qd[j]) * z.cross(fk.position - fk.origins[static_cast<std::size_t>(j)]);
        w += Ad(qd[j]) * z;
      }
    }
    for (int r = 0; r < 3; ++r) {
      djp.row(r) = v[r].derivatives().transpose();
      djw.row(r) = w[r].derivatives().transpose();
    }
    EXPECT_LE(relative_error(data.jacobian.topRows<3>(), jp), 1e-12) << "J_p";
    EXPECT_LE(relative_error(data.jacobian.bottomRows<3>(), jw), 1e-12) << "J_w";
    EXPECT_LE(relative_error(data.dn_dq, dn), 1e-12) << "dn/dq";
    EXPECT_LE(relative_error(data.djp_qd_dq, djp), 1e-12) << "d(J_p qd)/dq";
    EXPECT_LE(relative_error(data.djw_qd_dq, djw), 1e-12) << "d(J_w qd)/dq";
  }
}

INSTANTIATE_TEST_SUITE_P(Chains, kinematicsDerivatives,
                         ::testing::Values(ChainCase{"PandaWithTool", &test::panda_with_tool},
                                           ChainCase{"Panda", &panda_chain},
                                           ChainCase{"KitchenSink", &test::kitchen_sink_chain}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// The levels are cumulative and consistent: pose-only equals the pose of a full call.
TEST(kinematicsLevels, PoseOnlyMatchesFullEvaluation) {
  const Chain chain = test::panda_with_tool();
  ChainData a(chain), b(chain);
  std::mt19937 rng(5);
  const Eigen::VectorXd q = test::random_q(chain, rng);
  compute_pose(chain, a, q);
  EXPECT_EQ(a.level, Level::kPose);
  compute_second_order(chain, b, q, Eigen::VectorXd::Ones(7));
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.rotation, b.rotation);
  compute_jacobian(chain, a, q);
  EXPECT_EQ(a.level, Level::kJacobian);
  EXPECT_EQ(a.jacobian, b.jacobian);
}

}  // namespace
}  // namespace ppfc::kinematics
