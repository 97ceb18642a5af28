// ppfc.Expr and ppfc.Constraint: the modelling layer's expressions (nlp/expr.hpp) with
// Python's operators, and the elementary functions (ppfc._ppfc.sin, ...; python/ppfc/
// _expr.py maps them over numpy arrays). Comparisons build constraints as in C++; the
// truth value of either is refused, so that Python's chained `1 <= g <= 3` (which means
// `(1 <= g) and (g <= 3)`) fails loudly instead of dropping its first half.
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ppfc/nlp/expr.hpp"
#include "ppfc/nlp/expr_tape.hpp"

namespace ppfc::python {

using nlp::Expr;
using nlp::ExprConstraint;

namespace {

nlp::ExprVector to_vector(const std::vector<Expr>& v) {
  nlp::ExprVector out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = v[i];
  return out;
}

std::string constraint_repr(const ExprConstraint& c) {
  return "<ppfc.Constraint " + std::to_string(c.lower) + " <= " + nlp::to_string(c.g) +
         " <= " + std::to_string(c.upper) + ">";
}

[[noreturn]] void refuse_truth(const char* what) {
  throw py::type_error(std::string("ppfc.") + what +
                       " has no truth value: write a two-sided constraint as (l <= g) <= u or "
                       "opti.subject_to(l, g, u), not l <= g <= u (Python reads that as "
                       "(l <= g) and (g <= u)); compare a plain numpy object array as "
                       "a.view(ppfc.ExprArray) (numpy casts its comparisons to bool); compare "
                       "expressions with Expr.same");
}

void bind_arithmetic(py::class_<Expr>& c) {
  // (Expr, Expr) and (Expr, float) overloads: py::is_operator returns NotImplemented for
  // anything else (a numpy array), so numpy applies the operator element by element.
  c.def(
       "__add__", [](const Expr& a, const Expr& b) { return a + b; }, py::is_operator())
      .def(
          "__add__", [](const Expr& a, double b) { return a + b; }, py::is_operator())
      .def(
          "__radd__", [](const Expr& a, double b) { return b + a; }, py::is_operator())
      .def(
          "__sub__", [](const Expr& a, const Expr& b) { return a - b; }, py::is_operator())
      .def(
          "__sub__", [](const Expr& a, double b) { return a - b; }, py::is_operator())
      .def(
          "__rsub__", [](const Expr& a, double b) { return b - a; }, py::is_operator())
      .def(
          "__mul__", [](const Expr& a, const Expr& b) { return a * b; }, py::is_operator())
      .def(
          "__mul__", [](const Expr& a, double b) { return a * b; }, py::is_operator())
      .def(
          "__rmul__", [](const Expr& a, double b) { return b * a; }, py::is_operator())
      .def(
          "__truediv__", [](const Expr& a, const Expr& b) { return a / b; }, py::is_operator())
      .def(
          "__truediv__", [](const Expr& a, double b) { return a / b; }, py::is_operator())
      .def(
          "__rtruediv__", [](const Expr& a, double b) { return b / a; }, py::is_operator())
      .def(
          "__pow__", [](const Expr& a, double b) { return nlp::pow(a, b); }, py::is_operator())
      .def(
          "__pow__", [](const Expr& a, const Expr& b) { return nlp::pow(a, b); }, py::is_operator())
      .def(
          "__rpow__", [](const Expr& a, double b) { return nlp::pow(b, a); }, py::is_operator())
      .def("__neg__", [](const Expr& a) { return -a; })
      .def("__pos__", [](const Expr& a) { return a; })
      .def("__abs__", [](const Expr& a) { return nlp::abs(a); });
}

void bind_comparisons(py::class_<Expr>& c) {
  c.def(
       "__le__", [](const Expr& g, double u) { return g <= u; }, py::is_operator())
      .def(
          "__le__", [](const Expr& g, const Expr& h) { return g <= h; }, py::is_operator())
      .def(
          "__ge__", [](const Expr& g, double l) { return g >= l; }, py::is_operator())
      .def(
          "__ge__", [](const Expr& g, const Expr& h) { return g >= h; }, py::is_operator())
      .def(
          "__eq__", [](const Expr& g, double v) { return g == v; }, py::is_operator())
      .def(
          "__eq__", [](const Expr& g, const Expr& h) { return g == h; }, py::is_operator())
      .def("__ne__",
           [](const Expr&, const py::object&) -> ExprConstraint {
             throw py::type_error("ppfc.Expr: != makes no constraint (use ==, <= or >=)");
           })
      .def("__lt__",
           [](const Expr&, const py::object&) -> ExprConstraint {
             throw py::type_error("ppfc.Expr: constraints are non-strict: use <= (not <)");
           })
      .def("__gt__",
           [](const Expr&, const py::object&) -> ExprConstraint {
             throw py::type_error("ppfc.Expr: constraints are non-strict: use >= (not >)");
           })
      .def("__bool__", [](const Expr&) -> bool { refuse_truth("Expr"); })
      .attr("__hash__") = py::none();
}

// The methods numpy's object-array ufuncs call (np.sin(x) calls x.sin() per element).
void bind_ufunc_methods(py::class_<Expr>& c) {
  c.def("sin", [](const Expr& a) { return nlp::sin(a); })
      .def("cos", [](const Expr& a) { return nlp::cos(a); })
      .def("tan", [](const Expr& a) { return nlp::tan(a); })
      .def("arctan", [](const Expr& a) { return nlp::atan(a); })
      .def("arctan2", [](const Expr& y, const Expr& x) { return nlp::atan2(y, x); })
      .def("tanh", [](const Expr& a) { return nlp::tanh(a); })
      .def("exp", [](const Expr& a) { return nlp::exp(a); })
      .def("log", [](const Expr& a) { return nlp::log(a); })
      .def("sqrt", [](const Expr& a) { return nlp::sqrt(a); });
}

// f(double) first: plain numbers give plain numbers; everything else an Expr.
template <typename D, typename E>
void def_unary(py::module_& m, const char* name, D on_double, E on_expr, const char* doc) {
  m.def(name, on_double, py::arg("a"), doc);
  m.def(name, on_expr, py::arg("a"), doc);
}

void bind_functions(py::module_& m) {
  def_unary(
      m, "sqrt", [](double a) { return std::sqrt(a); }, [](const Expr& a) { return nlp::sqrt(a); },
      "sqrt(a)");
  def_unary(
      m, "exp", [](double a) { return std::exp(a); }, [](const Expr& a) { return nlp::exp(a); },
      "exp(a)");
  def_unary(
      m, "log", [](double a) { return std::log(a); }, [](const Expr& a) { return nlp::log(a); },
      "log(a)");
  def_unary(
      m, "sin", [](double a) { return std::sin(a); }, [](const Expr& a) { return nlp::sin(a); },
      "sin(a)");
  def_unary(
      m, "cos", [](double a) { return std::cos(a); }, [](const Expr& a) { return nlp::cos(a); },
      "cos(a)");
  def_unary(
      m, "tan", [](double a) { return std::tan(a); }, [](const Expr& a) { return nlp::tan(a); },
      "tan(a)");
  def_unary(
      m, "atan", [](double a) { return std::atan(a); }, [](const Expr& a) { return nlp::atan(a); },
      "atan(a)");
  def_unary(
      m, "tanh", [](double a) { return std::tanh(a); }, [](const Expr& a) { return nlp::tanh(a); },
      "tanh(a)");
  def_unary(
      m, "square", [](double a) { return a * a; }, [](const Expr& a) { return nlp::square(a); },
      "a^2");
  def_unary(
      m, "abs", [](double a) { return std::abs(a); }, [](const Expr& a) { return nlp::abs(a); },
      "|a| (non-smooth at 0: derivative sign(a))");
  def_unary(
      m, "sign", [](double a) { return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0); },
      [](const Expr& a) { return nlp::sign(a); }, "-1, 0 or 1 (derivative 0)");
  def_unary(
      m, "step", [](double a) { return a >= 0 ? 1.0 : 0.0; },
      [](const Expr& a) { return nlp::step(a); }, "1 for a >= 0, else 0 (derivative 0)");
  m.def(
      "atan2", [](double y, double x) { return std::atan2(y, x); }, py::arg("y"), py::arg("x"));
  m.def(
      "atan2", [](const Expr& y, const Expr& x) { return nlp::atan2(y, x); }, py::arg("y"),
      py::arg("x"), "atan2(y, x) (smooth away from the origin)");
  m.def(
      "pow", [](double a, double b) { return std::pow(a, b); }, py::arg("a"), py::arg("b"));
  m.def(
      "pow", [](const Expr& a, double b) { return nlp::pow(a, b); }, py::arg("a"), py::arg("b"));
  m.def(
      "pow", [](const Expr& a, const Expr& b) { return nlp::pow(a, b); }, py::arg("a"),
      py::arg("b"), "a^b (its derivative in b needs a > 0)");
  m.def(
      "min", [](double a, double b) { return std::min(a, b); }, py::arg("a"), py::arg("b"));
  m.def(
      "max", [](double a, double b) { return std::max(a, b); }, py::arg("a"), py::arg("b"));
  m.def(
      "min", [](const Expr& a, const Expr& b) { return nlp::min(a, b); }, py::arg("a"),
      py::arg("b"), "min(a, b) (non-smooth where a == b)");
  m.def(
      "max", [](const Expr& a, const Expr& b) { return nlp::max(a, b); }, py::arg("a"),
      py::arg("b"), "max(a, b) (non-smooth where a == b)");
  m.def(
      "sum", [](const std::vector<Expr>& v) { return nlp::sum(v); }, py::arg("v"),
      "sum_i v_i (a balanced tree)");
  m.def(
      "sumsqr", [](const std::vector<Expr>& v) { return nlp::sumsqr(to_vector(v)); }, py::arg("v"),
      "sum_i v_i^2 (Opti.minimize makes it a least-squares term)");
  m.def(
      "dot",
      [](const std::vector<Expr>& a, const std::vector<Expr>& b) {
        if (a.size() != b.size()) {
          throw py::value_error("ppfc.dot: sizes differ (" + std::to_string(a.size()) + " and " +
                                std::to_string(b.size()) + ")");
        }
        return nlp::dot(to_vector(a), to_vector(b));
      },
      py::arg("a"), py::arg("b"), "sum_i a_i b_i");
  m.def("node_count", &nlp::node_count, py::arg("e"),
        "Number of distinct nodes of the expression graph.");
}

}  // namespace

void bind_expr(py::module_& m) {
  py::class_<Expr> expr(m, "Expr",
                        "A scalar expression (nlp::Expr): a constant, an Opti variable or "
                        "parameter, or an operation on expressions. + - * / ** and unary -, "
                        "abs(); <=, >= and == build a Constraint. numpy object arrays of "
                        "Expr work with numpy's operators, @, np.sum and np.sin etc.");
  expr.def(py::init<double>(), py::arg("value") = 0.0, "The constant `value`.")
      .def_property_readonly("is_constant", [](const Expr& e) { return e.is_constant(); })
      .def("same", &Expr::same, py::arg("other"), "The same node (not structural equality).")
      .def("__float__",
           [](const Expr& e) {
             if (!e.is_constant()) {
               throw py::type_error("ppfc.Expr: " + nlp::to_string(e) +
                                    " is not a constant (Opti.value evaluates it)");
             }
             return e.constant_value();
           })
      .def("__str__", [](const Expr& e) { return nlp::to_string(e); })
      .def("__repr__", [](const Expr& e) { return "<ppfc.Expr " + nlp::to_string(e) + ">"; });
  bind_arithmetic(expr);
  bind_comparisons(expr);
  bind_ufunc_methods(expr);
  py::implicitly_convertible<double, Expr>();
  py::implicitly_convertible<int, Expr>();

  py::class_<ExprConstraint>(m, "Constraint",
                             "lower <= g <= upper (lower == upper: an equality), made by "
                             "comparing expressions; (l <= g) <= u is two-sided.")
      .def_readonly("g", &ExprConstraint::g)
      .def_readonly("lower", &ExprConstraint::lower)
      .def_readonly("upper", &ExprConstraint::upper)
      .def(
          "__le__", [](const ExprConstraint& c, double u) { return c <= u; }, py::is_operator())
      .def(
          "__ge__", [](const ExprConstraint& c, double l) { return c >= l; }, py::is_operator())
      .def("__bool__", [](const ExprConstraint&) -> bool { refuse_truth("Constraint"); })
      .def("__repr__", &constraint_repr);

  bind_functions(m);
}

}  // namespace ppfc::python
