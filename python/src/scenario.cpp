// ppfc.Scenario (load, modify, save: JSON text or dicts, the strict reader's checks on
// every change) and ppfc.OcpProblem (one PPFC OCP instance from an `ocp eval` problem
// file, docs/ocp-eval.md).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <string>

#include "bindings.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::python {

namespace {

// Merges `patch` (RFC 7386) over the scenario's resolved JSON and reads the result, so
// every default and check applies as to a file.
sim::Scenario patched(const sim::Scenario& s, const nlohmann::json& patch) {
  nlohmann::json j = nlohmann::json::parse(sim::to_json(s));
  j.merge_patch(patch);
  return sim::parse_scenario(j.dump(), "<patched scenario>");
}

struct OcpInstance {
  sim::OcpProblemFile file;
  std::unique_ptr<problems::PpfcOcp> ocp;
};

// As `ppfc ocp eval` builds it (apps/ppfc/cmd_ocp.cpp).
std::shared_ptr<OcpInstance> load_ocp(const std::filesystem::path& path) {
  auto in = std::make_shared<OcpInstance>();
  in->file = sim::load_ocp_problem(path);
  const sim::Scenario& sc = in->file.scenario;
  in->ocp = std::make_unique<problems::PpfcOcp>(sim::make_chain(sc), sim::make_path(sc), sc.ocp,
                                                sim::make_cost_terms(sc));
  try {
    in->ocp->set_state({in->file.q, in->file.qd, in->file.u0, in->file.k0});
  } catch (const std::invalid_argument& e) {
    throw sim::ScenarioError(path.string() + ": state: " + e.what());
  }
  return in;
}

py::dict evaluate(OcpInstance& in, const py::object& mu_in) {
  const Eigen::VectorXd mu = mu_in.is_none() ? in.file.mu : mu_in.cast<Eigen::VectorXd>();
  if (mu.size() != in.ocp->num_inputs()) {
    throw py::value_error("mu: expected " + std::to_string(in.ocp->num_inputs()) +
                          " values (n hp), got " + std::to_string(mu.size()));
  }
  const auto e = in.ocp->evaluate(mu);
  py::dict terms;
  for (std::size_t t = 0; t < e.term_names.size(); ++t) {
    terms[py::str(e.term_names[t])] = e.term_values[static_cast<Eigen::Index>(t)];
  }
  py::dict out;
  out["formulation"] = problems::to_string(in.ocp->options().formulation);
  out["hp"] = in.ocp->horizon();
  out["terms"] = terms;
  out["total"] = e.total;
  out["gradient"] = e.gradient;
  out["segments"] = in.ocp->frozen_segments();
  out["tool_positions"] = Eigen::MatrixXd(e.tool_positions.transpose());
  out["tool_axes"] = Eigen::MatrixXd(e.tool_axes.transpose());
  out["q"] = Eigen::MatrixXd(e.q.transpose());
  out["qd"] = Eigen::MatrixXd(e.qd.transpose());
  return out;
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<sim::Scenario>(m, "Scenario",
                            "Every parameter of one closed-loop run (docs/scenario.md). "
                            "Scenario() is the embedded bio-printing case.")
      .def(py::init(&sim::default_scenario))
      .def_static(
          "load", [](const std::filesystem::path& p) { return sim::load_scenario(p); },
          py::arg("path"),
          "Reads a scenario file (strict: unknown keys, wrong types and bad values raise "
          "ScenarioError naming the file and key).")
      .def_static(
          "from_json",
          [](const std::string& text, const std::filesystem::path& base) {
            return sim::parse_scenario(text, "<json>", base);
          },
          py::arg("text"), py::arg("base_directory") = std::filesystem::path(),
          "Parses JSON text; relative file names are resolved against base_directory.")
      .def_static(
          "from_dict",
          [](const py::object& d, const std::filesystem::path& base) {
            return sim::parse_scenario(json_dumps(d), "<dict>", base);
          },
          py::arg("data"), py::arg("base_directory") = std::filesystem::path(),
          "As from_json, from a dict.")
      .def("to_json", &sim::to_json, "The resolved scenario as JSON (every field).")
      .def(
          "to_dict", [](const sim::Scenario& s) { return json_loads(sim::to_json(s)); },
          "The resolved scenario as a dict (every field).")
      .def(
          "save",
          [](const sim::Scenario& s, const std::filesystem::path& p) { sim::write_scenario(s, p); },
          py::arg("path"), "Writes to_json() to a file.")
      .def(
          "patched",
          [](const sim::Scenario& s, const py::object& patch) {
            return patched(s, nlohmann::json::parse(json_dumps(patch)));
          },
          py::arg("patch"),
          "A copy with `patch` (a dict, RFC 7386 merge patch) merged over to_dict(), read "
          "again with every check: s.patched({'ocp': {'v_d': 0.004}}).")
      .def_readwrite("name", &sim::Scenario::name)
      .def_readwrite("description", &sim::Scenario::description)
      .def_property(
          "duration", [](const sim::Scenario& s) { return s.simulation.duration; },
          [](sim::Scenario& s, double d) {
            s = patched(s, nlohmann::json{{"simulation", {{"duration", d}}}});
          },
          "simulation.duration [s] (checked when set).")
      .def_property(
          "solver", [](const sim::Scenario& s) { return s.solver.name; },
          [](sim::Scenario& s, const std::string& name) {
            s = patched(s, nlohmann::json{{"solver", {{"name", name}}}});
          },
          "solver.name: the OCP's solver backend.")
      .def(
          py::pickle([](const sim::Scenario& s) { return sim::to_json(s); },
                     [](const std::string& text) { return sim::parse_scenario(text, "<pickle>"); }))
      .def("__repr__", [](const sim::Scenario& s) {
        return "<ppfc.Scenario " + s.name + ": " + s.solver.name + ", " +
               std::to_string(s.simulation.duration) + " s>";
      });

  py::class_<OcpInstance, std::shared_ptr<OcpInstance>>(
      m, "OcpProblem",
      "One PPFC OCP instance from an `ppfc ocp eval` problem file (docs/ocp-eval.md).")
      .def_static("load", &load_ocp, py::arg("path"))
      .def("evaluate", &evaluate, py::arg("mu") = py::none(),
           "What `ppfc ocp eval` prints, as a dict: terms, total, gradient (d J / d mu), "
           "segments, tool_positions and tool_axes (hp, 3), q and qd (hp, n). mu: the "
           "decision vector (n hp); default: the file's.")
      .def_property_readonly("mu", [](const OcpInstance& in) { return in.file.mu; })
      .def_property_readonly("horizon", [](const OcpInstance& in) { return in.ocp->horizon(); })
      .def_property_readonly("num_inputs",
                             [](const OcpInstance& in) { return in.ocp->num_inputs(); })
      .def_property_readonly("term_names",
                             [](const OcpInstance& in) { return in.ocp->term_names(); })
      .def_property_readonly(
          "problem", [](OcpInstance& in) -> nlp::Problem& { return in.ocp->problem(); },
          py::return_value_policy::reference_internal,
          "The NLP the solvers see (with the segments as last frozen), for make_solver().");
}

}  // namespace ppfc::python
