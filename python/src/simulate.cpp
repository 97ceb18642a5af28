// ppfc.simulate: the closed loop of a scenario, as `ppfc simulate` runs it; the log as
// numpy arrays (one row per control period, docs/simulation.md's CSV columns), the
// summary as a dict (summary.json), and with out=... the same files as the CLI.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ppfc/plot/run_plots.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::python {

namespace {

struct Simulation {
  py::dict log;
  py::dict summary;
  std::string table;
  bool completed = false;
  std::string outcome;
};

template <class F>
Eigen::VectorXd column(const std::vector<sim::PeriodRecord>& r, F&& f) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(r.size()));
  for (std::size_t k = 0; k < r.size(); ++k) v[static_cast<Eigen::Index>(k)] = f(r[k]);
  return v;
}

template <class F>
Eigen::MatrixXd rows(const std::vector<sim::PeriodRecord>& r, Eigen::Index cols, F&& f) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r.size()), cols);
  for (std::size_t k = 0; k < r.size(); ++k) m.row(static_cast<Eigen::Index>(k)) = f(r[k]);
  return m;
}

template <class F>
std::vector<std::string> strings(const std::vector<sim::PeriodRecord>& r, F&& f) {
  std::vector<std::string> v;
  v.reserve(r.size());
  for (const auto& x : r) v.emplace_back(f(x));
  return v;
}

py::dict log_arrays(const std::vector<sim::PeriodRecord>& r, Eigen::Index n) {
  using R = sim::PeriodRecord;
  py::dict d;
  d["time"] = column(r, [](const R& x) { return x.time; });
  d["q"] = rows(r, n, [](const R& x) { return x.q.transpose(); });
  d["qd"] = rows(r, n, [](const R& x) { return x.qd.transpose(); });
  d["position"] = rows(r, 3, [](const R& x) { return x.position.transpose(); });
  d["axis"] = rows(r, 3, [](const R& x) { return x.axis.transpose(); });
  d["desired_point"] = rows(r, 3, [](const R& x) { return x.desired_point.transpose(); });
  d["desired_axis"] = rows(r, 3, [](const R& x) { return x.desired_axis.transpose(); });
  d["segment"] = column(r, [](const R& x) { return static_cast<double>(x.segment); });
  d["lambda"] = column(r, [](const R& x) { return x.lambda; });
  d["arc_length"] = column(r, [](const R& x) { return x.arc_length; });
  d["height_valid"] = column(r, [](const R& x) { return x.height_valid ? 1.0 : 0.0; });
  d["height_measured"] = column(r, [](const R& x) { return x.height_measured; });
  d["height_true"] = column(r, [](const R& x) { return x.height_true; });
  d["lateral_error"] = column(r, [](const R& x) { return x.lateral_error; });
  d["axis_error_deg"] = column(r, [](const R& x) { return x.axis_error_deg; });
  d["height_error"] = column(r, [](const R& x) { return x.height_error; });
  d["tool_speed"] = column(r, [](const R& x) { return x.tool_speed; });
  d["arc_length_rate"] = column(r, [](const R& x) { return x.arc_length_rate; });
  d["solve_time"] = column(r, [](const R& x) { return x.solve_time; });
  d["iterations"] = column(r, [](const R& x) { return static_cast<double>(x.iterations); });
  d["outer_iterations"] =
      column(r, [](const R& x) { return static_cast<double>(x.outer_iterations); });
  d["limited_joints"] = column(r, [](const R& x) { return static_cast<double>(x.limited_joints); });
  d["normal_velocity"] = column(r, [](const R& x) { return x.normal_velocity; });
  d["contact_force"] = column(r, [](const R& x) { return x.contact_force; });
  d["solve_status"] = strings(r, [](const R& x) { return x.solve_status; });
  d["mode"] = strings(r, [](const R& x) { return control::to_string(x.mode); });
  d["event"] = strings(r, [](const R& x) { return x.event; });
  d["fault"] = strings(r, [](const R& x) { return x.fault; });
  return d;
}

// log.csv, summary.json, scenario.json, path.csv and the plots, as `ppfc simulate --out`.
void write_outputs(const std::filesystem::path& out, const sim::ClosedLoop& loop,
                   const sim::Scenario& scenario, const sim::RunSummary& summary) {
  std::filesystem::create_directories(out);
  sim::write_records_csv(loop.records(), out / "log.csv");
  sim::write_text_file(out / "summary.json", sim::summary_json(summary));
  sim::write_text_file(out / "scenario.json",
                       sim::to_json(sim::resolved_scenario(scenario, loop.world().chain)));
  sim::write_text_file(out / "path.csv", problems::format_path_csv(loop.world().path));
  std::string message;
  (void)plot::write_run_plots(loop.records(), loop.world(), scenario, summary, out, message);
  if (!message.empty()) {
    PyErr_WarnEx(PyExc_RuntimeWarning, ("ppfc.simulate: " + message).c_str(), 1);
  }
}

Simulation simulate(const py::object& scenario_or_path, const std::optional<std::string>& out,
                    const std::optional<std::string>& solver,
                    const std::optional<std::string>& controller, bool external, bool timing) {
  std::string source;
  sim::Scenario scenario;
  if (py::isinstance<sim::Scenario>(scenario_or_path)) {
    scenario = scenario_or_path.cast<sim::Scenario>();
  } else {
    source = py::str(scenario_or_path).cast<std::string>();
    scenario = sim::load_scenario(source);
  }
  sim::RunOptions ro;
  ro.record_timing = timing;
  ro.external_off = !external;
  if (solver) ro.solver = *solver;
  if (controller) ro.controller = sim::parse_enum<sim::ControllerKind>(*controller, "controller");
  if (!ro.solver.empty()) scenario.solver.name = ro.solver;
  if (ro.controller) scenario.controller.kind = *ro.controller;
  if (ro.external_off) scenario.external_controller.kind = sim::ExternalControllerKind::kNone;
  std::optional<sim::ClosedLoop> loop;
  try {
    loop.emplace(scenario, ro);
  } catch (const sim::ScenarioError& e) {
    if (source.empty()) throw;
    throw sim::ScenarioError(source + ": " + e.what());
  }
  sim::RunSummary summary;
  {
    // A run takes seconds to minutes; other Python threads (a Dask worker's) go on.
    py::gil_scoped_release release;
    summary = loop->run();
  }
  Simulation s;
  s.log = log_arrays(loop->records(), loop->world().chain.num_joints());
  s.summary = json_loads(sim::summary_json(summary));
  s.table = sim::summary_table(summary);
  s.completed = summary.completed;
  s.outcome = summary.outcome;
  if (out) write_outputs(*out, *loop, scenario, summary);
  return s;
}

}  // namespace

void bind_simulate(py::module_& m) {
  py::class_<Simulation>(m, "Simulation", "The outcome of ppfc.simulate.")
      .def_readonly("log", &Simulation::log,
                    "dict of numpy arrays, one row per control period (the log.csv columns; "
                    "q, qd: (periods, n); position, axis, desired_point, desired_axis: "
                    "(periods, 3); solve_status, mode, event, fault: lists of str)")
      .def_readonly("summary", &Simulation::summary, "summary.json as a dict")
      .def_readonly("table", &Simulation::table, "the summary table the CLI prints")
      .def_readonly("completed", &Simulation::completed)
      .def_readonly("outcome", &Simulation::outcome);
  m.def("simulate", &simulate, py::arg("scenario"), py::arg("out") = py::none(), py::kw_only(),
        py::arg("solver") = py::none(), py::arg("controller") = py::none(),
        py::arg("external") = true, py::arg("timing") = true,
        "Runs the closed loop of a Scenario (or a scenario file's path) as `ppfc simulate` "
        "does. out: a folder for log.csv, summary.json, scenario.json, path.csv and the "
        "plots (the CLI's --out). solver ('gpsqp' | 'ipopt'), controller ('ppfc' | "
        "'tracking'), external=False (--no-external), timing=False (--no-timing: solve "
        "times written as 0, outputs bit-identical between runs).");
}

}  // namespace ppfc::python
