// ppfc's unbiased forms (docs/ocp.md): axis_cross, joint_velocity_deviation and the
// blended desired axis. Derivatives against finite differences at states near segment
// corners (inside the blend windows), continuity of n_d across a switch, and the
// progress joint velocity against the twist it is meant to realise.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>

#include <random>
#include <sstream>

#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using Eigen::Vector3d;
using Eigen::VectorXd;

problems::OcpOptions unbiased(problems::Formulation f) {
  problems::OcpOptions o;
  o.formulation = f;
  o.axis_term = problems::AxisTerm::kCross;
  o.velocity_term = problems::VelocityTerm::kDeviation;
  o.axis_interpolation = problems::AxisInterpolation::kBlended;
  return o;
}

// A state with the tool near the end of a random segment (in or near the corner's blend
// window), 1 mm below the path as in the closed loop, moving along it; a random mu.
problems::OcpState corner_state(const problems::PpfcOcp& ocp, std::mt19937& rng, VectorXd& mu) {
  std::uniform_int_distribution<std::size_t> pick(1, ocp.path().num_segments() - 2);
  std::uniform_real_distribution<double> along(0.8, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::size_t k = pick(rng);
  const auto& seg = ocp.path().segment(k);
  const Vector3d p = seg.p + along(rng) * seg.length * seg.e - 1e-3 * seg.n_mid +
                     1e-4 * Vector3d(g(rng), g(rng), g(rng));
  problems::OcpState s;
  s.q = ppfc::testing::solve_ik(ocp.chain(), p, seg.n);
  for (int a = 0; a < 7; ++a) s.q[a] += 0.005 * g(rng);
  kinematics::ChainData d(ocp.chain());
  kinematics::compute_jacobian(ocp.chain(), d, s.q);
  const Eigen::MatrixXd Jp = d.jacobian.topRows<3>();
  s.qd = Jp.transpose() * (Jp * Jp.transpose()).ldlt().solve(0.005 * seg.e);
  for (int a = 0; a < 7; ++a) s.qd[a] += 0.005 * g(rng);
  s.u0 = 0.2 * VectorXd::NullaryExpr(7, [&] { return g(rng); });
  s.k0 = k;
  mu = 0.1 * VectorXd::NullaryExpr(ocp.num_inputs(), [&] { return g(rng); });
  return s;
}

class UnbiasedForms : public ::testing::TestWithParam<problems::Formulation> {};

TEST_P(UnbiasedForms, EveryTermGradientMatchesFiniteDifferencesNearCorners) {
  problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(),
                        unbiased(GetParam()));
  const auto names = ocp.term_names();
  ASSERT_EQ(names[1], "axis_cross");
  ASSERT_EQ(names[5], "joint_velocity_deviation");
  std::mt19937 rng(5);
  auto& problem = ocp.problem();
  for (int trial = 0; trial < 12; ++trial) {
    VectorXd mu;
    const auto state = corner_state(ocp, rng, mu);
    const VectorXd x = ppfc::testing::frozen_variables(ocp, state, mu);
    for (std::size_t t = 0; t <= names.size(); ++t) {
      for (std::size_t u = 0; u < names.size(); ++u) {
        problem.costs()[u]->set_active(t == names.size() || u == t);
      }
      nlp::DerivativeCheckOptions opt;
      opt.step = GetParam() == problems::Formulation::kSparse ? 1e-6 : 1e-4;
      opt.check_hessian = false;
      opt.check_jacobian = t == names.size();
      const auto report = nlp::check_derivatives(problem, x, opt);
      EXPECT_TRUE(report.passed())
          << "trial " << trial << " term " << (t < names.size() ? names[t] : "all") << " worst "
          << report.max_rel_error() << "\n"
          << [&] {
               std::ostringstream os;
               report.print(os);
               return os.str();
             }();
    }
    for (auto& c : problem.costs()) c->set_active(true);
  }
}

INSTANTIATE_TEST_SUITE_P(Both, UnbiasedForms,
                         ::testing::Values(problems::Formulation::kCondensed,
                                           problems::Formulation::kSparse),
                         [](const ::testing::TestParamInfo<problems::Formulation>& p) {
                           return std::string(problems::to_string(p.param));
                         });

TEST(BlendedAxis, IsContinuousAcrossEverySwitchWhereEquationSevenJumps) {
  auto path = ppfc::testing::cylinder_raster();
  path.set_segment_switching(problems::SegmentSwitching::kBisector);
  using problems::AxisInterpolation;
  double worst_letter_jump = 0.0;
  for (std::size_t k = 0; k + 1 < path.num_segments(); ++k) {
    const auto& seg = path.segment(k);
    // On the switching plane of corner k+1, 1 mm below the path (the closed loop's
    // calibration offset puts the tool there): both segments see the same point.
    const Vector3d off = -1e-3 * seg.n_next;
    Vector3d p = path.point(k + 1) + off;
    p -= seg.switch_normal.dot(p - path.point(k + 1)) * seg.switch_normal;
    const auto a = path.local_geometry(k, p, AxisInterpolation::kBlended);
    const auto b = path.local_geometry(k + 1, p, AxisInterpolation::kBlended);
    EXPECT_LT((a.n_d - b.n_d).norm(), 1e-12) << "corner " << k + 1;
    EXPECT_LT((a.dn_d_dp - b.dn_d_dp).norm(), 1e-9) << "corner " << k + 1;
    EXPECT_NEAR(a.n_d.norm(), 1.0, 1e-14);
    const auto la = path.local_geometry(k, p, AxisInterpolation::kExtrapolated);
    const auto lb = path.local_geometry(k + 1, p, AxisInterpolation::kExtrapolated);
    worst_letter_jump = std::max(worst_letter_jump, (la.n_d - lb.n_d).norm());
  }
  // The hard case is there: eq. 7 itself jumps at these switches.
  EXPECT_GT(worst_letter_jump, 1e-4);
}

TEST(BlendedAxis, JacobianMatchesFiniteDifferencesInAndOutOfTheWindows) {
  const auto path = ppfc::testing::cylinder_raster();
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> along(-0.1, 1.1);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t k = static_cast<std::size_t>(trial) % path.num_segments();
    const auto& seg = path.segment(k);
    const Vector3d p =
        seg.p + along(rng) * seg.length * seg.e + 5e-4 * Vector3d(g(rng), g(rng), g(rng));
    const auto geo = path.local_geometry(k, p, problems::AxisInterpolation::kBlended);
    Eigen::Matrix3d fd;
    const double h = 1e-7;
    for (int j = 0; j < 3; ++j) {
      const Vector3d dp = h * Vector3d::Unit(j);
      fd.col(j) = (path.local_geometry(k, p + dp, problems::AxisInterpolation::kBlended).n_d -
                   path.local_geometry(k, p - dp, problems::AxisInterpolation::kBlended).n_d) /
                  (2 * h);
    }
    // 1e-5: the blend is C1, so a stencil across a window edge sees O(h) errors; a
    // missing term (the step's slope) would be off by |n_b - n_a| / delta ~ 1.
    EXPECT_LT((fd - geo.dn_d_dp).norm(), 1e-5 * std::max(1.0, geo.dn_d_dp.norm()))
        << "trial " << trial << " k " << k;
  }
}

TEST(ProgressJointVelocity, RealisesVdAlongThePathAndTurnsTheAxisWithNd) {
  const auto chain = ppfc::testing::printing_panda();
  const auto path = ppfc::testing::cylinder_raster();
  kinematics::ChainData check(chain);
  problems::ProgressJointVelocity progress(chain, chain.position_lower(), chain.position_upper(),
                                           0.08);
  for (std::size_t k : {std::size_t{3}, std::size_t{12}, std::size_t{30}}) {
    const auto& seg = path.segment(k);
    const Vector3d p = seg.p + 0.5 * seg.length * seg.e;
    const Vector3d n_d = path.local_geometry(k, p, problems::AxisInterpolation::kBlended).n_d;
    const VectorXd q = ppfc::testing::solve_ik(chain, p, n_d);
    Eigen::MatrixXd qd_d(7, 2);
    const std::size_t segments[] = {k, k + 1};
    progress.compute(chain, path, problems::AxisInterpolation::kBlended, q, segments, 0.005, qd_d);
    EXPECT_EQ(progress.saturations(), 0);  // far from every limit
    // Column 1: along the next segment from the same state.
    kinematics::compute_jacobian(chain, check, q);
    const Vector3d next = check.jacobian.topRows<3>() * qd_d.col(1);
    EXPECT_LT((next - 0.005 * path.segment(k + 1).e).norm(), 1e-7);
    const VectorXd qd = qd_d.col(0);
    kinematics::compute_second_order(chain, check, q, qd);
    const auto geo = path.local_geometry(k, check.position, problems::AxisInterpolation::kBlended);
    EXPECT_NEAR(geo.e.dot(check.linear_velocity), 0.005, 1e-7);
    EXPECT_LT((check.linear_velocity - 0.005 * geo.e).norm(), 1e-7);
    // The axis turns as n_d does along e at v_d (the cylinder turns it by 1.4 deg/mm).
    const Vector3d nd_rate = 0.005 * geo.dn_d_dp * geo.e;
    const Vector3d n_rate = check.angular_velocity.cross(check.axis);
    EXPECT_GT(nd_rate.norm(), 1e-4);
    EXPECT_LT((n_rate - nd_rate).norm(), 1e-3 * nd_rate.norm() + 1e-7);
  }
}

// `limits` with joint a's entry replaced by value.
VectorXd replaced(const VectorXd& limits, Eigen::Index a, double value) {
  return VectorXd::NullaryExpr(limits.size(),
                               [&](Eigen::Index i) { return i == a ? value : limits[i]; });
}

// The progress task at a state: the tool's velocity and its axis's rotation (5 rows, the
// spin about the axis left free), with the columns of `pinned` joints zeroed, and its
// target at v_d along the path.
struct Task {
  Eigen::MatrixXd T;
  Eigen::VectorXd target;
};
Task progress_task(const kinematics::ChainData& kin, const problems::LocalGeometry& g, double v_d,
                   std::initializer_list<Eigen::Index> pinned) {
  const Vector3d b1 = kin.axis.unitOrthogonal(), b2 = kin.axis.cross(b1);
  Task t{Eigen::MatrixXd(5, kin.jacobian.cols()), VectorXd(5)};
  t.T << kin.jacobian.topRows<3>(), b1.transpose() * kin.jacobian.bottomRows<3>(),
      b2.transpose() * kin.jacobian.bottomRows<3>();
  for (Eigen::Index a : pinned) t.T.col(a).setZero();
  const Vector3d turn = v_d * g.n_d.cross(g.dn_d_dp * g.e);
  t.target << v_d * g.e, b1.dot(turn), b2.dot(turn);
  return t;
}

// A joint at its limit (issue 14's pinned joints): the plain least squares still asks it
// to move, so the deviation term pulled the other joints away from v_d (6.8 % slow in
// campaign run 5 of seed 1). Saturated, it gets 0 towards the limit and the others
// realise the task: the least-norm solution without it (an independent reference, a
// complete orthogonal decomposition without damping).
TEST(ProgressJointVelocity, AJointAtItsLimitIsSaturatedAndTheOthersRealiseTheTwist) {
  const auto chain = ppfc::testing::printing_panda();
  const auto path = ppfc::testing::cylinder_raster();
  kinematics::ChainData check(chain);
  const VectorXd& lo0 = chain.position_lower();
  const VectorXd& up0 = chain.position_upper();
  int regular = 0, singular = 0;
  for (std::size_t k : {std::size_t{3}, std::size_t{12}, std::size_t{30}}) {
    const auto& seg = path.segment(k);
    const VectorXd q = ppfc::testing::solve_ik(chain, seg.p + 0.5 * seg.length * seg.e, seg.n);
    const std::size_t segments[] = {k};
    Eigen::MatrixXd free(7, 1), pinned(7, 1);
    problems::ProgressJointVelocity plain(chain, lo0, up0, 0.08);
    plain.compute(chain, path, problems::AxisInterpolation::kBlended, q, segments, 0.005, free);
    for (Eigen::Index a = 0; a < 7; ++a) {
      // The limit on the side the joint moves to, at the joint: no room at all.
      const bool up = free(a, 0) > 0.0;
      problems::ProgressJointVelocity held(chain, up ? lo0 : replaced(lo0, a, q[a]),
                                           up ? replaced(up0, a, q[a]) : up0, 0.08);
      held.compute(chain, path, problems::AxisInterpolation::kBlended, q, segments, 0.005, pinned);
      EXPECT_EQ(held.saturations(), 1) << "k " << k << " joint " << a;
      EXPECT_EQ(pinned(a, 0), 0.0);
      kinematics::compute_second_order(chain, check, q, pinned.col(0));
      const auto g = path.local_geometry(k, check.position, problems::AxisInterpolation::kBlended);
      const Task t = progress_task(check, g, 0.005, {a});
      // The printing posture has joints 2, 4 and 6 parallel: without one of them the
      // others are singular for the task (the variable damping's case, tested below).
      if (Eigen::JacobiSVD<Eigen::MatrixXd>(t.T).singularValues()[4] < 0.1) {
        ++singular;
        EXPECT_LT(pinned.cwiseAbs().maxCoeff(), 0.2);
      } else {
        ++regular;
        EXPECT_LT((check.linear_velocity - 0.005 * g.e).norm(), 1e-8) << "k " << k << " j " << a;
        const VectorXd ref = t.T.completeOrthogonalDecomposition().solve(t.target);
        EXPECT_LT((pinned.col(0) - ref).norm(), 1e-5 * ref.norm()) << "k " << k << " j " << a;
      }
      // The limit on the other side: the joint moves away from it, nothing saturates.
      problems::ProgressJointVelocity away(chain, up ? replaced(lo0, a, q[a]) : lo0,
                                           up ? up0 : replaced(up0, a, q[a]), 0.08);
      away.compute(chain, path, problems::AxisInterpolation::kBlended, q, segments, 0.005, pinned);
      EXPECT_EQ(away.saturations(), 0);
      EXPECT_EQ(pinned, free);
    }
  }
  EXPECT_GE(regular, 9);  // joints 1, 3, 5, 7 at three states
  EXPECT_GE(singular, 3);
}

// The printing posture has the Panda's joints 2, 4 and 6 parallel: with the elbow (4)
// pinned the free joints are singular for the task, and the plain least squares asks
// them for rad/s to give mm/s (campaign run 3 of seed 1, joint 2 pinned, spun joints 1
// and 3 at 1.5 rad/s and left the path). The variable damping keeps q'_d bounded.
TEST(ProgressJointVelocity, SingularFreeJointsGetABoundedVelocity) {
  const auto chain = ppfc::testing::printing_panda();
  const auto path = ppfc::testing::cylinder_raster();
  kinematics::ChainData check(chain);
  for (std::size_t k : {std::size_t{3}, std::size_t{12}, std::size_t{30}}) {
    const auto& seg = path.segment(k);
    const VectorXd q = ppfc::testing::solve_ik(chain, seg.p + 0.5 * seg.length * seg.e, seg.n);
    problems::ProgressJointVelocity held(chain, replaced(chain.position_lower(), 3, q[3]),
                                         replaced(chain.position_upper(), 3, q[3]), 0.08);
    Eigen::MatrixXd qd_d(7, 1);
    const std::size_t segments[] = {k};
    held.compute(chain, path, problems::AxisInterpolation::kBlended, q, segments, 0.005, qd_d);
    kinematics::compute_jacobian(chain, check, q);
    const auto g = path.local_geometry(k, check.position, problems::AxisInterpolation::kBlended);
    const Task t = progress_task(check, g, 0.005, {3});
    ASSERT_LT(Eigen::JacobiSVD<Eigen::MatrixXd>(t.T).singularValues()[4], 1e-3);  // singular
    // The plain damped least squares (damping 1e-4) on the same joints, for comparison.
    Eigen::MatrixXd A = t.T * t.T.transpose();
    A.diagonal().array() += 1e-8;
    const VectorXd plain = t.T.transpose() * A.ldlt().solve(t.target);
    EXPECT_GT(plain.cwiseAbs().maxCoeff(), 1.0) << "k " << k;  // what this test catches
    EXPECT_EQ(qd_d(3, 0), 0.0);
    EXPECT_LT(qd_d.cwiseAbs().maxCoeff(), 0.2) << "k " << k;
  }
}

TEST(UnbiasedTerms, AreRegisteredByNameAndSelectedByTheOptions) {
  const auto reg = problems::builtin_term_registry();
  EXPECT_EQ(reg.create("axis_cross")->name(), "axis_cross");
  EXPECT_EQ(reg.create("joint_velocity_deviation")->name(), "joint_velocity_deviation");
  EXPECT_THROW(reg.create("axis_cross", {{"gain", 1.0}}), std::invalid_argument);
  problems::OcpOptions o;
  o.axis_term = problems::AxisTerm::kAlignment;
  o.velocity_term = problems::VelocityTerm::kJointVelocity;
  const auto letter = problems::default_cost_terms(o);
  EXPECT_EQ(letter[1].residual->name(), "axis_alignment");
  EXPECT_EQ(letter[5].residual->name(), "joint_velocity");
  EXPECT_EQ(letter[1].weight, o.weights.axis_alignment);
  o.axis_term = problems::AxisTerm::kCross;
  o.velocity_term = problems::VelocityTerm::kDeviation;
  const auto ours = problems::default_cost_terms(o);
  EXPECT_EQ(ours[1].residual->name(), "axis_cross");
  EXPECT_EQ(ours[5].residual->name(), "joint_velocity_deviation");
  EXPECT_EQ(ours[1].weight, o.weights.axis_cross);
  EXPECT_EQ(ours[5].weight, o.weights.joint_velocity_deviation);
  EXPECT_THROW(problems::axis_term_from_string("axis"), std::invalid_argument);
  EXPECT_THROW(problems::velocity_term_from_string("qd"), std::invalid_argument);
}

}  // namespace
