#pragma once
// The joint limits of the PPFC OCP (method.md section 4, eq. 14b-c) with what keeps the
// closed loop viable (docs/ocp.md "Limits that bind"):
//  - a terminal braking row per joint: from the last predicted state the joint can
//    still stop inside its range braking at q''_max. q + q'|q'|/(2 q''_max) + q' dt/2
//    (the continuous braking distance plus the discrete one's excess, control/
//    joint_limits.hpp) is bounded above, on |q'| <= q'_max, by the chord
//    q + c q' with c = q'_max / (2 q''_max) + dt / 2, a linear row. With the step rows
//    every predicted state can stop inside (follow the plan, then brake);
//  - optional exact-penalty (L1) slacks sigma = [sigma+; sigma-] >= 0, one pair per
//    joint, on every position and braking row (velocity and acceleration stay hard),
//    scaled by the penalty rho: the rows read g - (sigma+_a - sigma-_a) / rho, and
//    sum sigma + sum sigma^2 / 2 is added to the cost (rho per rad of violation), so a measured
//    state outside the feasible set (past a limit, or too fast to stop) still gives a plan, the one
//    that steers back fastest.
// All rows stay linear, so a feasible-path solver keeps its path.
#include <memory>

#include "ppfc/nlp/components.hpp"
#include "ppfc/problems/ocp.hpp"

namespace ppfc::problems::detail {

// The range the limit rows keep for joint a: [q_min + m range, q_max - m range], m the
// options' limit_margin.
void position_range(const PpfcOcp& ocp, int a, double& lo, double& up);
// The braking chord coefficient c of joint a (0: no braking row for that joint).
double braking_coefficient(const PpfcOcp& ocp, int a);
// Whether the OCP has braking rows / slack variables.
bool has_braking_rows(const PpfcOcp& ocp);
bool has_position_slacks(const PpfcOcp& ocp);

// Condensed formulation: position, velocity and braking rows in mu (and sigma).
std::shared_ptr<nlp::ConstraintSet> make_condensed_limits(const PpfcOcp& ocp);
// Sparse formulation: position (with slacks) and braking rows in s (and sigma); without
// slacks the position limits stay simple bounds of s.
std::shared_ptr<nlp::ConstraintSet> make_sparse_position_limits(const PpfcOcp& ocp);
// sum sigma + sum sigma^2 / 2 on the variable set "sigma" (scaled slacks).
std::shared_ptr<nlp::CostTerm> make_slack_penalty();
// The smallest slacks that make the prediction of mu feasible (a warm start).
void initial_slacks(const PpfcOcp& ocp, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& Qd,
                    Eigen::Ref<Eigen::VectorXd> sigma);

}  // namespace ppfc::problems::detail
