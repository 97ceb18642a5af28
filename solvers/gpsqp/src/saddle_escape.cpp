// gpsqp: leaving a degenerate KKT point along negative curvature (second-order escape).
//
// An active-set SQP stops where the multipliers have the right signs. Where an active
// constraint's multiplier is zero (a degenerate KKT point) that point can be a saddle:
// HS33 from its standard start keeps x2 = 0 by symmetry and stops at (0, 0, 2), where
// moving x2 off its bound (multiplier 0) along the sphere x1^2 + x2^2 + x3^2 = 4 lowers f.
// First-order information cannot see it; the Lagrangian's curvature on the tangent space
// of the strongly active constraints can (second-order necessary conditions, Nocedal &
// Wright theorem 12.5). Dense and allocating: it runs at most `saddle_escapes` times per
// solve, at a converged point, with exact Hessians only (never on the OCP's Gauss-Newton
// path).
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "sqp_phases.hpp"

namespace ppfc::solvers::gpsqp {

namespace {

struct Activity {
  Matrix strong;               // n x k: normals of the constraints that must stay active
  Matrix weak;                 // n x w: degenerate ones, oriented to their feasible side
  Matrix row_normals;          // n x k: the strong rows' normals (bounds stay exact via Z)
  std::vector<Index> rows;     // the strong rows
  std::vector<double> target;  // their active bound
};

bool near(double v, double bound) {
  return finite(bound) && std::abs(v - bound) <= 1e-7 * std::max(1.0, std::abs(bound));
}

Activity activity(const nlp::ProblemStructure& s, const QpModel& model, const Iterate& at,
                  const Multipliers& mult) {
  const Index n = s.num_variables;
  const Index m = s.num_constraints;
  const double mtol = 1e-7 * std::max(1.0, at.grad.lpNorm<Eigen::Infinity>());
  Matrix jac = Matrix::Zero(m, n);
  const auto& jr = model.jacobian_rows();
  const auto& jc = model.jacobian_cols();
  for (std::size_t k = 0; k < jr.size(); ++k) jac(jr[k], jc[k]) += at.jac[static_cast<Index>(k)];
  std::vector<Vector> strong, weak, row_normals;
  Activity a;
  for (Index j = 0; j < n; ++j) {
    const bool lo = near(at.x[j], s.x_lower[j]);
    const bool hi = near(at.x[j], s.x_upper[j]);
    if (!lo && !hi) continue;
    Vector e = Vector::Zero(n);
    e[j] = lo ? 1.0 : -1.0;
    const double z = lo ? mult.z_lower[j] : mult.z_upper[j];
    ((lo && hi) || std::abs(z) > mtol ? strong : weak).push_back(e);
  }
  for (Index r = 0; r < m; ++r) {
    const bool lo = near(at.g[r], s.g_lower[r]);
    const bool hi = near(at.g[r], s.g_upper[r]);
    if (!lo && !hi) continue;
    const Vector normal = jac.row(r).transpose();
    if ((lo && hi) || std::abs(mult.lambda[r]) > mtol) {
      strong.push_back(normal);
      row_normals.push_back(normal);
      a.rows.push_back(r);
      a.target.push_back(lo ? s.g_lower[r] : s.g_upper[r]);
    } else {
      weak.push_back(lo ? Vector(normal) : Vector(-normal));
    }
  }
  a.strong.setZero(n, static_cast<Index>(strong.size()));
  for (std::size_t i = 0; i < strong.size(); ++i) a.strong.col(static_cast<Index>(i)) = strong[i];
  a.weak.setZero(n, static_cast<Index>(weak.size()));
  for (std::size_t i = 0; i < weak.size(); ++i) a.weak.col(static_cast<Index>(i)) = weak[i];
  a.row_normals.setZero(n, static_cast<Index>(row_normals.size()));
  for (std::size_t i = 0; i < row_normals.size(); ++i)
    a.row_normals.col(static_cast<Index>(i)) = row_normals[i];
  return a;
}

// Whether an active constraint has a zero multiplier; allocates nothing.
bool degenerate(const nlp::ProblemStructure& s, const Iterate& at, const Multipliers& mult) {
  const double mtol = 1e-7 * std::max(1.0, at.grad.lpNorm<Eigen::Infinity>());
  for (Index j = 0; j < s.num_variables; ++j) {
    const bool lo = near(at.x[j], s.x_lower[j]);
    const bool hi = near(at.x[j], s.x_upper[j]);
    if (lo != hi && std::abs(lo ? mult.z_lower[j] : mult.z_upper[j]) <= mtol) return true;
  }
  for (Index r = 0; r < s.num_constraints; ++r) {
    const bool lo = near(at.g[r], s.g_lower[r]);
    const bool hi = near(at.g[r], s.g_upper[r]);
    if (lo != hi && std::abs(mult.lambda[r]) <= mtol) return true;
  }
  return false;
}

}  // namespace

bool escape_saddle(Evaluator& eval, const nlp::ProblemStructure& s, QpModel& model,
                   const Iterate& at, const Multipliers& mult, Vector& x_out) {
  const Index n = s.num_variables;
  if (n == 0 || !degenerate(s, at, mult)) return false;
  const Activity a = activity(s, model, at, mult);
  if (a.weak.cols() == 0) return false;  // not degenerate: the multipliers decide
  // Z: an orthonormal basis of the tangent space of the strongly active constraints.
  Matrix z;
  if (a.strong.cols() == 0) {
    z = Matrix::Identity(n, n);
  } else {
    Eigen::JacobiSVD<Matrix> svd(a.strong.transpose(), Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    const double stol = 1e-10 * std::max(1.0, sv.size() > 0 ? sv[0] : 0.0);
    Index rank = 0;
    for (Index i = 0; i < sv.size(); ++i) rank += sv[i] > stol ? 1 : 0;
    if (rank >= n) return false;
    z = svd.matrixV().rightCols(n - rank);
  }
  // The Lagrangian's Hessian at (x, lambda) (lower triangle, symmetrised).
  model.evaluate_hessian(eval, at.x, mult.lambda, false);
  Matrix h = Matrix::Zero(n, n);
  const auto& hr = model.hessian_rows();
  const auto& hc = model.hessian_cols();
  const Vector& hv = model.hessian_values();
  for (std::size_t k = 0; k < hr.size(); ++k) {
    h(hr[k], hc[k]) += hv[static_cast<Index>(k)];
    if (hr[k] != hc[k]) h(hc[k], hr[k]) += hv[static_cast<Index>(k)];
  }
  Eigen::SelfAdjointEigenSolver<Matrix> es(z.transpose() * h * z);
  const double curvature = es.eigenvalues()[0];
  const double hscale = std::max(1.0, h.cwiseAbs().maxCoeff());
  if (!(curvature < -1e-6 * hscale)) return false;
  Vector d = z * es.eigenvectors().col(0);
  // The degenerate constraints must stay feasible to first order: d or -d.
  const double wtol = 1e-9;
  auto feasible = [&](const Vector& dir) {
    return a.weak.cols() == 0 || (a.weak.transpose() * dir).minCoeff() >= -wtol;
  };
  if (!feasible(d)) d = -d;
  if (!feasible(d)) return false;
  // Along x + t d, back onto the strongly active rows by simplified Newton (their normals
  // at x), clipped to the bounds; the first t, from a tenth of |x|, that lowers f without
  // adding violation is taken. f's first-order change is zero there (KKT point).
  const double violation0 = ConvergenceTest::violation_inf(s, at.x, at.g);
  const Index k = static_cast<Index>(a.rows.size());
  const Eigen::CompleteOrthogonalDecomposition<Matrix> cod(a.row_normals.transpose());
  Vector g(s.num_constraints), x(n), residual(k);
  for (double t = 0.1 * std::max(1.0, at.x.lpNorm<Eigen::Infinity>()); t > 1e-6; t *= 0.5) {
    x = at.x + t * d;
    for (int newton = 0; newton < 5 && k > 0; ++newton) {
      eval.constraints(x, g);
      for (Index i = 0; i < k; ++i) residual[i] = g[a.rows[uz(i)]] - a.target[uz(i)];
      if (residual.lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + at.x.lpNorm<Eigen::Infinity>()))
        break;
      x -= cod.solve(residual);
    }
    for (Index j = 0; j < n; ++j) x[j] = std::clamp(x[j], s.x_lower[j], s.x_upper[j]);
    eval.constraints(x, g);
    const double f = eval.objective(x);
    const double violation = ConvergenceTest::violation_inf(s, x, g);
    if (f < at.f - 1e-10 * (1.0 + std::abs(at.f)) && violation <= std::max(violation0, 1e-9)) {
      x_out = x;
      return true;
    }
  }
  return false;
}

}  // namespace ppfc::solvers::gpsqp
