// bench_solve's recorded trajectory and reference solutions (recorded.hpp).
#include "recorded.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <memory>

#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::bench {

using Eigen::VectorXd;
using problems::Formulation;

namespace {

// mu_ref per state: the first of these attempts that converges (or stops at Ipopt's
// acceptable level), each warm-started along the trajectory:
//   1. Ipopt at 1e-10 within 150 iterations / 1 s: the tight reference;
//   2. Ipopt at 1e-8 with 300 iterations / 4 s: when a loaded machine or a hard state
//      makes the first hit its budget (its status is kept and reported);
//   3. gpsqp at 1e-10: the other solver's converged solution, so that no cell is left
//      without a reference; not independent of the gpsqp rows, hence labelled.
struct ReferenceAttempt {
  const char* name;
  const char* backend;
  double tolerance;
  int max_iterations;
  double time_budget;
};
constexpr ReferenceAttempt kReferenceAttempts[] = {{"ipopt 1e-10", "ipopt", 1e-10, 150, 1.0},
                                                   {"ipopt 1e-8", "ipopt", 1e-8, 300, 4.0},
                                                   {"gpsqp 1e-10", "gpsqp", 1e-10, 200, 0.0}};

}  // namespace

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atoi(v) : fallback;
}
double env_double(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atof(v) : fallback;
}

// ---- the recorded closed-loop trajectory -------------------------------------------

namespace {

// The default scenario's closed loop with gpsqp at horizon hp (0: the scenario's), for
// `seconds` simulated; from period 50 on, PPFC_BENCH_STATES (100) consecutive periods.
// Beyond hp 16 the loop runs the sparse formulation on the structured path, without the
// position slacks (OcpHorizon's problem; the same optimum while they are inactive).
Trajectory record(int hp, double seconds) {
  const auto clock = std::chrono::steady_clock::now();
  sim::Scenario sc = sim::default_scenario();
  sc.solver.name = "gpsqp";
  sc.controller.kind = sim::ControllerKind::kPpfc;
  if (hp > 0) sc.ocp.hp = hp;
  if (sc.ocp.hp > 16) {
    sc.ocp.formulation = Formulation::kSparse;
    sc.ocp.position_slack_penalty = 0.0;
    sc.solver.backend["linear_solver"] = std::string("structured");
  }
  sc.simulation.duration = seconds;
  sc.simulation.settling_time = std::min(sc.simulation.settling_time, 0.5 * seconds);
  sim::ClosedLoop loop(sc);
  loop.run();
  const auto& rec = loop.records();
  const sim::World& world = loop.world();
  Trajectory out{sc, world.chain, world.path, {}};
  const double dt = sc.ocp.dt;
  const std::size_t wanted =
      static_cast<std::size_t>(std::max(2, env_int("PPFC_BENCH_STATES", 100)));
  // Skip the first 0.5 s (start transient), then keep `wanted` consecutive periods.
  const std::size_t first = std::min<std::size_t>(50, rec.empty() ? 0 : rec.size() - 1);
  for (std::size_t k = std::max<std::size_t>(first, 1);
       k < rec.size() && out.states.size() < wanted; ++k) {
    problems::OcpState s;
    s.q = rec[k].q;
    s.qd = rec[k].qd;
    s.u0 = (rec[k].qd - rec[k - 1].qd) / dt;  // the acceleration applied before period k
    s.k0 = rec[k].segment;
    out.states.push_back(s);
  }
  std::cerr << "bench_solve: recorded " << rec.size() << " periods (" << seconds
            << " s simulated, gpsqp, hp " << sc.ocp.hp << "), using " << out.states.size()
            << " states; "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - clock).count()
            << " s\n";
  if (out.states.size() < 2) {
    std::cerr << "bench_solve: the recorded run is too short\n";
    std::exit(1);
  }
  return out;
}

}  // namespace

const Trajectory& trajectory() {
  static const Trajectory t = record(0, env_double("PPFC_BENCH_RECORD_S", 6.0));
  return t;
}

const Trajectory& own_trajectory(int hp) {
  static std::map<int, Trajectory> cache;
  auto it = cache.find(hp);
  if (it != cache.end()) return it->second;
  const double dt = trajectory().scenario.ocp.dt;
  const int states = std::max(2, env_int("PPFC_BENCH_STATES", 100));
  return cache.emplace(hp, record(hp, (50 + states + 2) * dt)).first->second;
}

problems::OcpOptions ocp_options(int hp, Formulation f) {
  problems::OcpOptions o = trajectory().scenario.ocp;
  o.hp = hp;
  o.formulation = f;
  return o;
}

void shift(const VectorXd& mu, int n, VectorXd& guess) {
  const auto m = mu.size();
  guess.resize(m);
  guess.head(m - n) = mu.tail(m - n);
  guess.tail(n) = mu.tail(n);
}

// Solves per OCP benchmark (N = PPFC_BENCH_STATES, default 100), so that the default
// set stays within a few minutes on 2 cores: N up to hp 12, 50 at hp 16, 20 at hp 24-32,
// 8 at hp 64; gpsqp on the sparse formulation (10-50x slower than condensed) N up to
// hp 8, 20 at hp 12-16, 6 at hp 24, 4 at hp 32 and beyond; ipopt-lbfgs at most 10.
std::size_t states_for(int hp, bool gpsqp_sparse) {
  const int n = std::max(2, env_int("PPFC_BENCH_STATES", 100));
  int m = hp <= 12 ? n : hp <= 16 ? 50 : hp <= 32 ? 20 : 8;
  if (gpsqp_sparse) m = hp <= 8 ? n : hp <= 16 ? 20 : hp <= 24 ? 6 : 4;
  return static_cast<std::size_t>(std::clamp(m, 2, n));
}

// ---- the reference mu_ref, per hp (the optimum does not depend on the formulation) --

const Reference& reference(int hp) {
  static std::map<int, Reference> cache;
  auto it = cache.find(hp);
  if (it != cache.end()) return it->second;
  const auto clock = std::chrono::steady_clock::now();
  const Trajectory& t = trajectory();
  // Condensed up to hp 16; beyond, the sparse formulation (the same optimum, and Ipopt's
  // sparse factorisation is much cheaper there).
  problems::PpfcOcp ocp(t.chain, t.path,
                        ocp_options(hp, hp <= 16 ? Formulation::kCondensed : Formulation::kSparse));
  std::vector<std::unique_ptr<nlp::Solver>> solvers;
  for (const auto& a : kReferenceAttempts) {
    nlp::SolverOptions so;
    so.tolerance = a.tolerance;
    so.max_iterations = a.max_iterations;
    // PPFC_BENCH_REF_TIME: the tight attempt's budget [s] (a small one shows the fallbacks).
    so.time_budget =
        &a == kReferenceAttempts ? env_double("PPFC_BENCH_REF_TIME", a.time_budget) : a.time_budget;
    so.hessian = nlp::HessianChoice::kGaussNewton;
    solvers.push_back(nlp::make_solver(a.backend, so));
  }
  control::OcpDriver driver(ocp);
  Reference ref;
  VectorXd guess = VectorXd::Zero(ocp.num_inputs()), prev = guess;
  std::map<std::string, int> used, why;
  const std::size_t count = std::min(t.states.size(), states_for(hp) + 1);
  for (std::size_t i = 0; i < count; ++i) {
    ocp.set_state(t.states[i]);
    std::string source = "none", tight_why;
    for (std::size_t a = 0; a < solvers.size() && source == "none"; ++a) {
      if (a > 0) driver.warm_start() = {};  // a fallback starts without the failed multipliers
      const control::OcpSolution sol = driver.solve(*solvers[a], guess);
      if (nlp::succeeded(sol.status) && sol.mu.allFinite()) {
        source = kReferenceAttempts[a].name;
        prev = sol.mu;
      } else if (a == 0) {
        tight_why = nlp::to_string(sol.status);
      }
    }
    ref.mu.push_back(source == "none" ? VectorXd::Constant(ocp.num_inputs(),
                                                           std::numeric_limits<double>::quiet_NaN())
                                      : prev);
    ++used[source];
    if (!tight_why.empty()) ++why[tight_why];
    ref.source.push_back(source);
    ref.tight_why.push_back(tight_why);
    shift(prev, ocp.num_joints(), guess);
  }
  std::cerr << "bench_solve: reference hp " << hp << " over " << count << " states:";
  for (const auto& [k, v] : used) std::cerr << " " << k << " " << v;
  if (!why.empty()) std::cerr << "; the tight attempt failed with";
  for (const auto& [k, v] : why) std::cerr << " " << k << " " << v;
  std::cerr << "; "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - clock).count()
            << " s\n";
  return cache.emplace(hp, std::move(ref)).first->second;
}

// "ipopt 1e-10 18, ipopt 1e-8 2 (tight: time_budget 2)" over the states [1, count).
std::string reference_label(const Reference& ref, std::size_t count) {
  std::map<std::string, int> used, why;
  for (std::size_t k = 1; k < std::min(count, ref.source.size()); ++k) {
    ++used[ref.source[k]];
    if (!ref.tight_why[k].empty()) ++why[ref.tight_why[k]];
  }
  std::string label = "ref:";
  for (const auto& [k, v] : used) label += " " + k + " " + std::to_string(v) + ",";
  label.pop_back();
  if (!why.empty()) {
    label += " (tight failed:";
    for (const auto& [k, v] : why) label += " " + k + " " + std::to_string(v) + ",";
    label.back() = ')';
  }
  return label;
}

}  // namespace ppfc::bench
