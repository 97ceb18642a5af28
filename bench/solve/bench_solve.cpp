// The solver comparison benchmark (issue 7; bench/README.md documents every family):
//
//   OcpSolve/<solver>/<formulation>/hp:<hp>/<start>
//       Algorithm 2 (PpfcOcp::solve) on the states of a RECORDED closed-loop run of the
//       default scenario (gpsqp, the first PPFC_BENCH_RECORD_S = 6 s simulated). Each
//       benchmark iteration solves the next recorded state, once each (Iterations = the
//       number of states): "warm" from the previous solution shifted by one step with its
//       multipliers (as the controller does), "cold" from mu = 0 without multipliers.
//       The manual time of an iteration is one solve (set_state + Algorithm 2). States
//       per benchmark: see states_for() (fewer for the expensive combinations).
//       Solvers: gpsqp, ipopt (Gauss-Newton Hessian), ipopt-lbfgs (quasi-Newton), and
//       gpsqp-dense / gpsqp-cholmod (gpsqp with its linear algebra forced, sparse
//       formulation: the dense/sparse crossover). Counters: t_median_ms / t_p95_ms /
//       t_max_ms over the solves of the run, inner and outer iterations, cost,
//       violation, mu_error (median and max of |mu - mu_ref|_inf against Ipopt at
//       tolerance 1e-10, warm-started along the same trajectory), failures (unusable
//       results), unconverged (usable but not converged/acceptable, e.g. iteration cap).
//   Derivatives/<analytic|forward_fd|tool_ad>/<formulation>/hp:<hp>
//       cost + gradient at a recorded state (tool_ad: the path terms through
//       problems/tool_residual.hpp instead of the hand-derived ones).
//   GaussNewton/<formulation>/hp:<hp>   Gauss-Newton Hessian values.
//   HS/<solver>/<problem>   each Hock-Schittkowski problem from its standard start.
//   OcpHorizon/<gpsqp-condensed|gpsqp-structured>/hp:<hp>/warm   the horizon sweep of
//       horizon.hpp (condensed dense path at hp 8..64 against the structured path at 8..128).
//
// By default the heavy combinations are left out (ipopt-lbfgs beyond hp 16 and on the
// sparse formulation, ipopt at hp 64, gpsqp-dense at hp 64); --ppfc_full registers them.
// Environment: PPFC_BENCH_STATES (default 100) states per OCP benchmark, PPFC_BENCH_RECORD_S
// (default 6) simulated seconds.
//
//   build/bench/solve/bench_solve --benchmark_format=json --benchmark_out=solve.json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "horizon.hpp"
#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/problems/tool_residual.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "ppfc/testing/hs.hpp"
#include "ppfc/testing/ocp_fixture.hpp"
#include "progress.hpp"
#include "recorded.hpp"

namespace {

using namespace ppfc;
using Eigen::VectorXd;
using problems::Formulation;
using namespace ppfc::bench;

// ---- solvers ---------------------------------------------------------------------

nlp::SolverOptions solver_config(const std::string& kind) {
  // The closed loop's settings (scenario solver section), Hessian per kind.
  nlp::SolverOptions o = sim::make_solver_options(trajectory().scenario.solver);
  o.hessian = nlp::HessianChoice::kGaussNewton;
  // PPFC_BENCH_TOL: another solver tolerance (how mu_error follows it; not the closed loop's).
  o.tolerance = env_double("PPFC_BENCH_TOL", o.tolerance);
  if (kind == "ipopt-lbfgs") o.hessian = nlp::HessianChoice::kQuasiNewton;
  if (kind == "gpsqp-dense") o.backend["linear_solver"] = std::string("dense");
  if (kind == "gpsqp-cholmod") o.backend["linear_solver"] = std::string("sparse");
  // PPFC_BENCH_PRINT=1: one line per gpsqp iteration (diagnostics, not for timing).
  if (kind.rfind("gpsqp", 0) == 0 && env_int("PPFC_BENCH_PRINT", 0) > 0)
    o.print_level = env_int("PPFC_BENCH_PRINT", 0);
  return o;
}

std::unique_ptr<nlp::Solver> make(const std::string& kind) {
  const std::string backend = kind.rfind("gpsqp", 0) == 0 ? "gpsqp" : "ipopt";
  return nlp::make_solver(backend, solver_config(kind));
}

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// ---- OcpSolve family ---------------------------------------------------------------

bool gpsqp_sparse(const std::string& kind, Formulation f) {
  return kind.rfind("gpsqp", 0) == 0 && f == Formulation::kSparse;
}

void BM_OcpSolve(benchmark::State& state, std::string kind, Formulation f, int hp, bool warm) {
  const Trajectory& t = trajectory();
  const Reference& refs = reference(hp);
  const std::vector<VectorXd>& ref = refs.mu;
  problems::PpfcOcp ocp(t.chain, t.path, ocp_options(hp, f));
  auto solver = make(kind);
  control::OcpDriver driver(ocp);
  control::OcpSolution sol;
  const int n = ocp.num_joints();
  // One pass: states 1..max_iterations (state 0 primes the warm chain).
  const std::size_t count =
      std::min(t.states.size(), static_cast<std::size_t>(state.max_iterations) + 1);
  VectorXd guess = VectorXd::Zero(ocp.num_inputs()), prev = guess;

  // Untimed: solve state 0 so that the warm chain starts from a solution (states 1..).
  auto prime = [&] {
    driver.warm_start().lambda.resize(0);
    ocp.set_state(t.states[0]);
    driver.solve(*solver, VectorXd::Zero(ocp.num_inputs()), sol);
    prev = nlp::usable(sol.status) ? sol.mu : VectorXd::Zero(ocp.num_inputs());
  };
  if (warm) prime();

  std::vector<double> times, errors;
  times.reserve(static_cast<std::size_t>(state.max_iterations));
  double inner = 0.0, outer = 0.0, cost = 0.0, violation = 0.0;
  nlp::SolveTimers phases;  // summed over the timed solves (acados-style split)
  long failures = 0, solves = 0, unconverged = 0;
  std::size_t k = 1;
  for (auto _ : state) {
    if (k == count) {  // one pass is the default; a longer run restarts the chain
      k = 1;
      if (warm) prime();
    }
    const auto& s = t.states[k];
    const auto start = std::chrono::steady_clock::now();
    ocp.set_state(s);
    if (warm) {
      shift(prev, n, guess);
    } else {
      guess.setZero();
      driver.warm_start().lambda.resize(0);  // no multipliers: a fresh start
      driver.warm_start().z_lower.resize(0);
      driver.warm_start().z_upper.resize(0);
    }
    driver.solve(*solver, guess, sol);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(seconds);
    times.push_back(seconds);
    ++solves;
    inner += sol.inner_iterations;
    phases.add(sol.timers);
    if (!nlp::succeeded(sol.status)) ++unconverged;
    outer += sol.outer_iterations;
    if (nlp::usable(sol.status) && sol.mu.allFinite()) {
      cost += sol.objective;
      violation = std::max(violation, sol.constraint_violation);
      if (k < ref.size() && ref[k].allFinite())
        errors.push_back((sol.mu - ref[k]).lpNorm<Eigen::Infinity>());
      prev = sol.mu;
    } else {
      ++failures;
      shift(prev, n, guess);  // the controller's degraded mode: the previous plan, shifted
      prev = guess;
    }
    ++k;
  }
  const double good = static_cast<double>(std::max<long>(1, solves - failures));
  state.counters["t_median_ms"] = 1e3 * quantile(times, 0.5);
  state.counters["t_p95_ms"] = 1e3 * quantile(times, 0.95);
  state.counters["t_max_ms"] = 1e3 * quantile(times, 1.0);
  state.counters["inner_iterations"] = inner / static_cast<double>(std::max<long>(1, solves));
  // Mean time per solve of each solver phase [us] (what the backend reports).
  phases.for_each([&](const char* name, double seconds) {
    state.counters[std::string("phase_") + name + "_us"] =
        1e6 * seconds / static_cast<double>(std::max<long>(1, solves));
  });
  state.counters["outer_iterations"] = outer / static_cast<double>(std::max<long>(1, solves));
  state.counters["cost"] = cost / good;
  state.counters["violation"] = violation;
  state.counters["mu_error"] = quantile(errors, 0.5);
  state.counters["mu_error_max"] = quantile(errors, 1.0);
  state.counters["ref_states"] = static_cast<double>(errors.size());
  state.SetLabel(reference_label(refs, count));
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["unconverged"] = static_cast<double>(unconverged);
  state.counters["solves"] = static_cast<double>(solves);
  state.counters["variables"] = static_cast<double>(ocp.problem().num_variables());
}

// ---- derivative evaluation -------------------------------------------------------

struct Lateral {
  static constexpr int kDimension = 1;
  template <class T>
  void operator()(const problems::ToolQuantities<T>& x, const problems::SegmentFrame& s,
                  Eigen::Matrix<T, 1, 1>& r) const {
    r[0] = (x.p - s.segment->p.cast<T>()).dot(s.w.cast<T>());
  }
};
struct Axis {
  static constexpr int kDimension = 1;
  template <class T>
  void operator()(const problems::ToolQuantities<T>& x, const problems::SegmentFrame& s,
                  Eigen::Matrix<T, 1, 1>& r) const {
    r[0] = T(1) - x.n.dot(s.desired_axis(x.p));
  }
};
struct Speed {
  static constexpr int kDimension = 1;
  template <class T>
  void operator()(const problems::ToolQuantities<T>& x, const problems::SegmentFrame& s,
                  Eigen::Matrix<T, 1, 1>& r) const {
    r[0] = x.v.dot(s.e.cast<T>()) - s.v_d;
  }
};

std::vector<problems::WeightedResidual> ad_terms(const problems::OcpWeights& w) {
  auto terms = problems::paper_cost_terms(w);
  for (auto& term : terms) {
    const std::string name = term.residual->name();
    if (name == "lateral_error") {
      term.residual =
          std::make_shared<problems::ToolSpaceResidual<Lateral>>(name, Lateral{}, false);
    } else if (name == "axis_alignment") {
      term.residual = std::make_shared<problems::ToolSpaceResidual<Axis>>(name, Axis{}, false);
    } else if (name == "tangential_speed") {
      term.residual = std::make_shared<problems::ToolSpaceResidual<Speed>>(name);
    }
  }
  return terms;
}

ppfc::testing::OcpEvaluationPoint evaluation_point(int hp, Formulation f, bool tool_ad) {
  const Trajectory& t = trajectory();
  const auto o = ocp_options(hp, f);
  auto ocp = std::make_unique<problems::PpfcOcp>(
      t.chain, t.path, o,
      tool_ad ? ad_terms(o.weights) : std::vector<problems::WeightedResidual>{});
  return {std::move(ocp), t.states[t.states.size() / 2]};
}

void BM_Gradient(benchmark::State& state, Formulation f, int hp, bool tool_ad) {
  auto fx = evaluation_point(hp, f, tool_ad);
  auto& p = fx.ocp->problem();
  bool flip = false;
  for (auto _ : state) {
    const VectorXd& x = flip ? fx.x1 : fx.x0;
    flip = !flip;
    benchmark::DoNotOptimize(p.objective(x));
    p.gradient(x, fx.grad);
    benchmark::DoNotOptimize(fx.grad.data());
  }
  state.counters["variables"] = static_cast<double>(p.num_variables());
}

void BM_GradientFd(benchmark::State& state, Formulation f, int hp) {
  auto fx = evaluation_point(hp, f, false);
  auto& p = fx.ocp->problem();
  VectorXd xp = fx.x0;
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
  state.counters["variables"] = static_cast<double>(p.num_variables());
}

void BM_GaussNewton(benchmark::State& state, Formulation f, int hp) {
  auto fx = evaluation_point(hp, f, false);
  auto& p = fx.ocp->problem();
  VectorXd values(p.structure().hessian_gauss_newton.nnz());
  const VectorXd lambda = VectorXd::Zero(p.num_constraints());
  bool flip = false;
  for (auto _ : state) {
    const VectorXd& x = flip ? fx.x1 : fx.x0;
    flip = !flip;
    p.hessian_values(nlp::HessianMode::kGaussNewton, x, 1.0, lambda, values);
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["variables"] = static_cast<double>(p.num_variables());
  state.counters["nnz"] = static_cast<double>(values.size());
}

// ---- Hock-Schittkowski -----------------------------------------------------------

void BM_Hs(benchmark::State& state, std::string solver_name,
           const ppfc::testing::hs::HsProblem* hs) {
  auto problem = hs->build();
  auto solver = nlp::make_solver(solver_name, nlp::SolverOptions{});
  nlp::SolveResult r;
  double iterations = 0.0, error = 0.0;
  long failures = 0, solves = 0;
  for (auto _ : state) {
    solver->solve(*problem, r, nlp::StartPoint::kProblemInitial);
    ++solves;
    iterations += r.iterations;
    if (!nlp::succeeded(r.status)) ++failures;
    error =
        std::max(error, std::abs(r.objective - hs->f_star) / std::max(1.0, std::abs(hs->f_star)));
  }
  state.counters["solver_iterations"] = iterations / static_cast<double>(std::max<long>(1, solves));
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["solves"] = static_cast<double>(solves);
  state.counters["objective_error"] = error;
  state.SetLabel(nlp::to_string(r.status));
}

// ---- registration ----------------------------------------------------------------

const char* fname(Formulation f) {
  return f == Formulation::kCondensed ? "condensed" : "sparse";
}

// A-priori median solve time [ms] per solver kind and formulation, from a run on the
// 2-core development machine (only for the progress estimate: the reporter rescales it
// by what each family really takes).
double predicted_solve_ms(const std::string& kind, Formulation f, int hp, bool warm) {
  const double x = hp / 16.0;
  const bool sparse = f == Formulation::kSparse;
  double ms = kind == "ipopt-lbfgs" ? 220.0 * std::pow(x, 0.6)
              : kind == "ipopt"     ? (sparse ? 25.0 * std::pow(x, 1.3) : 10.0 * std::pow(x, 1.5))
                                    : (sparse ? 1.5 * std::pow(x, 2.7) : 0.5 * std::pow(x, 2.8));
  return warm ? ms : 1.8 * ms;
}

// Registers the set and returns it as the progress reporter's plan.
std::vector<ppfc::bench::PlannedBenchmark> register_all(bool full) {
  std::vector<ppfc::bench::PlannedBenchmark> plan;
  auto planned = [&](const std::string& name, double predicted_s, int reference_hp = 0) {
    const auto second = name.find('/', name.find('/') + 1);
    plan.push_back({name, name.substr(0, second), predicted_s, reference_hp});
  };
  const std::vector<int> hps{4, 8, 12, 16, 24, 32, 64};
  auto ocp_solve = [&](const std::string& kind, Formulation f, int hp, bool warm,
                       benchmark::IterationCount iterations) {
    const std::string name = "OcpSolve/" + kind + "/" + fname(f) + "/hp:" + std::to_string(hp) +
                             "/" + (warm ? "warm" : "cold");
    benchmark::RegisterBenchmark(name.c_str(), BM_OcpSolve, kind, f, hp, warm)
        ->UseManualTime()
        ->Iterations(iterations)
        ->Unit(benchmark::kMillisecond);
    // + the fixed cost of a benchmark: building the OCP and the solver, Google
    // Benchmark's own work (0.2-0.8 s measured, more under load).
    const double solves_s =
        1e-3 * static_cast<double>(iterations + 1) * predicted_solve_ms(kind, f, hp, warm);
    planned(name, 0.4 + solves_s, hp);
  };
  for (const std::string kind : {"gpsqp", "ipopt", "ipopt-lbfgs"}) {
    for (const Formulation f : {Formulation::kCondensed, Formulation::kSparse}) {
      for (const int hp : hps) {
        if (!full && kind == "ipopt" && hp > 32) continue;
        if (!full && kind == "gpsqp" && f == Formulation::kSparse && hp > 32) continue;
        auto iterations =
            static_cast<benchmark::IterationCount>(states_for(hp, gpsqp_sparse(kind, f)));
        // L-BFGS: 0.1-0.3 s per solve and far from converged at 50 iterations (the
        // report shows why it is not an option); 10 states say that.
        if (kind == "ipopt-lbfgs") iterations = std::min<benchmark::IterationCount>(iterations, 10);
        if (!full && kind == "ipopt-lbfgs" && (hp > 16 || f == Formulation::kSparse)) continue;
        for (const bool warm : {true, false}) ocp_solve(kind, f, hp, warm, iterations);
      }
    }
  }
  // The dense / CHOLMOD crossover of gpsqp's linear algebra (sparse formulation, warm).
  for (const std::string kind : {"gpsqp-dense", "gpsqp-cholmod"}) {
    for (const int hp : hps) {
      if (!full && hp > 24) continue;  // ~1 s and more per solve
      ocp_solve(kind, Formulation::kSparse, hp, true,
                static_cast<benchmark::IterationCount>(states_for(hp, true)));
    }
  }
  // Minimum-time benchmarks: Google Benchmark's own iteration estimate roughly doubles
  // the 0.05 s.
  constexpr double kMinTimeWall = 0.12;
  for (const Formulation f : {Formulation::kCondensed, Formulation::kSparse}) {
    for (const int hp : hps) {
      const std::string suffix = std::string("/") + fname(f) + "/hp:" + std::to_string(hp);
      benchmark::RegisterBenchmark(("Derivatives/analytic" + suffix).c_str(), BM_Gradient, f, hp,
                                   false)
          ->MinTime(0.05)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("Derivatives/tool_ad" + suffix).c_str(), BM_Gradient, f, hp,
                                   true)
          ->MinTime(0.05)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("Derivatives/forward_fd" + suffix).c_str(), BM_GradientFd, f,
                                   hp)
          ->MinTime(0.05)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("GaussNewton" + suffix).c_str(), BM_GaussNewton, f, hp)
          ->MinTime(0.05)
          ->Unit(benchmark::kMicrosecond);
      for (const char* family : {"Derivatives/analytic", "Derivatives/tool_ad",
                                 "Derivatives/forward_fd", "GaussNewton"}) {
        planned(family + suffix, kMinTimeWall);
      }
    }
  }
  register_horizon_benchmarks(plan);
  for (const std::string solver : {"ipopt", "gpsqp"}) {
    for (const auto& hs : ppfc::testing::hs::hs_problems()) {
      const std::string name = "HS/" + solver + "/" + hs.name;
      benchmark::RegisterBenchmark(name.c_str(), BM_Hs, solver, &hs)
          ->MinTime(0.05)
          ->Unit(benchmark::kMicrosecond);
      planned(name, kMinTimeWall);
    }
  }
  return plan;
}

}  // namespace

int main(int argc, char** argv) {
  bool full = false;
  bool console = true;   // progress lines only beside the console format (the default)
  bool listing = false;  // --benchmark_list_tests: no references to compute
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--ppfc_full") == 0) {
      full = true;
    } else {
      const std::string arg = argv[i];
      if (arg.rfind("--benchmark_format=", 0) == 0 && arg != "--benchmark_format=console") {
        console = false;
      }
      if (arg == "--benchmark_list_tests" || arg == "--benchmark_list_tests=true") listing = true;
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  auto plan = register_all(full);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  plan = ppfc::bench::selected(std::move(plan), benchmark::GetBenchmarkFilter());
  // The references first (each prints a line), so that benchmark times are only theirs.
  std::set<int> reference_hps;
  for (const auto& b : plan) {
    if (b.reference_hp > 0) reference_hps.insert(b.reference_hp);
  }
  for (const int hp : reference_hps) {
    if (!listing) reference(hp);
  }
  if (console) {
    ppfc::bench::ProgressReporter reporter(std::move(plan),
                                           env_double("PPFC_BENCH_PROGRESS_S", 10.0));
    benchmark::RunSpecifiedBenchmarks(&reporter);
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  return 0;
}
