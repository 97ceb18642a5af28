#pragma once
// A QP with the PPFC's structure (method.md sections 2 and 4): the Panda (7 joints),
// horizon hp = 8, dt = 0.01, decision vector mu = [u_1; ...; u_hp] (56 accelerations),
// two-sided limits on q_i and q'_i through the lower-triangular prediction matrices
// (112 rows, ordered joint-major: 7 independent blocks of 16 rows x 8 variables),
// acceleration bounds, and a dense SPD Hessian 2 M'M + k_u I (a Gauss-Newton matrix of
// residuals that couple the joints). The state and linear term are chosen so that
// several position and velocity limits are active at the solution.
#include <array>
#include <random>

#include "ppfc/testing/qp_problem.hpp"

namespace ppfc::testing {

struct PpfcQpSpec {
  int joints = 7;
  int horizon = 8;
  double dt = 0.01;
  double k_u = 1e-2;
  unsigned seed = 42;
  bool acceleration_bounds = true;
  // State (q0, q'0); defaults put some joints near their limits.
  nlp::Vector q0, qd0;
  double push = 40.0;  // size of the linear term (drives the joints into their limits)
};

inline std::array<double, 7> panda_q_min() {
  return {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
}
inline std::array<double, 7> panda_q_max() {
  return {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
}
inline std::array<double, 7> panda_qd_max() {
  return {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
}
inline std::array<double, 7> panda_qdd_max() {
  return {15, 7.5, 10, 12.5, 15, 20, 20};
}

inline PpfcQpSpec default_ppfc_spec() {
  PpfcQpSpec s;
  s.q0.resize(7);
  s.qd0.resize(7);
  s.q0 << 2.88, 0.3, -2.85, -0.3, 0.0, 1.0, 2.0;
  s.qd0 << 0.5, 2.1, -0.8, 1.5, -2.55, 0.0, 1.0;
  return s;
}

inline QpProblem ppfc_qp(const PpfcQpSpec& spec = default_ppfc_spec()) {
  const int nj = spec.joints, hp = spec.horizon, n = nj * hp, m = 2 * nj * hp;
  const double dt = spec.dt;
  const auto qmin = panda_q_min(), qmax = panda_q_max(), qdmax = panda_qd_max(),
             qddmax = panda_qdd_max();
  nlp::Matrix a = nlp::Matrix::Zero(m, n);
  nlp::Vector gl(m), gu(m);
  for (int k = 0; k < nj; ++k) {
    for (int i = 1; i <= hp; ++i) {
      const int rq = k * 2 * hp + (i - 1);       // q_i of joint k
      const int rv = k * 2 * hp + hp + (i - 1);  // q'_i of joint k
      for (int j = 1; j <= i; ++j) {
        a(rq, (j - 1) * nj + k) = dt * dt * (i - j + 0.5);
        a(rv, (j - 1) * nj + k) = dt;
      }
      const double qfree = spec.q0[k] + i * dt * spec.qd0[k];
      gl[rq] = qmin[static_cast<std::size_t>(k)] - qfree;
      gu[rq] = qmax[static_cast<std::size_t>(k)] - qfree;
      gl[rv] = -qdmax[static_cast<std::size_t>(k)] - spec.qd0[k];
      gu[rv] = qdmax[static_cast<std::size_t>(k)] - spec.qd0[k];
    }
  }
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> normal;
  nlp::Matrix mm(5 * hp, n);
  for (int i = 0; i < mm.rows(); ++i)
    for (int j = 0; j < n; ++j) mm(i, j) = 0.05 * normal(rng);
  nlp::Matrix p = 2.0 * mm.transpose() * mm + 2.0 * spec.k_u * nlp::Matrix::Identity(n, n);
  // Linear term: push every joint in the direction of its velocity (into the limits).
  nlp::Vector q(n);
  for (int j = 0; j < hp; ++j) {
    for (int k = 0; k < nj; ++k) {
      const double dir = spec.qd0[k] >= 0.0 ? -1.0 : 1.0;
      q[j * nj + k] = spec.push * dir * (0.5 + 0.5 * std::abs(normal(rng))) * 0.01;
    }
  }
  nlp::Vector xl = nlp::Vector::Constant(n, -nlp::kInfinity);
  nlp::Vector xu = nlp::Vector::Constant(n, nlp::kInfinity);
  if (spec.acceleration_bounds) {
    for (int j = 0; j < hp; ++j) {
      for (int k = 0; k < nj; ++k) {
        xl[j * nj + k] = -qddmax[static_cast<std::size_t>(k)];
        xu[j * nj + k] = qddmax[static_cast<std::size_t>(k)];
      }
    }
  }
  return QpProblem(p, q, a, gl, gu, xl, xu, nlp::Vector::Zero(n));
}

}  // namespace ppfc::testing
