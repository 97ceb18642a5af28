// Real-time iterations (controller.mode rti, docs/gpsqp.md section 14) along bench_solve's
// recorded closed-loop trajectory (recorded.hpp): per state, the preparation at the
// previous state (untimed by the manual time) and the feedback at the state itself (the
// latency, timed: set_state + OcpDriver::feedback), next to the converged warm solve of
// the same states in the same run. Counters: median / p99 / max of the feedback and of
// the preparation [us].
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <string>
#include <vector>

#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "recorded.hpp"

namespace {

using namespace ppfc;
using Eigen::VectorXd;
using problems::Formulation;
using namespace ppfc::bench;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// This thread's CPU time [s]: on a shared, overloaded machine the wall time also counts
// the periods the thread waited for a core; the CPU time is what a dedicated core takes.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(p * static_cast<double>(v.size() - 1)));
  return v[i];
}

std::unique_ptr<nlp::Solver> gpsqp() {
  nlp::SolverOptions o = sim::make_solver_options(trajectory().scenario.solver);
  o.hessian = nlp::HessianChoice::kGaussNewton;
  return nlp::make_solver("gpsqp", o);
}

void report(benchmark::State& state, const std::vector<double>& times,
            const std::vector<double>& preparations, const nlp::SolveTimers& phases,
            long failures) {
  phases.for_each([&](const char* name, double seconds) {
    state.counters[std::string("phase_") + name + "_us"] =
        1e6 * seconds / static_cast<double>(std::max<std::size_t>(1, times.size()));
  });
  state.counters["t_median_us"] = 1e6 * quantile(times, 0.5);
  state.counters["t_p99_us"] = 1e6 * quantile(times, 0.99);
  state.counters["t_max_us"] = 1e6 * quantile(times, 1.0);
  if (!preparations.empty()) {
    state.counters["prep_median_us"] = 1e6 * quantile(preparations, 0.5);
    state.counters["prep_p99_us"] = 1e6 * quantile(preparations, 0.99);
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["solves"] = static_cast<double>(times.size());
}

// mode "rti": prepare at state k-1 with the shifted plan, feed back at state k (timed).
// mode "converged": Algorithm 2 warm-started at state k (timed), as OcpSolve/.../warm.
void BM_Rti(benchmark::State& state, bool rti, int hp) {
  const Trajectory& t = trajectory();
  problems::PpfcOcp ocp(t.chain, t.path, ocp_options(hp, Formulation::kCondensed));
  auto solver = gpsqp();
  control::OcpDriver driver(ocp);
  control::OcpSolution sol;
  const int n = ocp.num_joints();
  VectorXd guess = VectorXd::Zero(ocp.num_inputs());
  ocp.set_state(t.states[0]);
  driver.solve(*solver, guess, sol);  // untimed: the warm chain starts from a solution
  VectorXd prev = sol.mu;
  std::vector<double> times, cpu_times, preparations, evaluation_times, qp_times;
  nlp::SolveTimers phases;  // of the timed part
  long failures = 0;
  double qp_iterations = 0.0;
  std::size_t k = 1;
  for (auto _ : state) {
    if (k == t.states.size()) k = 1;
    shift(prev, n, guess);
    if (rti) {
      const auto p0 = Clock::now();
      ocp.set_state(t.states[k - 1]);  // the prediction: the last measurement
      driver.prepare(*solver, guess);
      preparations.push_back(seconds_since(p0));
    }
    const auto t0 = Clock::now();
    const double c0 = thread_seconds();
    ocp.set_state(t.states[k]);
    if (rti) {
      driver.feedback(*solver, sol);
    } else {
      driver.solve(*solver, guess, sol);
    }
    const double s = seconds_since(t0);
    cpu_times.push_back(thread_seconds() - c0);
    state.SetIterationTime(s);
    times.push_back(s);
    phases.add(sol.timers);
    qp_iterations += sol.counters.qp_iterations;
    evaluation_times.push_back(sol.timers.evaluation);
    qp_times.push_back(sol.timers.qp);
    if (nlp::usable(sol.status) && sol.mu.allFinite()) {
      prev = sol.mu;
    } else {
      ++failures;
      prev = guess;
    }
    ++k;
  }
  report(state, times, preparations, phases, failures);
  state.counters["evaluation_median_us"] = 1e6 * quantile(evaluation_times, 0.5);
  state.counters["qp_median_us"] = 1e6 * quantile(qp_times, 0.5);
  state.counters["cpu_median_us"] = 1e6 * quantile(cpu_times, 0.5);
  state.counters["cpu_p99_us"] = 1e6 * quantile(cpu_times, 0.99);
  state.counters["qp_iterations"] = qp_iterations / static_cast<double>(times.size());
}

}  // namespace

int main(int argc, char** argv) {
  // Passes over the recorded states: medians robust to the load of a shared machine.
  constexpr benchmark::IterationCount kPasses = 5;
  for (const int hp : {8, 16}) {
    for (const bool rti : {true, false}) {
      const std::string name = std::string("Rti/") + (rti ? "feedback" : "converged") +
                               "/condensed/hp:" + std::to_string(hp);
      benchmark::RegisterBenchmark(name.c_str(), BM_Rti, rti, hp)
          ->UseManualTime()
          ->Iterations(kPasses *
                       static_cast<benchmark::IterationCount>(trajectory().states.size() - 1))
          ->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
