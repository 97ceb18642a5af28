// OcpHorizon/<gpsqp-condensed|gpsqp-reduced|gpsqp-structured>/hp:<hp>/warm (horizon.hpp;
// condensed and reduced to hp 64, structured to 128). The
// scenario's OCP without the position slacks (a global block the structured path does not
// take; with them inactive the optimum is the same), no reference (Ipopt at hp 128 would
// dominate the run): t_median_ms, t_p99_ms, SQP, Algorithm 2 and QP iterations per solve.
// OcpHorizonOwn/gpsqp-structured: the same on each horizon's own closed loop
// (own_trajectory, recorded.hpp).
#include "horizon.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"
#include "recorded.hpp"

namespace ppfc::bench {

namespace {

using Eigen::VectorXd;

double quantile_of(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// condensed: the condensed formulation, dense path; reduced: the sparse formulation on the
// null-space reduction of the dynamics (auto without the structured path); structured.
enum class Kind { kCondensed, kReduced, kStructured };

void BM_OcpHorizon(benchmark::State& state, Kind kind, int hp, bool own) {
  const Trajectory& t = own ? own_trajectory(hp) : trajectory();
  auto oo = ocp_options(hp, kind == Kind::kCondensed ? problems::Formulation::kCondensed
                                                     : problems::Formulation::kSparse);
  oo.position_slack_penalty = 0.0;
  std::unique_ptr<problems::PpfcOcp> owned;
  try {
    owned = std::make_unique<problems::PpfcOcp>(t.chain, t.path, oo);
  } catch (const std::invalid_argument& e) {  // a formulation that would not fit
    state.SkipWithError(e.what());
    return;
  }
  problems::PpfcOcp& ocp = *owned;
  nlp::SolverOptions so = sim::make_solver_options(t.scenario.solver);
  so.hessian = nlp::HessianChoice::kGaussNewton;
  so.backend["linear_solver"] = std::string(kind == Kind::kStructured ? "structured"
                                            : kind == Kind::kReduced  ? "auto"
                                                                      : "dense");
  if (kind == Kind::kReduced) so.backend["structured_min_stages"] = 0;
  so.print_level = env_int("PPFC_BENCH_PRINT", 0);  // diagnostics, not for timing
  auto solver = nlp::make_solver("gpsqp", so);
  control::OcpDriver driver(ocp);
  control::OcpSolution sol;
  const int n = ocp.num_joints();
  const std::size_t count =
      std::min(t.states.size(), static_cast<std::size_t>(state.max_iterations) + 1);
  VectorXd guess = VectorXd::Zero(ocp.num_inputs()), prev = guess;
  auto prime = [&] {
    driver.warm_start().lambda.resize(0);
    ocp.set_state(t.states[0]);
    driver.solve(*solver, VectorXd::Zero(ocp.num_inputs()), sol);
    prev = nlp::usable(sol.status) ? sol.mu : VectorXd::Zero(ocp.num_inputs());
  };
  prime();
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(state.max_iterations));
  double inner = 0.0, outer = 0.0, qp_iterations = 0.0;
  long unconverged = 0, path = -1;
  std::size_t k = 1;
  for (auto _ : state) {
    if (k == count) {
      k = 1;
      prime();
    }
    const auto start = std::chrono::steady_clock::now();
    ocp.set_state(t.states[k]);
    shift(prev, n, guess);
    driver.solve(*solver, guess, sol);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(seconds);
    times.push_back(seconds);
    inner += sol.inner_iterations;
    outer += sol.outer_iterations;
    qp_iterations += sol.counters.qp_iterations;
    path = sol.counters.sparse_linear_algebra;
    if (!nlp::succeeded(sol.status)) ++unconverged;
    prev = nlp::usable(sol.status) ? sol.mu : prev;
    ++k;
  }
  const double solves = static_cast<double>(std::max<std::size_t>(1, times.size()));
  state.counters["t_median_ms"] = 1e3 * quantile_of(times, 0.5);
  state.counters["t_p99_ms"] = 1e3 * quantile_of(times, 0.99);
  state.counters["inner_iterations"] = inner / solves;
  state.counters["outer_iterations"] = outer / solves;  // Algorithm 2 (K re-frozen)
  state.counters["qp_iterations"] = qp_iterations / solves;
  state.counters["unconverged"] = static_cast<double>(unconverged);
  state.counters["linear_algebra"] = static_cast<double>(path);  // 0 dense, 2 structured
  state.counters["variables"] = static_cast<double>(ocp.problem().num_variables());
}

}  // namespace

void register_horizon_benchmarks(std::vector<PlannedBenchmark>& plan) {
  const std::pair<Kind, const char*> kinds[] = {{Kind::kCondensed, "gpsqp-condensed"},
                                                {Kind::kReduced, "gpsqp-reduced"},
                                                {Kind::kStructured, "gpsqp-structured"}};
  for (const bool own : {false, true}) {
    for (const auto& [kind, label] : kinds) {
      const bool structured = kind == Kind::kStructured;
      // OcpHorizonOwn: the structured path on each horizon's own closed loop.
      if (own && !structured) continue;
      for (const int hp : {8, 16, 32, 64, 128}) {
        // The condensed form at hp 128 needs ~2 GiB (ocp.memory_limit_mib refuses it); the
        // reduction's dense null-space basis grows alike.
        if (!structured && hp > 64) continue;
        const std::string kind_name = std::string(own ? "OcpHorizonOwn/" : "OcpHorizon/") + label;
        const std::string name = kind_name + "/hp:" + std::to_string(hp) + "/warm";
        // Solves per benchmark: fewer where a condensed solve takes 0.1-1 s.
        const int states = hp <= 16 ? 60 : hp <= 32 ? 30 : (structured ? 20 : hp <= 64 ? 8 : 3);
        benchmark::RegisterBenchmark(name.c_str(), BM_OcpHorizon, kind, hp, own)
            ->UseManualTime()
            ->Iterations(states)
            ->Unit(benchmark::kMillisecond);
        const double x = hp / 16.0;
        const double ms = structured ? 1.0 * x : 0.5 * x * x * x;
        // own: recording the loop costs about 150 periods of the same solve.
        plan.push_back({name, kind_name, 0.4 + 1e-3 * (states + 1 + (own ? 150 : 0)) * ms, 0});
      }
    }
  }
}

}  // namespace ppfc::bench
