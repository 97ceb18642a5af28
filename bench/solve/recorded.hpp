#pragma once
// bench_solve's inputs (bench/README.md): the recorded closed-loop trajectory whose states
// the OcpSolve benchmarks solve, how many of them each benchmark takes, and the
// reference solution mu_ref per state that mu_error is measured against.
#include <Eigen/Dense>

#include <cstddef>
#include <string>
#include <vector>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/sim/scenario.hpp"

namespace ppfc::bench {

int env_int(const char* name, int fallback);
double env_double(const char* name, double fallback);

struct Trajectory {
  sim::Scenario scenario;
  kinematics::Chain chain;
  problems::Path path;
  std::vector<problems::OcpState> states;
};

// Recorded once per process: the default scenario with gpsqp for PPFC_BENCH_RECORD_S
// (6) s; from period 50 on, PPFC_BENCH_STATES (100) consecutive periods.
const Trajectory& trajectory();
// The closed loop run at horizon hp itself (once per hp), 100 states from period 50: the
// warm start then shifts the plan the states followed. States recorded with the hp-8
// controller make a long horizon's shifted plan disagree with the next state, and part
// of its SQP iterations measure that mismatch (OcpHorizon against OcpHorizonOwn).
const Trajectory& own_trajectory(int hp);
// The scenario's OCP options at another horizon / formulation.
problems::OcpOptions ocp_options(int hp, problems::Formulation f);
// The warm start: mu shifted by one step (n joints), the last step repeated.
void shift(const Eigen::VectorXd& mu, int n, Eigen::VectorXd& guess);
// States per OCP benchmark (gpsqp_sparse: gpsqp on the sparse formulation, slower).
std::size_t states_for(int hp, bool gpsqp_sparse = false);

struct Reference {
  std::vector<Eigen::VectorXd> mu;     // NaN where no attempt converged
  std::vector<std::string> source;     // per state: the attempt used, or "none"
  std::vector<std::string> tight_why;  // per state: the tight attempt's status, "" if it converged
};
// mu_ref along the trajectory at horizon hp (computed once per hp; see reference.cpp).
const Reference& reference(int hp);
// "ref: ipopt 1e-10 18, ipopt 1e-8 2 (tight failed: time_budget 2)" over states [1, count).
std::string reference_label(const Reference& ref, std::size_t count);

}  // namespace ppfc::bench
