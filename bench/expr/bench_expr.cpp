// The expression layer against hand-written derivatives, in the same run:
//  - HS071: objective + gradient + Jacobian + exact Hessian through Opti's problem and
//    through the hand-written HS71 (Ipopt's hs071 callbacks), both CompositeProblems.
//    The ratio is reported as the counter "ratio_to_hand" of the layer's benchmark.
//  - The banded problem (ppfc/testing/banded_opti.hpp) at n = 1000 ... 8000: the same four
//    evaluations; time per variable stays flat (O(n)).
#include <benchmark/benchmark.h>

#include <chrono>

#include "ppfc/nlp/opti.hpp"
#include "ppfc/testing/banded_opti.hpp"
#include "ppfc/testing/hs.hpp"
#include "ppfc/testing/hs_opti.hpp"

using namespace ppfc;
using namespace ppfc::nlp;

namespace {

struct Workspace {
  explicit Workspace(const Problem& p)
      : grad(p.num_variables()),
        g(p.num_constraints()),
        jac(p.structure().jacobian.nnz()),
        hess(p.structure().hessian_exact.nnz()),
        lambda(Vector::Constant(p.num_constraints(), 0.7)) {}
  Vector grad, g, jac, hess, lambda;
};

// One evaluation of everything a solver iteration asks for, at a new point.
double evaluate_all(Problem& p, Vector& x, Workspace& w) {
  x[0] += 1e-9;  // a new point each time (the problems cache per point)
  double f = p.objective(x);
  p.gradient(x, w.grad);
  p.constraints(x, w.g);
  p.jacobian_values(x, w.jac);
  p.hessian_values(HessianMode::kExact, x, 1.0, w.lambda, w.hess);
  return f + w.hess[0];
}

double seconds_per_evaluation(Problem& p, int repeats) {
  Vector x = p.structure().x_initial;
  Workspace w(p);
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k) sink += evaluate_all(p, x, w);
  benchmark::DoNotOptimize(sink);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / repeats;
}

void BM_Hs071_Hand(benchmark::State& state) {
  auto p = testing::hs::find_hs_problem("HS71").build();
  Vector x = p->structure().x_initial;
  Workspace w(*p);
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_all(*p, x, w));
}
BENCHMARK(BM_Hs071_Hand);

void BM_Hs071_Layer(benchmark::State& state) {
  Opti opti;
  testing::hs::build_opti_model(opti, "HS71");
  Problem& p = opti.problem();
  Vector x = p.structure().x_initial;
  Workspace w(p);
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_all(p, x, w));
  // The ratio measured in this run, interleaved so that both see the same machine load.
  auto hand = testing::hs::find_hs_problem("HS71").build();
  double layer_time = 0, hand_time = 0;
  for (int round = 0; round < 5; ++round) {
    layer_time += seconds_per_evaluation(p, 20000);
    hand_time += seconds_per_evaluation(*hand, 20000);
  }
  state.counters["ratio_to_hand"] = layer_time / hand_time;
  state.counters["hand_ns"] = 1e9 * hand_time / 5;
  state.counters["layer_ns"] = 1e9 * layer_time / 5;
}
BENCHMARK(BM_Hs071_Layer);

void BM_Banded(benchmark::State& state) {
  const Index n = static_cast<Index>(state.range(0));
  Opti opti;
  testing::banded_model(opti, n);
  Problem& p = opti.problem();
  Vector x = p.structure().x_initial;
  Workspace w(p);
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_all(p, x, w));
  state.counters["hessian_nnz"] = p.structure().hessian_exact.nnz();
  state.counters["s_per_variable"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * n,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Banded)->Arg(1000)->Arg(2000)->Arg(4000)->Arg(8000);

}  // namespace

BENCHMARK_MAIN();
