// ppfc.Controller: the PPFC controller of a scenario (OCP, solver, external controller,
// safety limits as a ClosedLoop builds them) for a user's own loop around a real robot
// or another simulator: one step() per control period.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "chain_handle.hpp"
#include "ppfc/control/controller.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::python {

namespace {

class ControllerHandle {
 public:
  ControllerHandle(sim::Scenario scenario, const std::optional<std::string>& solver)
      : scenario_(std::move(scenario)), world_(sim::build_world(scenario_)) {
    const std::string name = solver.value_or(scenario_.solver.name);
    auto ocp = std::make_shared<problems::PpfcOcp>(world_.chain, world_.path, scenario_.ocp,
                                                   sim::make_cost_terms(scenario_));
    auto backend = nlp::make_solver(name, sim::make_solver_options(scenario_.solver));
    if (const std::string refused = backend->option_problems(); !refused.empty()) {
      throw sim::ScenarioError("solver.backend: solver \"" + name +
                               "\" refuses its options: " + refused);
    }
    controller_ = std::make_unique<control::PpfcController>(
        std::move(ocp), std::move(backend), sim::make_external_controller(scenario_),
        sim::make_controller_options(scenario_));
    m_.q = world_.q0;
    m_.qd = Eigen::VectorXd::Zero(world_.q0.size());
  }

  // Copies into the kept Measurement (no allocation once sized) and times update() alone.
  const Eigen::VectorXd& step(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& qd,
                              const std::optional<double>& reading, double reading_age) {
    const Eigen::Index n = world_.q0.size();
    if (q.size() != n || qd.size() != n) {
      throw py::value_error("Controller.step: q and qd need " + std::to_string(n) +
                            " values each, got " + std::to_string(q.size()) + " and " +
                            std::to_string(qd.size()));
    }
    m_.time = t;
    m_.q = q;
    m_.qd = qd;
    m_.process.reading_valid = reading.has_value();
    m_.process.reading = reading.value_or(0.0);
    m_.process.reading_age = reading_age;
    m_.process.reading_stale = reading_age > 0.0;
    const nlp::Stopwatch watch;
    const Eigen::VectorXd& cmd = controller_->update(m_);
    last_step_ = watch.seconds();
    return cmd;
  }

  py::dict status() const {
    const control::ControlStatus& s = controller_->status();
    py::dict d;
    d["mode"] = control::to_string(s.mode);
    d["solve_status"] = nlp::to_string(s.solve_status);
    d["message"] = s.message;
    d["solve_time"] = s.solve_time;
    d["iterations"] = s.iterations;
    d["outer_iterations"] = s.outer_iterations;
    d["segment"] = s.tracked.k;
    d["arc_length"] = s.tracked.arc_length;
    d["normal_velocity"] = s.normal_velocity;
    d["limited_joints"] = s.limited_joints;
    d["speed_capped"] = s.speed_capped;
    d["solve_failed"] = s.solve_failed;
    d["stop_reason"] = std::string(s.stop_reason);
    return d;
  }

  const sim::World& world() const { return world_; }
  const sim::Scenario& scenario() const { return scenario_; }
  const control::PpfcController& controller() const { return *controller_; }
  double last_step() const { return last_step_; }

 private:
  sim::Scenario scenario_;
  sim::World world_;
  std::unique_ptr<control::PpfcController> controller_;
  control::Measurement m_;
  double last_step_ = 0.0;
};

}  // namespace

void bind_control(py::module_& m) {
  py::class_<ControllerHandle>(
      m, "Controller",
      "The PPFC controller of a scenario (its robot, path, OCP, solver, external controller "
      "and controller sections), for your own loop: call step() once per control period "
      "(scenario ocp.dt) with the measured joint state and process reading; send the "
      "returned joint velocities to the robot.")
      .def(py::init<sim::Scenario, const std::optional<std::string>&>(), py::arg("scenario"),
           py::arg("solver") = py::none())
      .def("step", &ControllerHandle::step, py::arg("t"), py::arg("q"), py::arg("qd"),
           py::arg("reading") = py::none(), py::arg("reading_age") = 0.0,
           "One control period: measured time t [s], joint positions q and velocities qd, "
           "the process sensor's reading (layer height [m] or force [N]; None: no valid "
           "reading) and its age [s] (> 0: stale). Returns the joint-velocity command.")
      .def_property_readonly(
          "status", &ControllerHandle::status,
          "The last step's status: mode, solve_status, message, solve_time [s], iterations, "
          "segment, arc_length [m], normal_velocity [m/s], limited_joints, stop_reason, ...")
      .def_property_readonly("finished",
                             [](const ControllerHandle& c) { return c.controller().finished(); })
      .def_property_readonly(
          "last_step_seconds", &ControllerHandle::last_step,
          "Wall time of the last step's C++ update (without the Python call around it) [s].")
      .def_property_readonly(
          "q0", [](const ControllerHandle& c) { return c.world().q0; },
          "The scenario's start configuration (simulation.start).")
      .def_property_readonly("dt", [](const ControllerHandle& c) { return c.scenario().ocp.dt; })
      .def_property_readonly("path_length",
                             [](const ControllerHandle& c) { return c.world().path.length(); })
      .def_property_readonly(
          "chain", [](const ControllerHandle& c) { return ChainHandle(c.world().chain); },
          "A copy of the controlled chain (with the scenario's tool).");
}

}  // namespace ppfc::python
