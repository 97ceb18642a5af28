// Opti: from expressions to a CompositeProblem of expression components.
#include "ppfc/nlp/opti.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace ppfc::nlp {
namespace {

// The terms of the sums (and differences) at the top of e, with their signs.
void collect_terms(const Expr& e, double sign, std::vector<std::pair<double, Expr>>& out) {
  if (e.op() == ExprOp::kAdd || e.op() == ExprOp::kSub) {
    collect_terms(e.a(), sign, out);
    collect_terms(e.b(), e.op() == ExprOp::kAdd ? sign : -sign, out);
  } else if (e.op() == ExprOp::kNeg) {
    collect_terms(e.a(), -sign, out);
  } else {
    out.emplace_back(sign, e);
  }
}

// r with weight w if `term` is w * square(r), w > 0.
bool as_square(double sign, const Expr& term, double& weight, Expr& r) {
  if (term.op() == ExprOp::kSquare && sign > 0) {
    weight = 1.0;
    r = term.a();
    return true;
  }
  if (term.op() == ExprOp::kMul && term.a().is_constant() && term.b().op() == ExprOp::kSquare &&
      sign * term.a().constant_value() > 0) {
    weight = sign * term.a().constant_value();
    r = term.b().a();
    return true;
  }
  return false;
}

Vector append(const Vector& v, const Vector& tail) {
  Vector out(v.size() + tail.size());
  out << v, tail;
  return out;
}

}  // namespace

void Opti::require_not_built(const char* what) const {
  if (problem_) {
    throw std::logic_error(std::string("Opti::") + what +
                           ": the problem is built; describe everything before problem()");
  }
}

ExprVector Opti::variable(const std::string& name, const Vector& lower, const Vector& upper,
                          const Vector& initial) {
  require_not_built("variable");
  if (lower.size() != upper.size() || lower.size() != initial.size()) {
    throw ProblemError("Opti::variable '" + name + "': bounds and initial values differ in size");
  }
  for (const auto& n : set_names_) {
    if (n == name) throw ProblemError("Opti::variable: the name '" + name + "' is taken");
  }
  const Index offset = num_variables();
  set_names_.push_back(name);
  set_offsets_.push_back(offset);
  lower_ = append(lower_, lower);
  upper_ = append(upper_, upper);
  initial_ = append(initial_, initial);
  ExprVector x(lower.size());
  for (Index i = 0; i < lower.size(); ++i) x[i] = Expr::variable(offset + i);
  return x;
}

ExprVector Opti::variable(const std::string& name, Index n, double lower, double upper,
                          const Vector& initial) {
  const Vector x0 = initial.size() == 0 ? Vector::Zero(n) : initial;
  return variable(name, Vector::Constant(n, lower), Vector::Constant(n, upper), x0);
}

Expr Opti::scalar_variable(const std::string& name, double lower, double upper, double initial) {
  return variable(name, Vector::Constant(1, lower), Vector::Constant(1, upper),
                  Vector::Constant(1, initial))[0];
}

ExprVector Opti::parameter(const std::string& name, const Vector& value) {
  require_not_built("parameter");
  if (!parameter_names_.emplace(name, num_parameters()).second) {
    throw ProblemError("Opti::parameter: the name '" + name + "' is taken");
  }
  ExprVector p(value.size());
  for (Index i = 0; i < value.size(); ++i) {
    p[i] = Expr::parameter(num_parameters());
    parameters_->push_back(value[i]);
  }
  return p;
}

Expr Opti::scalar_parameter(const std::string& name, double value) {
  return parameter(name, Vector::Constant(1, value))[0];
}

void Opti::minimize(const Expr& f) {
  require_not_built("minimize");
  objective_ = f;
}

void Opti::subject_to(const ExprConstraint& c) {
  require_not_built("subject_to");
  if (!(c.lower <= c.upper)) {
    throw ProblemError("Opti::subject_to: lower bound above the upper one for " + to_string(c.g));
  }
  rows_.push_back({c.g, c.lower, c.upper});
}

void Opti::subject_to(double lower, const ExprVector& g, double upper) {
  for (Index i = 0; i < g.size(); ++i) subject_to(ExprConstraint{g[i], lower, upper});
}

int Opti::symbol_index(const Expr& e, ExprOp kind, const char* what) const {
  if (e.op() != kind) {
    throw std::invalid_argument(std::string("Opti::") + what + ": " + to_string(e) + " is not a " +
                                (kind == ExprOp::kVariable ? "variable" : "parameter"));
  }
  return e.node().index;
}

void Opti::set_value(const Expr& parameter, double value) {
  (*parameters_)[symbol_index(parameter, ExprOp::kParameter, "set_value")] = value;
  if (problem_) problem_->invalidate_point();
}

void Opti::set_value(const ExprVector& parameter, const Vector& value) {
  if (parameter.size() != value.size())
    throw std::invalid_argument("Opti::set_value: sizes differ");
  for (Index i = 0; i < value.size(); ++i) set_value(parameter[i], value[i]);
}

void Opti::set_initial(const Expr& variable, double value) {
  initial_[symbol_index(variable, ExprOp::kVariable, "set_initial")] = value;
  if (problem_) problem_->set_initial_point(initial_);
}

void Opti::set_initial(const ExprVector& variable, const Vector& value) {
  if (variable.size() != value.size()) {
    throw std::invalid_argument("Opti::set_initial: sizes differ");
  }
  for (Index i = 0; i < value.size(); ++i) set_initial(variable[i], value[i]);
}

void Opti::add_to(CompositeProblem& problem) const {
  for (std::size_t s = 0; s < set_names_.size(); ++s) {
    const Index begin = set_offsets_[s];
    const Index size =
        (s + 1 < set_offsets_.size() ? set_offsets_[s + 1] : num_variables()) - begin;
    problem.add_variables(VariableSet(set_names_[s], lower_.segment(begin, size),
                                      upper_.segment(begin, size), initial_.segment(begin, size)));
  }
  const ExpressionContext context{static_cast<int>(num_variables()), parameters_};
  // Objective: least-squares residuals and the rest.
  std::vector<std::pair<double, Expr>> terms;
  collect_terms(objective_, 1.0, terms);
  std::vector<Expr> residuals, others;
  for (const auto& [sign, term] : terms) {
    double w = 0.0;
    Expr r;
    if (recognize_least_squares_ && as_square(sign, term, w, r)) {
      residuals.push_back(w == 1.0 ? r : std::sqrt(w) * r);
    } else if (!term.is_zero()) {
      others.push_back(sign > 0 ? term : -term);
    }
  }
  if (!residuals.empty()) {
    problem.add_cost(std::make_shared<ExpressionResidual>(prefix_ + "_least_squares", set_names_,
                                                          residuals, context));
  }
  if (!others.empty()) {
    problem.add_cost(
        std::make_shared<ExpressionCost>(prefix_ + "_objective", set_names_, sum(others), context));
  }
  // Constraints: the rows affine in x, and the others.
  std::vector<Expr> g[2];
  std::vector<double> lo[2], hi[2];
  for (const Row& row : rows_) {
    bool affine = true;
    for (const Expr& d : gradient(row.g).value) affine = affine && !depends_on_variables(d);
    const int k = affine ? 0 : 1;
    g[k].push_back(row.g);
    lo[k].push_back(row.lower);
    hi[k].push_back(row.upper);
  }
  const char* suffix[2] = {"_linear", "_nonlinear"};
  for (int k = 0; k < 2; ++k) {
    if (g[k].empty()) continue;
    const Eigen::Map<const Vector> l(lo[k].data(), static_cast<Index>(lo[k].size()));
    const Eigen::Map<const Vector> u(hi[k].data(), static_cast<Index>(hi[k].size()));
    problem.add_constraints(std::make_shared<ExpressionConstraints>(
        prefix_ + suffix[k], set_names_, g[k], Vector(l), Vector(u), context));
  }
}

CompositeProblem Opti::build() const {
  CompositeProblem problem;
  add_to(problem);
  problem.finalize();
  return problem;
}

CompositeProblem& Opti::problem() {
  if (!problem_) problem_ = std::make_unique<CompositeProblem>(build());
  return *problem_;
}

SolveResult Opti::solve(const std::string& solver, const SolverOptions& options) {
  return make_solver(solver, options)->solve(problem());
}

double Opti::value(const Expr& e, const ConstVectorRef& x) const {
  if (x.size() != num_variables()) {
    throw std::invalid_argument("Opti::value: x has size " + std::to_string(x.size()) + ", not " +
                                std::to_string(num_variables()));
  }
  Tape tape({e}, static_cast<int>(num_variables()), static_cast<int>(num_parameters()), 0);
  double out = 0.0;
  tape.evaluate(x.data(), parameters_->data(), nullptr, &out);
  return out;
}

Vector Opti::value(const ExprVector& e, const ConstVectorRef& x) const {
  Vector out(e.size());
  for (Index i = 0; i < e.size(); ++i) out[i] = value(e[i], x);
  return out;
}

}  // namespace ppfc::nlp
