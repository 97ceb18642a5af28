// Cost + gradient evaluation of the PPFC OCP (Panda, hp = 8 by default): analytic
// derivatives against forward finite differences, in the same run, and the
// Gauss-Newton Hessian. Every benchmark reports heap allocations per iteration.
//
//   build/bench/ocp/bench_ocp --benchmark_min_time=0.5 --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "ppfc/problems/ocp.hpp"
#include "ppfc/testing/allocation_counter.hpp"  // the hot paths must not allocate: counted
#include "ppfc/testing/ocp_fixture.hpp"

namespace {

using namespace ppfc;
using Eigen::VectorXd;

// The OCP at point 3 of a four-line raster, moving slowly, at segment 2.
ppfc::testing::OcpEvaluationPoint evaluation_point(
    int hp, problems::Formulation f = problems::Formulation::kCondensed) {
  problems::OcpOptions o;
  o.hp = hp;
  o.formulation = f;
  auto chain = ppfc::testing::printing_panda();
  auto path = ppfc::testing::cylinder_raster(4);
  auto ocp = std::make_unique<problems::PpfcOcp>(chain, path, o);
  problems::OcpState st;
  st.q = ppfc::testing::solve_ik(chain, path.point(3), path.axis(3));
  st.qd = VectorXd::Constant(7, 0.01);
  st.u0 = VectorXd::Zero(7);
  st.k0 = 2;
  return {std::move(ocp), st};
}

long malloc_calls() {
  return ppfc::testing::allocation_count().malloc;
}

void report_allocations(benchmark::State& state, long before) {
  state.counters["allocs_per_iter"] = benchmark::Counter(
      static_cast<double>(malloc_calls() - before), benchmark::Counter::kAvgIterations);
}

void BM_CostGradient_Analytic(benchmark::State& state) {
  auto fx = evaluation_point(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  p.objective(fx.x0);  // warm the caches
  bool flip = false;
  const long before = malloc_calls();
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
  auto fx = evaluation_point(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  VectorXd xp = fx.x0;
  const long before = malloc_calls();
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
  auto fx = evaluation_point(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  VectorXd values(p.structure().hessian_gauss_newton.nnz());
  const VectorXd lambda = VectorXd::Zero(p.num_constraints());
  bool flip = false;
  const long before = malloc_calls();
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
  auto fx = evaluation_point(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  nlp::Matrix h(p.num_variables(), p.num_variables());
  const VectorXd lambda = VectorXd::Zero(p.num_constraints());
  bool flip = false;
  const long before = malloc_calls();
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
  auto fx = evaluation_point(static_cast<int>(state.range(0)));
  auto& p = fx.ocp->problem();
  nlp::Matrix h(p.num_variables(), p.num_variables());
  const VectorXd lambda = VectorXd::Zero(p.num_constraints());
  bool flip = false;
  const long before = malloc_calls();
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
