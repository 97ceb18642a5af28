// gpsqp: the convergence test — KKT measures with the QP multipliers, the acceptable
// stop, and local infeasibility in elastic mode.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

void ConvergenceTest::setup(Index n) {
  stationarity_.setZero(n);
  violation_gradient_.setZero(n);
}

void ConvergenceTest::start() {
  acceptable_count_ = 0;
  infeasible_count_ = 0;
  best_violation_ = kInf;
}

double ConvergenceTest::violation_inf(const nlp::ProblemStructure& s, const Vector& x,
                                      const Vector& g) {
  double v = 0.0;
  for (Index j = 0; j < s.num_variables; ++j) {
    v = std::max({v, s.x_lower[j] - x[j], x[j] - s.x_upper[j]});
  }
  for (Index r = 0; r < s.num_constraints; ++r) {
    v = std::max({v, s.g_lower[r] - g[r], g[r] - s.g_upper[r]});
  }
  return v;
}

double ConvergenceTest::dual_infeasibility(const QpModel& model, const Iterate& at,
                                           const Multipliers& mult) {
  model.stationarity(at.grad, at.jac, mult.lambda, mult.z_lower, mult.z_upper, stationarity_);
  return model.num_variables() > 0 ? stationarity_.lpNorm<Eigen::Infinity>() : 0.0;
}

KktMeasures ConvergenceTest::measure(const nlp::ProblemStructure& s, const QpModel& model,
                                     const Iterate& at, const Multipliers& mult) {
  KktMeasures k;
  k.dual = dual_infeasibility(model, at, mult);
  const Vector& lambda = mult.lambda;
  for (Index r = 0; r < s.num_constraints; ++r) {
    if (lambda[r] > 0.0 && finite(s.g_upper[r])) {
      k.complementarity = std::max(k.complementarity, lambda[r] * std::abs(s.g_upper[r] - at.g[r]));
    } else if (lambda[r] < 0.0 && finite(s.g_lower[r])) {
      k.complementarity =
          std::max(k.complementarity, -lambda[r] * std::abs(at.g[r] - s.g_lower[r]));
    }
  }
  for (Index j = 0; j < s.num_variables; ++j) {
    if (mult.z_lower[j] > 0.0) {
      k.complementarity = std::max(k.complementarity, mult.z_lower[j] * (at.x[j] - s.x_lower[j]));
    }
    if (mult.z_upper[j] > 0.0) {
      k.complementarity = std::max(k.complementarity, mult.z_upper[j] * (s.x_upper[j] - at.x[j]));
    }
  }
  const double mult_sum = lambda.lpNorm<1>() + mult.z_lower.lpNorm<1>() + mult.z_upper.lpNorm<1>();
  const double count =
      static_cast<double>(s.num_constraints) + 2.0 * static_cast<double>(s.num_variables);
  k.scale = std::max(100.0, mult_sum / std::max<double>(1.0, count)) / 100.0;
  k.violation = violation_inf(s, at.x, at.g);
  return k;
}

bool ConvergenceTest::decide(const nlp::ProblemStructure& s, const QpModel& model,
                             const Iterate& at, const KktMeasures& kkt, bool elastic, bool stalled,
                             const GpsqpOptions& o, double tolerance, SolveStatus& status,
                             const char*& message) {
  const double sd = kkt.scale;
  const double viol = kkt.violation;
  if (kkt.dual <= tolerance * sd && kkt.complementarity <= tolerance * sd && viol <= tolerance &&
      !elastic) {
    status = SolveStatus::kConverged;
    message = "converged";
    return true;
  }
  const double acc_tol = o.acceptable_tolerance;
  const bool acc =
      kkt.dual <= acc_tol * sd && kkt.complementarity <= acc_tol * sd && viol <= acc_tol;
  acceptable_count_ = acc ? acceptable_count_ + 1 : 0;
  if (acc && (acceptable_count_ >= o.acceptable_iterations || stalled)) {
    status = SolveStatus::kAcceptable;
    message = "acceptable point (progress stalled below the tolerance)";
    return true;
  }
  // Local infeasibility: elastic QPs for 10 iterations without a 1e-6 relative decrease
  // of the l1 violation, at a point stationary for the violation.
  const double viol1 = Globalization::violation_l1(s, at.g);
  if (elastic && viol > acc_tol && viol1 > best_violation_ * (1.0 - 1e-6)) {
    ++infeasible_count_;
  } else {
    infeasible_count_ = 0;
  }
  best_violation_ = std::min(best_violation_, viol1);
  if (infeasible_count_ >= 10 || (elastic && stalled && viol > acc_tol)) {
    if (stalled || violation_stationary(s, model, at)) {
      status = SolveStatus::kInfeasible;
      message =
          "the constraints appear locally infeasible (a stationary point of the "
          "constraint violation)";
      return true;
    }
  }
  return false;
}

// The gradient of sum_i viol_i(x), projected on the bounds, below 1e-4.
bool ConvergenceTest::violation_stationary(const nlp::ProblemStructure& s, const QpModel& model,
                                           const Iterate& at) {
  const auto& jac_row = model.jacobian_rows();
  const auto& jac_col = model.jacobian_cols();
  Vector& gv = violation_gradient_;
  gv.setZero();
  for (std::size_t k = 0; k < jac_row.size(); ++k) {
    const Index r = jac_row[k];
    const double sg = at.g[r] > s.g_upper[r] ? 1.0 : (at.g[r] < s.g_lower[r] ? -1.0 : 0.0);
    gv[jac_col[k]] += sg * at.jac[static_cast<Index>(k)];
  }
  double tv = 0.0;
  for (Index j = 0; j < s.num_variables; ++j) {
    const double gj = gv[j];
    const bool blocked =
        (gj > 0.0 && at.x[j] <= s.x_lower[j]) || (gj < 0.0 && at.x[j] >= s.x_upper[j]);
    if (!blocked) tv = std::max(tv, std::abs(gj));
  }
  return tv <= 1e-4;
}

}  // namespace ppfc::solvers::gpsqp
