// gpsqp vs Ipopt on a PPFC-shaped QP (ppfc/testing/ppfc_qp.hpp: 56 variables, 7 blocks of
// 16 two-sided joint-limit rows x 8 variables, acceleration bounds, dense SPD Hessian),
// solved cold (from mu = 0, no multipliers) and warm (from the previous solution with
// its multipliers, the primal part perturbed). Before the Google Benchmark cases run,
// main() times every variant the same way and prints medians and the Ipopt/gpsqp ratio.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "ppfc/nlp/solver.hpp"
#include "ppfc/solvers/gpsqp.hpp"
#include "ppfc/testing/ppfc_qp.hpp"

namespace {

using namespace ppfc;
using nlp::Index;
using nlp::Vector;

struct Fixture {
  ppfc::testing::QpProblem qp = ppfc::testing::ppfc_qp();
  nlp::SolveResult optimum;
  std::vector<Vector> starts;  // perturbed optima
  Fixture() {
    solvers::GpsqpSolver s;
    s.solve(qp, optimum, nlp::StartPoint::kProblemInitial);
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    for (int k = 0; k < 64; ++k) {
      Vector x = optimum.x;
      for (Index j = 0; j < x.size(); ++j) x[j] += 1e-2 * normal(rng);
      starts.push_back(x);
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

std::unique_ptr<nlp::Solver> make(const char* name, const char* linear_solver = "auto",
                                  const char* cauchy = "auto",
                                  const char* qp_method = "active_set") {
  nlp::SolverOptions o;
  if (std::string(name) == "gpsqp") {
    o.backend["linear_solver"] = std::string(linear_solver);
    o.backend["cauchy_step"] = std::string(cauchy);
    o.backend["qp_method"] = std::string(qp_method);
  }
  return nlp::make_solver(name, o);
}

// One solve; warm: from starts[k] with the optimum's multipliers.
double run_once(nlp::Solver& solver, nlp::SolveResult& r, bool warm, std::size_t k) {
  Fixture& f = fixture();
  if (warm) {
    r.x = f.starts[k % f.starts.size()];
    r.lambda = f.optimum.lambda;
    r.z_lower = f.optimum.z_lower;
    r.z_upper = f.optimum.z_upper;
  }
  nlp::Stopwatch sw;
  solver.solve(f.qp, r, warm ? nlp::StartPoint::kPrimalDual : nlp::StartPoint::kProblemInitial);
  return sw.seconds();
}

void bench(benchmark::State& state, const char* name, bool warm, const char* ls = "auto",
           const char* cauchy = "auto", bool new_hessian = false,
           const char* qp_method = "active_set") {
  auto solver = make(name, ls, cauchy, qp_method);
  nlp::SolveResult r;
  run_once(*solver, r, false, 0);  // sizes the workspaces
  std::size_t k = 0;
  double qp_it = 0.0, it = 0.0;
  nlp::Matrix& h = fixture().qp.mutable_hessian();
  const nlp::Matrix h0 = h;
  for (auto _ : state) {
    // A new (slightly different) Hessian every solve, as in the PPFC where the
    // Gauss-Newton matrix changes every period: no factor can be reused.
    if (new_hessian) h.diagonal().array() *= (k % 2 == 0 ? 1.0 + 1e-12 : 1.0 / (1.0 + 1e-12));
    run_once(*solver, r, warm, k++);
    benchmark::DoNotOptimize(r.objective);
    if (!nlp::succeeded(r.status)) state.SkipWithError("solve failed");
    it += r.iterations;
    qp_it += r.counters.qp_iterations;
  }
  h = h0;
  state.counters["iterations"] = benchmark::Counter(it, benchmark::Counter::kAvgIterations);
  state.counters["qp_iterations"] = benchmark::Counter(qp_it, benchmark::Counter::kAvgIterations);
}

BENCHMARK_CAPTURE(bench, gpsqp_cold, "gpsqp", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bench, gpsqp_warm, "gpsqp", true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bench, gpsqp_cold_new_hessian, "gpsqp", false, "auto", "auto", true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bench, gpsqp_warm_new_hessian, "gpsqp", true, "auto", "auto", true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bench, gpsqp_cold_no_cauchy, "gpsqp", false, "dense", "never")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bench, gpsqp_cold_sparse, "gpsqp", false, "sparse")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bench, gpsqp_warm_sparse, "gpsqp", true, "sparse")->Unit(benchmark::kMicrosecond);
// The letter's QP method (docs/gpsqp.md section 17): cold, it ignores the warm working set.
BENCHMARK_CAPTURE(bench, gpsqp_cold_gradient_projection, "gpsqp", false, "auto", "auto", false,
                  "gradient_projection")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bench, gpsqp_warm_gradient_projection, "gpsqp", true, "auto", "auto", false,
                  "gradient_projection")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bench, ipopt_cold, "ipopt", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bench, ipopt_warm, "ipopt", true)->Unit(benchmark::kMicrosecond);

double median_us(const char* name, bool warm, int runs) {
  auto solver = make(name);
  nlp::SolveResult r;
  run_once(*solver, r, false, 0);
  std::vector<double> t;
  for (int k = 0; k < runs; ++k)
    t.push_back(run_once(*solver, r, warm, static_cast<std::size_t>(k)));
  std::nth_element(t.begin(), t.begin() + runs / 2, t.end());
  return 1e6 * t[static_cast<std::size_t>(runs / 2)];
}

}  // namespace

int main(int argc, char** argv) {
  const double gc = median_us("gpsqp", false, 201), gw = median_us("gpsqp", true, 201);
  const double ic = median_us("ipopt", false, 21), iw = median_us("ipopt", true, 21);
  std::printf("PPFC-shaped QP (56 variables, 112 two-sided rows in 7 blocks, 56 bounds)\n");
  std::printf("median solve time [us]   gpsqp   ipopt   ipopt/gpsqp\n");
  std::printf("  cold               %8.1f %8.1f %10.1f\n", gc, ic, ic / gc);
  std::printf("  warm               %8.1f %8.1f %10.1f\n", gw, iw, iw / gw);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
