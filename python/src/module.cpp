// The Python module ppfc._ppfc (re-exported by python/ppfc/__init__.py), and the mapping
// of ppfc's C++ exceptions to Python ones: every ppfc error type becomes a subclass of
// ppfc.Error (itself a RuntimeError) carrying the C++ message unchanged.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "ppfc/kinematics/error.hpp"
#include "ppfc/nlp/types.hpp"
#include "ppfc/sim/scenario.hpp"

namespace ppfc::python {

void bind_errors(py::module_& m) {
  static py::exception<std::runtime_error> error(m, "Error", PyExc_RuntimeError);
  error.doc() = "Base class of ppfc's errors; str(e) is the C++ message.";
  py::register_exception<kinematics::KinematicsError>(m, "KinematicsError", error.ptr());
  py::register_exception<nlp::ProblemError>(m, "ProblemError", error.ptr());
  py::register_exception<nlp::EvaluationError>(m, "EvaluationError", error.ptr());
  py::register_exception<sim::ScenarioError>(m, "ScenarioError", error.ptr());
}

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

std::string json_dumps(const py::object& value) {
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

}  // namespace ppfc::python

PYBIND11_MODULE(_ppfc, m) {
  m.doc() = "ppfc: predictive path-following control on surfaces (C++ core).";
  ppfc::python::bind_errors(m);
  ppfc::python::bind_kinematics(m);
  ppfc::python::bind_nlp(m);
  ppfc::python::bind_expr(m);
  ppfc::python::bind_opti(m);
  ppfc::python::bind_scenario(m);
  ppfc::python::bind_simulate(m);
  ppfc::python::bind_control(m);
  ppfc::python::bind_campaign(m);
}
