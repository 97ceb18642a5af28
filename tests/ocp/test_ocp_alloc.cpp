// A control period of the OCP with ppfc's unbiased forms allocates nothing once built:
// set_state (which computes the progress joint velocity q'_d), set_desired_speed and
// the evaluations the solvers call. This executable replaces the global allocation
// functions (ppfc/testing/allocation_counter.hpp), malloc included where it can.
#include <gtest/gtest.h>

#include "ppfc/problems/residuals.hpp"
#include "ppfc/testing/allocation_counter.hpp"  // this executable's allocator: counted
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using Eigen::VectorXd;

TEST(OcpAllocations, UnbiasedFormsAllocateNothingPerPeriod) {
  problems::OcpOptions o;
  o.axis_term = problems::AxisTerm::kCross;
  o.velocity_term = problems::VelocityTerm::kDeviation;
  o.axis_interpolation = problems::AxisInterpolation::kBlended;
  problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), o);
  const auto& seg = ocp.path().segment(5);
  problems::OcpState state;
  state.q = ppfc::testing::solve_ik(ocp.chain(), seg.p + 0.9 * seg.length * seg.e, seg.n);
  state.qd = VectorXd::Constant(7, 0.01);
  state.u0 = VectorXd::Zero(7);
  state.k0 = 5;
  ocp.set_state(state);
  auto& p = ocp.problem();
  const auto& s = p.structure();
  VectorXd x = VectorXd::Constant(s.num_variables, 0.01), grad(s.num_variables);
  Eigen::MatrixXd H(s.num_variables, s.num_variables);
  const VectorXd lambda = VectorXd::Zero(s.num_constraints);
  double sink = p.objective(x);  // first evaluations: the affine terms' caches
  p.gradient(x, grad);
  p.hessian_dense(nlp::HessianMode::kGaussNewton, x, 1.0, lambda, H);
  const auto count = ppfc::testing::count_allocations([&] {
    for (int k = 0; k < 3; ++k) {
      state.q[0] += 1e-3;
      ocp.set_state(state);
      ocp.set_desired_speed(0.004 + 1e-4 * k);
      x[k] += 1e-3;
      sink += p.objective(x);
      p.gradient(x, grad);
      p.hessian_dense(nlp::HessianMode::kGaussNewton, x, 1.0, lambda, H);
    }
  });
  EXPECT_EQ(count.operator_new + count.malloc, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// The saturation passes of q'_d (a joint at its limit; the variable damping's
// eigenvalues) allocate nothing either.
TEST(OcpAllocations, ProgressVelocityWithASaturatedJointAllocatesNothing) {
  const auto chain = ppfc::testing::printing_panda();
  const auto path = ppfc::testing::cylinder_raster();
  const auto& seg = path.segment(12);
  const VectorXd q = ppfc::testing::solve_ik(chain, seg.p + 0.5 * seg.length * seg.e, seg.n);
  // Joints 1 and 2 pinned at q: no room either way.
  const auto pin = [&](const VectorXd& limits) {
    return VectorXd(
        VectorXd::NullaryExpr(7, [&](Eigen::Index a) { return a < 2 ? q[a] : limits[a]; }));
  };
  problems::ProgressJointVelocity progress(chain, pin(chain.position_lower()),
                                           pin(chain.position_upper()), 0.08);
  Eigen::MatrixXd qd_d(7, 2);
  const std::size_t segments[] = {12, 13};
  progress.compute(chain, path, problems::AxisInterpolation::kBlended, q, segments, 0.005, qd_d);
  const auto count = ppfc::testing::count_allocations([&] {
    progress.compute(chain, path, problems::AxisInterpolation::kBlended, q, segments, 0.005, qd_d);
  });
  EXPECT_EQ(count.operator_new + count.malloc, 0);
  EXPECT_GE(progress.saturations(), 2);
}

}  // namespace
