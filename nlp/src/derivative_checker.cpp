#include "ppfc/nlp/derivative_checker.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>

namespace ppfc::nlp {

bool DerivativeReport::passed() const {
  return std::all_of(blocks.begin(), blocks.end(), [](const BlockCheck& b) { return b.passed; });
}

double DerivativeReport::max_rel_error() const {
  double e = 0.0;
  for (const auto& b : blocks) e = std::max(e, b.max_rel_error);
  return e;
}

void DerivativeReport::print(std::ostream& os) const {
  os << std::left << std::setw(32) << "block" << std::right << std::setw(9) << "entries"
     << std::setw(13) << "max abs" << std::setw(13) << "max rel"
     << "  result  worst at\n";
  for (const auto& b : blocks) {
    os << std::left << std::setw(32) << b.block << std::right << std::setw(9) << b.entries
       << std::scientific << std::setprecision(2) << std::setw(13) << b.max_abs_error
       << std::setw(13) << b.max_rel_error << std::defaultfloat << "  "
       << (b.passed ? "ok    " : "FAILED") << "  " << b.where << "\n";
  }
}

namespace {

void record(BlockCheck& b, double analytic, double fd, const std::string& row,
            const std::string& col) {
  double abs = std::abs(analytic - fd);
  if (std::isnan(abs)) abs = kInfinity;  // a NaN derivative is the worst error
  if (b.entries == 0 || abs > b.max_abs_error) {
    b.max_abs_error = abs;
    b.where = "(" + row + ", " + col + ")";
    b.analytic = analytic;
    b.finite_difference = fd;
  }
  b.scale = std::max(b.scale, std::abs(fd));
  b.max_rel_error = b.max_abs_error / std::max(1.0, b.scale);
  ++b.entries;
}

}  // namespace

DerivativeReport check_derivatives(Problem& problem, const ConstVectorRef& x0,
                                   const DerivativeCheckOptions& opt) {
  const ProblemStructure& s = problem.structure();
  const Index n = s.num_variables, m = s.num_constraints;
  if (x0.size() != n) {
    throw ProblemError("check_derivatives: point of size " + std::to_string(x0.size()) +
                       ", expected " + std::to_string(n));
  }
  DerivativeReport report;
  Vector x = x0;
  // Central difference of F along x_j, with Richardson extrapolation
  // D = (4 D(h/2) - D(h)) / 3 when asked.
  Vector fp, fm, d1;
  auto central = [&](Index j, Vector& out, auto&& F) {
    const double h = opt.step * std::max(1.0, std::abs(x0[j]));
    auto diff = [&](double step, Vector& d) {
      fp.resize(out.size());
      fm.resize(out.size());
      x[j] = x0[j] + step;
      F(x, fp);
      x[j] = x0[j] - step;
      F(x, fm);
      x[j] = x0[j];
      d = (fp - fm) / (2 * step);
    };
    diff(h, out);
    if (opt.richardson) {
      diff(0.5 * h, d1);
      out = (4.0 * d1 - out) / 3.0;
    }
  };

  if (opt.check_gradient) {
    BlockCheck b;
    b.block = "gradient";
    Vector grad(n);
    problem.gradient(x0, grad);
    Vector dv(1);
    for (Index j = 0; j < n; ++j) {
      central(j, dv, [&](const Vector& at, Vector& out) { out[0] = problem.objective(at); });
      record(b, grad[j], dv[0], "f", problem.variable_name(j));
    }
    b.passed = b.max_rel_error <= opt.tolerance;
    report.blocks.push_back(b);
  }

  if (opt.check_jacobian && m > 0) {
    Matrix analytic;
    Vector values(s.jacobian.nnz());
    problem.jacobian_values(x0, values);
    scatter_to_dense(s.jacobian, {values.data(), static_cast<std::size_t>(values.size())},
                     analytic);
    Matrix fd(m, n);
    Vector col(m);
    for (Index j = 0; j < n; ++j) {
      central(j, col, [&](const Vector& at, Vector& out) { problem.constraints(at, out); });
      fd.col(j) = col;
    }
    // One block per constraint set; entries outside the pattern must be zero.
    std::map<std::string, BlockCheck> blocks;
    std::vector<std::string> order;
    for (Index i = 0; i < m; ++i) {
      const std::string name = "jacobian:" + problem.constraint_block(i);
      if (blocks.find(name) == blocks.end()) {
        blocks[name].block = name;
        order.push_back(name);
      }
      BlockCheck& b = blocks[name];
      for (Index j = 0; j < n; ++j) {
        record(b, analytic(i, j), fd(i, j), problem.constraint_name(i), problem.variable_name(j));
      }
    }
    for (const auto& name : order) {
      BlockCheck& b = blocks[name];
      b.passed = b.max_rel_error <= opt.tolerance;
      report.blocks.push_back(b);
    }
  }

  if (opt.check_hessian && opt.hessian_mode != HessianMode::kNone && s.offers(opt.hessian_mode)) {
    Vector lambda = opt.lambda;
    if (lambda.size() != m) {
      lambda.resize(m);
      for (Index i = 0; i < m; ++i) lambda[i] = 0.5 + 0.37 * std::sin(1.0 + 3.0 * i);
    }
    const SparsityPattern& hp = s.hessian(opt.hessian_mode);
    Vector values(hp.nnz());
    problem.hessian_values(opt.hessian_mode, x0, opt.sigma, lambda, values);
    Matrix analytic;
    scatter_to_dense(hp, {values.data(), static_cast<std::size_t>(values.size())}, analytic, true);
    // Gradient of the Lagrangian: sigma grad f + J^T lambda.
    Vector jac(s.jacobian.nnz());
    auto lagrangian_gradient = [&](const Vector& at, Vector& out) {
      Vector grad(n);
      problem.gradient(at, grad);
      out = opt.sigma * grad;
      if (m > 0) {
        problem.jacobian_values(at, jac);
        for (Index k = 0; k < s.jacobian.nnz(); ++k) {
          const auto uk = static_cast<std::size_t>(k);
          out[s.jacobian.col[uk]] += lambda[s.jacobian.row[uk]] * jac[k];
        }
      }
    };
    Matrix fd(n, n);
    Vector col(n);
    for (Index j = 0; j < n; ++j) {
      central(j, col, [&](const Vector& at, Vector& out) { lagrangian_gradient(at, out); });
      fd.col(j) = col;
    }
    BlockCheck b;
    b.block = std::string("hessian:") + to_string(opt.hessian_mode);
    for (Index j = 0; j < n; ++j) {
      for (Index i = j; i < n; ++i) {
        record(b, analytic(i, j), 0.5 * (fd(i, j) + fd(j, i)), problem.variable_name(i),
               problem.variable_name(j));
      }
    }
    b.passed = b.max_rel_error <= opt.tolerance;
    report.blocks.push_back(b);
  }
  return report;
}

}  // namespace ppfc::nlp
