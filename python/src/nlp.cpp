// ppfc.Problem (an nlp::Problem whose evaluations are Python callables), ppfc.Solver /
// make_solver (the registered backends) and ppfc.SolveResult. Sign conventions as in
// nlp/include/ppfc/nlp/problem.hpp: L = sigma f + lambda^T g.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/problem.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/nlp/sparsity.hpp"
#include "ppfc/sim/scenario.hpp"

namespace ppfc::python {

using nlp::Index;
using nlp::ProblemError;
using nlp::Vector;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Vector vector_or(const py::object& v, Index n, double fill, const char* what) {
  if (v.is_none()) return Vector::Constant(n, fill);
  const Array a = Array::ensure(v);
  if (!a || a.ndim() != 1 || a.shape(0) != n) {
    throw ProblemError(std::string("ppfc.Problem: ") + what + ": expected " + std::to_string(n) +
                       " values");
  }
  return Eigen::Map<const Vector>(a.data(), n);
}

// A user's (rows, cols) entries in any order; `position` maps them onto the canonical
// pattern (duplicates are summed). Hessian entries above the diagonal are mirrored.
struct UserPattern {
  nlp::SparsityPattern pattern;
  std::vector<Index> position;
};

UserPattern make_pattern(const py::object& structure, Index rows, Index cols, bool lower,
                         const char* what) {
  nlp::PatternBuilder builder(rows, cols);
  if (structure.is_none()) {
    const nlp::SparsityPattern d =
        lower ? nlp::SparsityPattern::dense_lower(cols) : nlp::SparsityPattern::dense(rows, cols);
    for (Index k = 0; k < d.nnz(); ++k) builder.add(d.row[k], d.col[k]);
  } else {
    const auto rc = structure.cast<std::pair<std::vector<Index>, std::vector<Index>>>();
    if (rc.first.size() != rc.second.size()) {
      throw ProblemError(std::string("ppfc.Problem: ") + what + ": rows and cols differ in length");
    }
    for (std::size_t k = 0; k < rc.first.size(); ++k) {
      Index r = rc.first[k], c = rc.second[k];
      if (r < 0 || r >= rows || c < 0 || c >= cols) {
        throw ProblemError(std::string("ppfc.Problem: ") + what + ": entry " + std::to_string(k) +
                           " (" + std::to_string(r) + ", " + std::to_string(c) +
                           ") is outside the " + std::to_string(rows) + " x " +
                           std::to_string(cols) + " matrix");
      }
      if (lower && r < c) std::swap(r, c);
      builder.add(r, c);
    }
  }
  UserPattern p;
  p.pattern = builder.build(p.position);
  return p;
}

class CallbackProblem final : public nlp::Problem {
 public:
  CallbackProblem(const py::object& x0, py::function objective, py::function gradient,
                  const py::object& x_lower, const py::object& x_upper,
                  const py::object& constraints, const py::object& g_lower,
                  const py::object& g_upper, const py::object& jacobian,
                  const py::object& jacobian_structure, const py::object& hessian,
                  const py::object& hessian_structure, const py::object& linear)
      : objective_(std::move(objective)),
        gradient_(std::move(gradient)),
        constraints_(constraints),
        jacobian_(jacobian),
        hessian_(hessian) {
    const Array start = Array::ensure(x0);
    if (!start || start.ndim() != 1) throw ProblemError("ppfc.Problem: x0: expected a 1-d array");
    const Index n = static_cast<Index>(start.shape(0));
    const Index m = g_lower.is_none() ? 0 : static_cast<Index>(py::len(g_lower));
    if (m > 0 && (constraints_.is_none() || jacobian_.is_none())) {
      throw ProblemError("ppfc.Problem: g_lower given: constraints and jacobian are needed");
    }
    s_.num_variables = n;
    s_.num_constraints = m;
    s_.x_initial = Eigen::Map<const Vector>(start.data(), n);
    s_.x_lower = vector_or(x_lower, n, -nlp::kInfinity, "x_lower");
    s_.x_upper = vector_or(x_upper, n, nlp::kInfinity, "x_upper");
    s_.g_lower = vector_or(g_lower, m, -nlp::kInfinity, "g_lower");
    s_.g_upper = vector_or(g_upper, m, nlp::kInfinity, "g_upper");
    jac_ = make_pattern(jacobian_structure, m, n, false, "jacobian_structure");
    s_.jacobian = jac_.pattern;
    s_.linear_constraint.assign(static_cast<std::size_t>(m), false);
    if (!linear.is_none()) {
      for (const Index i : linear.cast<std::vector<Index>>()) {
        if (i < 0 || i >= m)
          throw ProblemError("ppfc.Problem: linear_constraints: row out of range");
        s_.linear_constraint[static_cast<std::size_t>(i)] = true;
      }
    }
    if (!hessian_.is_none()) {
      hess_ = make_pattern(hessian_structure, n, n, true, "hessian_structure");
      s_.hessian_exact = hess_.pattern;
      s_.has_exact_hessian = true;
    }
    nlp::validate_structure(s_);
  }

  const nlp::ProblemStructure& structure() const override { return s_; }

  double objective(const nlp::ConstVectorRef& x) override {
    return call("objective", objective_, x).cast<double>();
  }
  void gradient(const nlp::ConstVectorRef& x, nlp::VectorRef grad) override {
    copy_out("gradient", call("gradient", gradient_, x), grad);
  }
  void constraints(const nlp::ConstVectorRef& x, nlp::VectorRef g) override {
    if (s_.num_constraints > 0) copy_out("constraints", call("constraints", constraints_, x), g);
  }
  void jacobian_values(const nlp::ConstVectorRef& x, nlp::VectorRef values) override {
    if (s_.num_constraints > 0) {
      scatter("jacobian", call("jacobian", jacobian_, x), jac_.position, values);
    }
  }
  void hessian_values(nlp::HessianMode mode, const nlp::ConstVectorRef& x, double sigma,
                      const nlp::ConstVectorRef& lambda, nlp::VectorRef values) override {
    if (mode != nlp::HessianMode::kExact || hessian_.is_none()) {
      throw ProblemError("ppfc.Problem: no Hessian of this kind (give hessian=...)");
    }
    py::object r;
    try {
      r = hessian_(Vector(x), sigma, Vector(lambda));
    } catch (py::error_already_set& e) {
      throw nlp::EvaluationError(std::string("ppfc.Problem: hessian callback raised: ") + e.what());
    }
    scatter("hessian", r, hess_.position, values);
  }

 private:
  // A Python exception in a callback becomes an EvaluationError: the solver reports it
  // (status evaluation_error) with the Python message.
  py::object call(const char* what, const py::object& f, const nlp::ConstVectorRef& x) {
    try {
      return f(Vector(x));
    } catch (py::error_already_set& e) {
      throw nlp::EvaluationError(std::string("ppfc.Problem: ") + what +
                                 " callback raised: " + e.what());
    }
  }
  static Array as_values(const char* what, const py::object& r, Index expected) {
    const Array a = Array::ensure(r);
    if (!a || a.size() != expected) {
      throw nlp::EvaluationError(std::string("ppfc.Problem: ") + what + " returned " +
                                 (a ? std::to_string(a.size()) : std::string("no array of")) +
                                 " values, expected " + std::to_string(expected));
    }
    return a;
  }
  static void copy_out(const char* what, const py::object& r, nlp::VectorRef out) {
    const Array a = as_values(what, r, static_cast<Index>(out.size()));
    out = Eigen::Map<const Vector>(a.data(), out.size());
  }
  static void scatter(const char* what, const py::object& r, const std::vector<Index>& position,
                      nlp::VectorRef out) {
    const Array a = as_values(what, r, static_cast<Index>(position.size()));
    out.setZero();
    for (std::size_t k = 0; k < position.size(); ++k) {
      out[position[k]] += a.data()[k];
    }
  }

  py::function objective_, gradient_;
  py::object constraints_, jacobian_, hessian_;
  nlp::ProblemStructure s_;
  UserPattern jac_, hess_;
};

nlp::SolverOptions solver_options(const py::kwargs& kwargs) {
  nlp::SolverOptions o;
  for (const auto& [key, value] : kwargs) {
    const std::string k = key.cast<std::string>();
    if (k == "tolerance") {
      o.tolerance = value.cast<double>();
    } else if (k == "max_iterations") {
      o.max_iterations = value.cast<int>();
    } else if (k == "time_budget") {
      o.time_budget = value.cast<double>();
    } else if (k == "print_level") {
      o.print_level = value.cast<int>();
    } else if (k == "hessian") {
      const auto name = value.cast<std::string>();
      const auto choice = sim::enum_from_name<nlp::HessianChoice>(name);
      if (!choice) {
        throw py::value_error("hessian: unknown value \"" + name +
                              "\" (known: " + sim::enum_names<nlp::HessianChoice>() + ")");
      }
      o.hessian = *choice;
    } else if (py::isinstance<py::bool_>(value) || py::isinstance<py::int_>(value)) {
      o.backend[k] = value.cast<int>();
    } else if (py::isinstance<py::float_>(value)) {
      o.backend[k] = value.cast<double>();
    } else {
      o.backend[k] = py::str(value).cast<std::string>();
    }
  }
  return o;
}

py::dict counters_dict(const nlp::SolveCounters& c) {
  py::dict d;
  c.for_each([&](const char* name, int value, bool) { d[name] = value; });
  return d;
}

py::dict timers_dict(const nlp::SolveTimers& t) {
  py::dict d;
  t.for_each([&](const char* name, double value) { d[name] = value; });
  return d;
}

void bind_derivative_check(py::module_& m) {
  py::class_<nlp::BlockCheck>(m, "BlockCheck", "One block of a derivative check (nlp::BlockCheck).")
      .def_readonly("block", &nlp::BlockCheck::block)
      .def_readonly("max_abs_error", &nlp::BlockCheck::max_abs_error)
      .def_readonly("max_rel_error", &nlp::BlockCheck::max_rel_error)
      .def_readonly("where", &nlp::BlockCheck::where)
      .def_readonly("analytic", &nlp::BlockCheck::analytic)
      .def_readonly("finite_difference", &nlp::BlockCheck::finite_difference)
      .def_readonly("entries", &nlp::BlockCheck::entries)
      .def_readonly("passed", &nlp::BlockCheck::passed);
  py::class_<nlp::DerivativeReport>(m, "DerivativeReport",
                                    "What check_derivatives found, per block.")
      .def_readonly("blocks", &nlp::DerivativeReport::blocks)
      .def_property_readonly("passed", &nlp::DerivativeReport::passed)
      .def_property_readonly("max_rel_error", &nlp::DerivativeReport::max_rel_error)
      .def("__str__", [](const nlp::DerivativeReport& r) {
        std::ostringstream os;
        r.print(os);
        return os.str();
      });
  m.def(
      "check_derivatives",
      [](nlp::Problem& p, const py::object& x, double step, double tolerance, bool hessian) {
        Vector at = p.structure().x_initial;
        if (!x.is_none()) {
          const Array a = Array::ensure(x);
          if (!a || a.ndim() != 1 || a.shape(0) != at.size()) {
            throw ProblemError("ppfc.check_derivatives: x: expected " + std::to_string(at.size()) +
                               " values");
          }
          at = Eigen::Map<const Vector>(a.data(), at.size());
        }
        nlp::DerivativeCheckOptions o;
        o.step = step;
        o.tolerance = tolerance;
        o.check_hessian = hessian && p.structure().has_exact_hessian;
        return nlp::check_derivatives(p, at, o);
      },
      py::arg("problem"), py::arg("x") = py::none(), py::kw_only(), py::arg("step") = 1e-4,
      py::arg("tolerance") = 1e-6, py::arg("hessian") = true,
      "Central finite differences (Richardson) against the problem's gradient, Jacobian "
      "and exact Hessian of the Lagrangian at x (default: x_initial); relative errors "
      "normwise per block (nlp/derivative_checker.hpp).");
}

}  // namespace

void bind_nlp(py::module_& m) {
  py::class_<nlp::Problem>(m, "NlpProblem",
                           "A nonlinear program min f(x) s.t. g_l <= g(x) <= g_u, "
                           "x_l <= x <= x_u, as every ppfc solver sees it.")
      .def_property_readonly("num_variables", &nlp::Problem::num_variables)
      .def_property_readonly("num_constraints", &nlp::Problem::num_constraints)
      .def_property_readonly("x_initial",
                             [](const nlp::Problem& p) { return p.structure().x_initial; })
      .def_property_readonly("has_exact_hessian",
                             [](const nlp::Problem& p) { return p.structure().has_exact_hessian; })
      .def_property_readonly(
          "has_gauss_newton_hessian",
          [](const nlp::Problem& p) { return p.structure().has_gauss_newton_hessian; })
      .def(
          "objective", [](nlp::Problem& p, const Vector& x) { return p.objective(x); },
          py::arg("x"))
      .def(
          "gradient",
          [](nlp::Problem& p, const Vector& x) {
            Vector g(p.num_variables());
            p.gradient(x, g);
            return g;
          },
          py::arg("x"));

  py::class_<CallbackProblem, nlp::Problem>(
      m, "Problem",
      "An NLP from Python callbacks. Each callback takes x (a numpy copy) and returns a value "
      "or an array: objective(x) -> float, gradient(x) -> (n,), constraints(x) -> (m,), "
      "jacobian(x) -> values in jacobian_structure order, hessian(x, sigma, lam) -> values "
      "of sigma hess f + sum lam_i hess g_i in hessian_structure order (lower triangle; "
      "entries above the diagonal are mirrored; without it, make_solver(..., "
      "hessian='quasi_newton')). Structures "
      "are (rows, cols) index sequences; default: dense. m = len(g_lower).")
      .def(py::init<const py::object&, py::function, py::function, const py::object&,
                    const py::object&, const py::object&, const py::object&, const py::object&,
                    const py::object&, const py::object&, const py::object&, const py::object&,
                    const py::object&>(),
           py::arg("x0"), py::arg("objective"), py::arg("gradient"), py::kw_only(),
           py::arg("x_lower") = py::none(), py::arg("x_upper") = py::none(),
           py::arg("constraints") = py::none(), py::arg("g_lower") = py::none(),
           py::arg("g_upper") = py::none(), py::arg("jacobian") = py::none(),
           py::arg("jacobian_structure") = py::none(), py::arg("hessian") = py::none(),
           py::arg("hessian_structure") = py::none(), py::arg("linear_constraints") = py::none());

  py::class_<nlp::SolveResult>(m, "SolveResult", "What a solve returned (nlp::SolveResult).")
      .def_property_readonly("status",
                             [](const nlp::SolveResult& r) { return nlp::to_string(r.status); })
      .def_property_readonly("succeeded",
                             [](const nlp::SolveResult& r) { return nlp::succeeded(r.status); })
      .def_readonly("message", &nlp::SolveResult::message)
      .def_readonly("x", &nlp::SolveResult::x)
      .def_readonly("objective", &nlp::SolveResult::objective)
      .def_readonly("g", &nlp::SolveResult::g)
      .def_readonly("multipliers", &nlp::SolveResult::lambda,
                    "Constraint multipliers lambda (L = f + lambda^T g).")
      .def_readonly("z_lower", &nlp::SolveResult::z_lower)
      .def_readonly("z_upper", &nlp::SolveResult::z_upper)
      .def_readonly("iterations", &nlp::SolveResult::iterations)
      .def_readonly("wall_time", &nlp::SolveResult::wall_time)
      .def_readonly("constraint_violation", &nlp::SolveResult::constraint_violation)
      .def_readonly("kkt_residual", &nlp::SolveResult::kkt_residual)
      .def_property_readonly("counters",
                             [](const nlp::SolveResult& r) { return counters_dict(r.counters); })
      .def_property_readonly("timers",
                             [](const nlp::SolveResult& r) { return timers_dict(r.timers); })
      .def("__repr__", [](const nlp::SolveResult& r) {
        return "<ppfc.SolveResult " + std::string(nlp::to_string(r.status)) +
               ", f = " + std::to_string(r.objective) + ", " + std::to_string(r.iterations) +
               " iterations>";
      });

  py::class_<nlp::Solver>(m, "Solver", "A solver backend; re-use it for a sequence of solves.")
      .def_property_readonly("name", [](const nlp::Solver& s) { return std::string(s.name()); })
      .def(
          "solve",
          [](nlp::Solver& s, nlp::Problem& p, const nlp::SolveResult* start) {
            nlp::SolveResult r;
            if (start == nullptr) {
              s.solve(p, r, nlp::StartPoint::kProblemInitial);
            } else {
              r = *start;
              s.solve(p, r, nlp::StartPoint::kPrimalDual);
            }
            return r;
          },
          py::arg("problem"), py::arg("start") = nullptr,
          "Solves problem (from its x_initial, or warm-started from a previous SolveResult); "
          "a failed solve is a status, not an exception.");
  m.def(
      "make_solver",
      [](const std::string& name, const py::kwargs& kwargs) {
        auto solver = nlp::make_solver(name, solver_options(kwargs));
        if (const std::string refused = solver->option_problems(); !refused.empty()) {
          throw py::value_error("solver \"" + name + "\": " + refused);
        }
        return solver;
      },
      py::arg("name"),
      "A solver by name (solver_names()). Options: tolerance, max_iterations, time_budget "
      "[s], hessian ('auto', 'exact', 'gauss_newton', 'quasi_newton'), print_level; any "
      "other keyword is a backend option (e.g. mu_strategy='adaptive' for ipopt).");
  m.def("solver_names", &nlp::solver_names, "The registered solver backends.");
  bind_derivative_check(m);
}

}  // namespace ppfc::python
