#pragma once
// The parts of the Python module ppfc (python/src/*.cpp), each binding one area; module.cpp
// calls them in dependency order. docs/python.md documents the Python API.
#include <pybind11/pybind11.h>

#include <string>

namespace ppfc::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_kinematics(py::module_& m);
void bind_nlp(py::module_& m);
void bind_expr(py::module_& m);
void bind_opti(py::module_& m);
void bind_scenario(py::module_& m);
void bind_simulate(py::module_& m);
void bind_control(py::module_& m);
void bind_campaign(py::module_& m);

// A JSON text as a Python object (json.loads): summaries and scenarios become dicts.
py::object json_loads(const std::string& text);
std::string json_dumps(const py::object& value);

}  // namespace ppfc::python
