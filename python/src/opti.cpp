// ppfc._ppfc._Opti (nlp::Opti: expressions to a CompositeProblem) and ppfc.CompositeProblem.
// The Python class ppfc.Opti (python/ppfc/_opti.py) wraps _Opti: it gives variables and
// parameters as numpy object arrays and picks the constraint forms; here every vector is a
// sequence of Expr and every size is checked with a message naming the call and argument.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "ppfc/nlp/composite_problem.hpp"
#include "ppfc/nlp/opti.hpp"

namespace ppfc::python {

using nlp::Expr;
using nlp::Index;
using nlp::Opti;
using nlp::ProblemError;
using nlp::Vector;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A number (repeated n times) or n numbers.
Vector values(const py::object& v, Index n, const std::string& what) {
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) {
    return Vector::Constant(n, v.cast<double>());
  }
  const Array a = Array::ensure(v);
  if (a && a.ndim() == 0) return Vector::Constant(n, *a.data());
  if (!a || a.ndim() != 1 || a.size() != n) {
    throw ProblemError("ppfc.Opti." + what + ": expected a number or " + std::to_string(n) +
                       " values, got " +
                       (a ? std::to_string(a.size()) + " values" : std::string("no numbers")));
  }
  return Eigen::Map<const Vector>(a.data(), n);
}

nlp::ExprVector to_vector(const std::vector<Expr>& v) {
  nlp::ExprVector out(static_cast<Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out[static_cast<Index>(i)] = v[i];
  return out;
}

std::vector<Expr> from_vector(const nlp::ExprVector& v) {
  return {v.data(), v.data() + v.size()};
}

Vector sized(const Vector& v, std::size_t n, const char* what) {
  if (static_cast<std::size_t>(v.size()) != n) {
    throw ProblemError(std::string("ppfc.Opti.") + what + ": " + std::to_string(n) +
                       " expressions but " + std::to_string(v.size()) + " values");
  }
  return v;
}

std::vector<std::string> component_names(const auto& components) {
  std::vector<std::string> names;
  for (const auto& c : components) names.push_back(c->name());
  return names;
}

}  // namespace

void bind_opti(py::module_& m) {
  py::class_<nlp::CompositeProblem, nlp::Problem>(
      m, "CompositeProblem",
      "An NLP assembled from variable sets, cost terms and constraint sets "
      "(nlp::CompositeProblem); Opti.problem is one.")
      .def_property_readonly(
          "cost_names", [](const nlp::CompositeProblem& p) { return component_names(p.costs()); })
      .def_property_readonly("constraint_set_names", [](const nlp::CompositeProblem& p) {
        return component_names(p.constraint_sets());
      });

  py::class_<Opti>(m, "_Opti", "nlp::Opti; use ppfc.Opti (python/ppfc/_opti.py).")
      .def(py::init<std::string>(), py::arg("prefix") = "opti")
      .def(
          "variable",
          [](Opti& o, const std::string& name, Index n, const py::object& lower,
             const py::object& upper, const py::object& initial) {
            if (n < 1) {
              throw ProblemError("ppfc.Opti.variable '" + name + "': n = " + std::to_string(n) +
                                 ", expected at least 1");
            }
            const std::string what = "variable '" + name + "': ";
            return from_vector(o.variable(name, values(lower, n, what + "lower"),
                                          values(upper, n, what + "upper"),
                                          values(initial, n, what + "init")));
          },
          py::arg("name"), py::arg("n"), py::arg("lower"), py::arg("upper"), py::arg("init"))
      .def(
          "parameter",
          [](Opti& o, const std::string& name, const Vector& value) {
            return from_vector(o.parameter(name, value));
          },
          py::arg("name"), py::arg("value"))
      .def("minimize", &Opti::minimize, py::arg("f"))
      .def("subject_to", py::overload_cast<const nlp::ExprConstraint&>(&Opti::subject_to),
           py::arg("constraint"))
      .def(
          "subject_to_rows",
          [](Opti& o, const std::vector<Expr>& g, const py::object& lower,
             const py::object& upper) {
            const auto n = static_cast<Index>(g.size());
            const Vector l = values(lower, n, "subject_to: lower");
            const Vector u = values(upper, n, "subject_to: upper");
            for (Index i = 0; i < n; ++i) {
              o.subject_to(nlp::ExprConstraint{g[static_cast<std::size_t>(i)], l[i], u[i]});
            }
          },
          py::arg("g"), py::arg("lower"), py::arg("upper"))
      .def("set_recognize_least_squares", &Opti::set_recognize_least_squares, py::arg("on"))
      .def(
          "set_value",
          [](Opti& o, const std::vector<Expr>& p, const Vector& v) {
            o.set_value(to_vector(p), sized(v, p.size(), "set_value"));
          },
          py::arg("parameters"), py::arg("values"))
      .def(
          "set_initial",
          [](Opti& o, const std::vector<Expr>& x, const Vector& v) {
            o.set_initial(to_vector(x), sized(v, x.size(), "set_initial"));
          },
          py::arg("variables"), py::arg("values"))
      .def(
          "value",
          [](const Opti& o, const std::vector<Expr>& e, const Vector& x) {
            return o.value(to_vector(e), x);
          },
          py::arg("expressions"), py::arg("x"))
      .def_property_readonly("problem", &Opti::problem, py::return_value_policy::reference_internal)
      .def_property_readonly("num_variables", &Opti::num_variables)
      .def_property_readonly("num_parameters", &Opti::num_parameters)
      .def_property_readonly("num_constraints", &Opti::num_constraints)
      .def_property_readonly("variable_set_names", &Opti::variable_set_names);
}

}  // namespace ppfc::python
