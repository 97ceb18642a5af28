#pragma once
// Opti: a CasADi-style builder that turns the maths into an nlp problem.
//
//   nlp::Opti opti;
//   auto x = opti.variable("x", 4, 1.0, 5.0, nlp::Vector::Constant(4, 1.0));
//   opti.minimize(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]);
//   opti.subject_to(x[0] * x[1] * x[2] * x[3] >= 25);
//   opti.subject_to(nlp::sumsqr(x) == 40);
//   nlp::SolveResult r = opti.solve("ipopt");
//
// Each variable() is one VariableSet (bounds, initial values); parameter() makes values
// that change between solves (set_value) without rebuilding anything. The objective is
// split at its sums: terms c * square(r) (c > 0 constant, including pow(r, 2)) become the
// residuals of one least-squares term (so HessianMode::kGaussNewton is offered), the
// others one cost term. Constraints are grouped into one set of the rows affine in x
// (is_linear) and one of the others. Every component depends on all variable sets.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ppfc/nlp/composite_problem.hpp"
#include "ppfc/nlp/expr.hpp"
#include "ppfc/nlp/expr_components.hpp"
#include "ppfc/nlp/solver.hpp"

namespace ppfc::nlp {

class Opti {
 public:
  // `prefix` names the components ("<prefix>_objective", ...), so that two Opti can
  // add to one problem.
  explicit Opti(std::string prefix = "opti") : prefix_(std::move(prefix)) {}

  // --- describing -----------------------------------------------------------------------
  // A vector variable set with bounds and initial values (sizes n).
  ExprVector variable(const std::string& name, const Vector& lower, const Vector& upper,
                      const Vector& initial);
  // n variables with scalar bounds and initial values.
  ExprVector variable(const std::string& name, Index n, double lower = -kInfinity,
                      double upper = kInfinity, const Vector& initial = Vector());
  // One scalar variable.
  Expr scalar_variable(const std::string& name, double lower = -kInfinity, double upper = kInfinity,
                       double initial = 0.0);
  ExprVector parameter(const std::string& name, const Vector& value);
  Expr scalar_parameter(const std::string& name, double value);

  void minimize(const Expr& f);
  // One constraint (one row): from comparisons, `x0 * x1 >= 25`, `1 <= g <= 3`, `h == 0`.
  void subject_to(const ExprConstraint& c);
  // Rows lower <= g_i <= upper.
  void subject_to(double lower, const ExprVector& g, double upper);
  // Whether the objective's sums of squares become a least-squares term (default true).
  void set_recognize_least_squares(bool on) { recognize_least_squares_ = on; }

  // --- between solves (no rebuild) -------------------------------------------------------
  void set_value(const Expr& parameter, double value);
  void set_value(const ExprVector& parameter, const Vector& value);
  // Initial value of a variable (in the problem too, once it is built).
  void set_initial(const Expr& variable, double value);
  void set_initial(const ExprVector& variable, const Vector& value);

  // --- problems ------------------------------------------------------------------------
  // Adds the variable sets and the expression components to `problem` (not yet
  // finalised), so that hand-written components can join them; call
  // problem.invalidate_point() after set_value when the problem is not problem().
  void add_to(CompositeProblem& problem) const;
  // A new, finalised problem of its own (movable).
  CompositeProblem build() const;
  // The problem this Opti keeps (built on first use; set_value and set_initial update it).
  CompositeProblem& problem();
  SolveResult solve(const std::string& solver, const SolverOptions& options = {});

  // --- reading results -------------------------------------------------------------------
  // e evaluated at x (a vector of all variables) and the current parameter values.
  double value(const Expr& e, const ConstVectorRef& x) const;
  Vector value(const ExprVector& e, const ConstVectorRef& x) const;
  Index num_variables() const { return static_cast<Index>(lower_.size()); }
  Index num_parameters() const { return static_cast<Index>(parameters_->size()); }
  Index num_constraints() const { return static_cast<Index>(rows_.size()); }
  const std::vector<std::string>& variable_set_names() const { return set_names_; }

 private:
  struct Row {
    Expr g;
    double lower, upper;
  };
  int symbol_index(const Expr& e, ExprOp kind, const char* what) const;
  void require_not_built(const char* what) const;

  std::string prefix_;
  std::vector<std::string> set_names_;
  std::vector<Index> set_offsets_;
  Vector lower_, upper_, initial_;
  std::shared_ptr<std::vector<double>> parameters_ = std::make_shared<std::vector<double>>();
  std::map<std::string, int> parameter_names_;
  Expr objective_ = Expr(0.0);
  std::vector<Row> rows_;
  bool recognize_least_squares_ = true;
  std::unique_ptr<CompositeProblem> problem_;
};

}  // namespace ppfc::nlp
