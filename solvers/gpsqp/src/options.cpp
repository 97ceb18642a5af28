// gpsqp: options from SolverOptions::backend, and the Jacobian block detection.
#include <numeric>
#include <stdexcept>
#include <string>
#include <variant>

#include "gpsqp_internal.hpp"
#include "ppfc/solvers/gpsqp.hpp"

namespace ppfc::solvers {

namespace {

using Value = std::variant<int, double, std::string>;

double as_double(const std::string& name, const Value& v) {
  if (const auto* i = std::get_if<int>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) return *d;
  throw std::invalid_argument("gpsqp option '" + name + "' expects a number");
}

int as_int(const std::string& name, const Value& v) {
  if (const auto* i = std::get_if<int>(&v)) return *i;
  throw std::invalid_argument("gpsqp option '" + name + "' expects an integer");
}

bool as_bool(const std::string& name, const Value& v) {
  if (const auto* i = std::get_if<int>(&v)) {
    if (*i == 0 || *i == 1) return *i == 1;
  } else if (const auto* s = std::get_if<std::string>(&v)) {
    if (*s == "yes" || *s == "true") return true;
    if (*s == "no" || *s == "false") return false;
  }
  throw std::invalid_argument("gpsqp option '" + name + "' expects yes/no (or 1/0)");
}

std::string as_string(const std::string& name, const Value& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw std::invalid_argument("gpsqp option '" + name + "' expects a string");
}

void positive(const std::string& name, double v) {
  if (!(v > 0.0)) throw std::invalid_argument("gpsqp option '" + name + "' must be > 0");
}

}  // namespace

GpsqpOptions parse_gpsqp_options(const SolverOptions& options) {
  GpsqpOptions o;
  for (const auto& [name, v] : options.backend) {
    if (name == "linear_solver") {
      const std::string s = as_string(name, v);
      if (s == "auto") {
        o.linear_solver = GpsqpOptions::LinearSolver::kAuto;
      } else if (s == "dense") {
        o.linear_solver = GpsqpOptions::LinearSolver::kDense;
      } else if (s == "sparse" || s == "cholmod") {
        o.linear_solver = GpsqpOptions::LinearSolver::kSparse;
      } else if (s == "structured") {
        o.linear_solver = GpsqpOptions::LinearSolver::kStructured;
      } else {
        throw std::invalid_argument("gpsqp option 'linear_solver': unknown value '" + s +
                                    "' (auto, dense, sparse, structured)");
      }
    } else if (name == "structured_min_stages") {
      o.structured_min_stages = as_int(name, v);
    } else if (name == "sparse_threshold") {
      o.sparse_threshold = as_int(name, v);
    } else if (name == "sparse_max_density") {
      o.sparse_max_density = as_double(name, v);
    } else if (name == "cauchy_step") {
      const std::string s = as_string(name, v);
      if (s == "auto") {
        o.cauchy_step = GpsqpOptions::CauchyStep::kAuto;
      } else if (s == "always") {
        o.cauchy_step = GpsqpOptions::CauchyStep::kAlways;
      } else if (s == "never") {
        o.cauchy_step = GpsqpOptions::CauchyStep::kNever;
      } else {
        throw std::invalid_argument("gpsqp option 'cauchy_step': unknown value '" + s +
                                    "' (auto, always, never)");
      }
    } else if (name == "qp_method") {
      const std::string s = as_string(name, v);
      if (s == "active_set") {
        o.qp_method = GpsqpOptions::QpMethod::kActiveSet;
      } else if (s == "gradient_projection") {
        o.qp_method = GpsqpOptions::QpMethod::kGradientProjection;
      } else {
        throw std::invalid_argument("gpsqp option 'qp_method': unknown value '" + s +
                                    "' (active_set, gradient_projection)");
      }
    } else if (name == "max_qp_iterations") {
      o.max_qp_iterations = as_int(name, v);
    } else if (name == "bland_after") {
      o.bland_after = as_int(name, v);
    } else if (name == "feasibility_tolerance") {
      o.feasibility_tolerance = as_double(name, v);
    } else if (name == "dependency_tolerance") {
      o.dependency_tolerance = as_double(name, v);
    } else if (name == "multiplier_tolerance") {
      o.multiplier_tolerance = as_double(name, v);
    } else if (name == "acceptable_tolerance") {
      o.acceptable_tolerance = as_double(name, v);
    } else if (name == "acceptable_iterations") {
      o.acceptable_iterations = as_int(name, v);
    } else if (name == "armijo") {
      o.armijo = as_double(name, v);
    } else if (name == "backtrack") {
      o.backtrack = as_double(name, v);
    } else if (name == "min_step") {
      o.min_step = as_double(name, v);
    } else if (name == "penalty_initial") {
      o.penalty_initial = as_double(name, v);
    } else if (name == "relative_shift") {
      o.relative_shift = as_bool(name, v);
    } else if (name == "saddle_escapes") {
      o.saddle_escapes = as_int(name, v);
    } else if (name == "row_penalties") {
      o.row_penalties = as_bool(name, v);
    } else if (name == "elastic_penalty") {
      o.elastic_penalty = as_double(name, v);
    } else if (name == "elastic_regularization") {
      o.elastic_regularization = as_double(name, v);
    } else if (name == "second_order_correction") {
      o.second_order_correction = as_bool(name, v);
    } else if (name == "regularization_min") {
      o.regularization_min = as_double(name, v);
    } else if (name == "regularization_max") {
      o.regularization_max = as_double(name, v);
    } else if (name == "bfgs_damping") {
      o.bfgs_damping = as_double(name, v);
    } else if (name == "gauss_newton_secant") {
      o.gauss_newton_secant = as_bool(name, v);
    } else if (name == "equality_elimination") {
      const std::string s = as_string(name, v);
      if (s == "auto") {
        o.equality_elimination = GpsqpOptions::EqualityElimination::kAuto;
      } else if (s == "never") {
        o.equality_elimination = GpsqpOptions::EqualityElimination::kNever;
      } else {
        throw std::invalid_argument("gpsqp option 'equality_elimination': unknown value '" + s +
                                    "' (auto, never)");
      }
    } else {
      throw std::invalid_argument("unknown gpsqp option '" + name + "'");
    }
  }
  return o;
}

namespace gpsqp {

// Range checks shared by the constructor and the parser.
void check_options(const SolverOptions& so, const GpsqpOptions& o) {
  positive("tolerance", so.tolerance);
  if (so.max_iterations < 0) throw std::invalid_argument("max_iterations must be >= 0");
  if (o.sparse_threshold < 0) throw std::invalid_argument("gpsqp option 'sparse_threshold' < 0");
  if (o.structured_min_stages < 0) {
    throw std::invalid_argument("gpsqp option 'structured_min_stages' < 0");
  }
  if (!(o.sparse_max_density >= 0.0 && o.sparse_max_density <= 1.0)) {
    throw std::invalid_argument("gpsqp option 'sparse_max_density' must be in [0, 1]");
  }
  if (o.max_qp_iterations < 0) throw std::invalid_argument("gpsqp option 'max_qp_iterations' < 0");
  if (o.saddle_escapes < 0) throw std::invalid_argument("gpsqp option 'saddle_escapes' < 0");
  if (o.bland_after < 0) throw std::invalid_argument("gpsqp option 'bland_after' < 0");
  positive("feasibility_tolerance", o.feasibility_tolerance);
  positive("dependency_tolerance", o.dependency_tolerance);
  positive("multiplier_tolerance", o.multiplier_tolerance);
  positive("acceptable_tolerance", o.acceptable_tolerance);
  if (o.acceptable_iterations < 1) {
    throw std::invalid_argument("gpsqp option 'acceptable_iterations' must be >= 1");
  }
  if (!(o.armijo > 0.0 && o.armijo < 0.5)) {
    throw std::invalid_argument("gpsqp option 'armijo' must be in (0, 0.5)");
  }
  if (!(o.backtrack > 0.0 && o.backtrack < 1.0)) {
    throw std::invalid_argument("gpsqp option 'backtrack' must be in (0, 1)");
  }
  positive("min_step", o.min_step);
  if (!(o.penalty_initial >= 0.0)) throw std::invalid_argument("gpsqp 'penalty_initial' < 0");
  positive("elastic_penalty", o.elastic_penalty);
  positive("elastic_regularization", o.elastic_regularization);
  positive("regularization_min", o.regularization_min);
  if (!(o.regularization_max > o.regularization_min)) {
    throw std::invalid_argument("gpsqp option 'regularization_max' must exceed regularization_min");
  }
  if (!(o.bfgs_damping >= 0.0 && o.bfgs_damping < 1.0)) {
    throw std::invalid_argument("gpsqp option 'bfgs_damping' must be in [0, 1)");
  }
}

}  // namespace gpsqp

ConstraintBlocks find_constraint_blocks(const nlp::SparsityPattern& jacobian) {
  using gpsqp::uz;
  const Index m = jacobian.rows;
  const Index n = jacobian.cols;
  std::vector<Index> parent(uz(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](Index i) {
    while (parent[uz(i)] != i) {
      parent[uz(i)] = parent[uz(parent[uz(i)])];
      i = parent[uz(i)];
    }
    return i;
  };
  std::vector<Index> first_var(uz(m), -1);
  for (Index k = 0; k < jacobian.nnz(); ++k) {
    const Index r = jacobian.row[uz(k)];
    const Index c = jacobian.col[uz(k)];
    if (first_var[uz(r)] < 0) {
      first_var[uz(r)] = c;
    } else {
      const Index a = root(first_var[uz(r)]);
      const Index b = root(c);
      if (a != b) parent[uz(b)] = a;
    }
  }
  ConstraintBlocks out;
  out.row_block.assign(uz(m), -1);
  out.variable_block.assign(uz(n), -1);
  std::vector<Index> block_of_root(uz(n), -1);
  for (Index r = 0; r < m; ++r) {
    if (first_var[uz(r)] < 0) continue;  // an empty row belongs to no block
    const Index rt = root(first_var[uz(r)]);
    if (block_of_root[uz(rt)] < 0) {
      block_of_root[uz(rt)] = out.count++;
      out.rows_in_block.push_back(0);
      out.variables_in_block.push_back(0);
    }
    out.row_block[uz(r)] = block_of_root[uz(rt)];
    ++out.rows_in_block[uz(block_of_root[uz(rt)])];
  }
  std::vector<bool> used(uz(n), false);
  for (Index k = 0; k < jacobian.nnz(); ++k) used[uz(jacobian.col[uz(k)])] = true;
  for (Index j = 0; j < n; ++j) {
    if (!used[uz(j)]) continue;
    const Index b = block_of_root[uz(root(j))];
    out.variable_block[uz(j)] = b;
    ++out.variables_in_block[uz(b)];
  }
  return out;
}

}  // namespace ppfc::solvers
