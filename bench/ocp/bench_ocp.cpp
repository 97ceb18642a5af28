// Cost + gradient evaluation of the PPFC OCP (Panda, hp = 8 by default): analytic
// derivatives against forward finite differences, in the same run, and the
// Gauss-Newton Hessian. Every benchmark reports heap allocations per iteration.
//
//   build/bench/ocp/bench_ocp --benchmark_min_time=0.5 --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <random>

#include "malloc_counter.hpp"  // the hot paths must not allocate: counted
#include "ocp_fixture.hpp"
#include "ppfc/problems/ocp.hpp"

namespace {

using namespace ppfc;
using Eigen::VectorXd;

struct OcpFixture {
  std::unique_ptr<problems::PpfcOcp> ocp;
  VectorXd x0, x1, grad;

  explicit OcpFixture(int hp, problems::Formulation f = problems::Formulation::kCondensed) {
    problems::OcpOptions o;
    o.hp = hp;
    o.formulation = f;
    auto chain = ppfc::testing::printing_panda();
    auto path = ppfc::testing::cylinder_raster(4);
    ocp = std::make_unique<problems::PpfcOcp>(chain, path, o);
    problems::OcpState st;
    st.q = ppfc::testing::solve_ik(chain, path.point(3), path.axis(3));
    st.qd = VectorXd::Constant(7, 0.01);
    st.u0 = VectorXd::Zero(7);
    st.k0 = 2;
    ocp->set_state(st);
    std::mt19937 rng(1);
    std::normal_distribution<double> g(0.0, 0.2);
    VectorXd mu = VectorXd::NullaryExpr(ocp->num_inputs(), [&] { return g(rng); });
    std::vector<std::size_t> K;
    ocp->track(mu, K);
    ocp->freeze_segments(K);
    ocp->variables_from_mu(mu, x0);
    x1 = x0;
    x1[0] += 1e-3;  // alternate two points so nothing is served from a cache
    grad.setZero(x0.size());
  }
};

void report_allocations(benchmark::State& state, long before) {
  state.counters["allocs_per_iter"] =
      benchmark::Counter(static_cast<double>(ppfc::testing::malloc_calls() - before),
                         benchmark::Counter::kAvgIterations);
}

void BM_CostGradient_Analytic(benchmark::State& state) {
  OcpFixture fx(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  p.objective(fx.x0);  // warm the caches
  bool flip = false;
  const long before = ppfc::testing::malloc_calls();
  for (auto _ : state) {
    const VectorXd& x = flip ? fx.x1 : fx.x0;
    flip = !flip;
    benchmark::DoNotOptimize(p.objective(x));
    p.gradient(x, fx.grad);
    benchmark::DoNotOptimize(fx.grad.data());
  }
  report_allocations(state, before);
}

void BM_CostGradient_ForwardDifferences(benchmark::State& state) {
  OcpFixture fx(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  VectorXd xp = fx.x0;
  const long before = ppfc::testing::malloc_calls();
  for (auto _ : state) {
    const double f0 = p.objective(fx.x0);
    for (Eigen::Index j = 0; j < xp.size(); ++j) {
      const double h = 1.5e-8 * std::max(1.0, std::abs(fx.x0[j]));
      xp[j] = fx.x0[j] + h;
      fx.grad[j] = (p.objective(xp) - f0) / h;
      xp[j] = fx.x0[j];
    }
    benchmark::DoNotOptimize(fx.grad.data());
  }
  report_allocations(state, before);
}

void BM_GaussNewtonHessian(benchmark::State& state) {
  OcpFixture fx(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  VectorXd values(p.structure().hessian_gauss_newton.nnz());
  const VectorXd lambda = VectorXd::Zero(p.num_constraints());
  bool flip = false;
  const long before = ppfc::testing::malloc_calls();
  for (auto _ : state) {
    const VectorXd& x = flip ? fx.x1 : fx.x0;
    flip = !flip;
    p.hessian_values(nlp::HessianMode::kGaussNewton, x, 1.0, lambda, values);
    benchmark::DoNotOptimize(values.data());
  }
  report_allocations(state, before);
}

// The dense assembly gpsqp's dense path reads (n x n, both triangles, in place).
void BM_GaussNewtonHessianDense(benchmark::State& state) {
  OcpFixture fx(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  nlp::Matrix h(p.num_variables(), p.num_variables());
  const VectorXd lambda = VectorXd::Zero(p.num_constraints());
  bool flip = false;
  const long before = ppfc::testing::malloc_calls();
  for (auto _ : state) {
    const VectorXd& x = flip ? fx.x1 : fx.x0;
    flip = !flip;
    p.hessian_dense(nlp::HessianMode::kGaussNewton, x, 1.0, lambda, h);
    benchmark::DoNotOptimize(h.data());
  }
  report_allocations(state, before);
}

// Both at the same point, as in one SQP iteration: gradient, then the Hessian from the
// residual Jacobians cached for it.
void BM_GradientThenDenseHessian(benchmark::State& state) {
  OcpFixture fx(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  nlp::Matrix h(p.num_variables(), p.num_variables());
  const VectorXd lambda = VectorXd::Zero(p.num_constraints());
  bool flip = false;
  const long before = ppfc::testing::malloc_calls();
  for (auto _ : state) {
    const VectorXd& x = flip ? fx.x1 : fx.x0;
    flip = !flip;
    benchmark::DoNotOptimize(p.objective(x));
    p.gradient(x, fx.grad);
    p.hessian_dense(nlp::HessianMode::kGaussNewton, x, 1.0, lambda, h);
    benchmark::DoNotOptimize(h.data());
  }
  report_allocations(state, before);
}

BENCHMARK(BM_CostGradient_Analytic)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CostGradient_ForwardDifferences)
    ->Arg(8)
    ->Arg(16)
    ->Arg(32)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GaussNewtonHessian)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GaussNewtonHessianDense)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GradientThenDenseHessian)->Arg(8)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
