#include "ppfc/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>

#include "ppfc/control/external.hpp"
#include "ppfc/control/force.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/sim/faults.hpp"
#include "ppfc/sim/variants.hpp"

namespace ppfc::sim {

using Eigen::VectorXd;

Statistic statistic(const std::vector<double>& values) {
  Statistic s;
  s.count = static_cast<long>(values.size());
  if (values.empty()) return s;
  double sum = 0, sq = 0;
  for (double v : values) {
    sum += v;
    sq += v * v;
    s.max_abs = std::max(s.max_abs, std::abs(v));
  }
  const double n = static_cast<double>(values.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sq / n);
  s.std = std::sqrt(std::max(0.0, sq / n - s.mean * s.mean));
  std::vector<double> a(values.size());
  std::transform(values.begin(), values.end(), a.begin(), [](double v) { return std::abs(v); });
  const auto idx = static_cast<std::size_t>(std::ceil(0.99 * n)) - 1;
  std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(idx), a.end());
  s.p99 = a[idx];
  return s;
}

nlp::SolverOptions solver_options(const SolverConfig& c) {
  nlp::SolverOptions o;
  o.tolerance = c.tolerance;
  o.max_iterations = c.max_iterations;
  o.time_budget = c.time_budget;
  o.print_level = c.print_level;
  o.hessian = c.hessian;
  for (const auto& [k, v] : c.backend) {
    std::visit([&, key = k](const auto& x) { o.backend[key] = x; }, v);
  }
  return o;
}

ClosedLoop::ClosedLoop(Scenario scenario, RunOptions options,
                       const problems::CostTermRegistry& registry)
    : scenario_(std::move(scenario)),
      options_(std::move(options)),
      registry_(registry),
      world_(build_world(scenario_)) {}

ClosedLoop::ClosedLoop(Scenario scenario, RunOptions options)
    : ClosedLoop(std::move(scenario), std::move(options), problems::builtin_term_registry()) {}

ClosedLoop::~ClosedLoop() = default;

RunSummary ClosedLoop::run() {
  records_.clear();
  const Scenario& sc = scenario_;
  const auto& chain = world_.chain;
  const auto& path = world_.path;
  const ControllerKind kind = options_.controller.value_or(sc.controller.kind);
  const std::string solver_name = options_.solver.empty() ? sc.solver.name : options_.solver;
  const double dt = sc.ocp.dt;

  auto make_external = [&]() -> std::unique_ptr<control::ExternalController> {
    const ExternalControllerConfig& ec = sc.external_controller;
    if (options_.external_off || ec.kind == ExternalControllerKind::kNone) {
      return std::make_unique<control::NoExternalController>();
    }
    if (ec.kind == ExternalControllerKind::kContactForce) {
      return std::make_unique<control::ContactForceController>(ec.gain, ec.desired_force,
                                                               ec.max_speed);
    }
    control::ReadingGuard guard;
    guard.max_reading_age = sc.external_controller.max_reading_age;
    guard.outlier_gate = sc.external_controller.outlier_gate;
    return std::make_unique<control::LayerHeightController>(
        sc.external_controller.k_h, sc.external_controller.h_d,
        std::numeric_limits<double>::infinity(), guard);
  };
  // Fault injection (sim/faults.hpp): the windows active in the current period.
  unsigned active = 0;
  const auto nan_armed = std::make_shared<bool>(false);
  auto fault_magnitude = [&](FaultKind fault, double fallback) {
    for (const FaultWindow& w : sc.faults) {
      if (w.kind == fault && has_fault(active, fault) && w.magnitude > 0.0) return w.magnitude;
    }
    return fallback;
  };
  std::unique_ptr<control::Controller> controller;
  if (kind == ControllerKind::kPpfc) {
    auto terms = make_cost_terms(sc, registry_);
    if (!terms.empty() && std::any_of(sc.faults.begin(), sc.faults.end(), [](const FaultWindow& w) {
          return w.kind == FaultKind::kNanCost;
        })) {
      terms.front().residual =
          std::make_shared<NanInjectingResidual>(terms.front().residual, nan_armed);
    }
    auto ocp = std::make_shared<problems::PpfcOcp>(chain, path, sc.ocp, std::move(terms));
    control::ControllerOptions co;
    co.external_damping = sc.controller.external_damping;
    co.brake_fraction = sc.controller.brake_fraction;
    co.stop_time = sc.controller.stop_time;
    co.solve_deadline = sc.controller.solve_deadline;
    co.projection = sc.controller.projection;
    auto ppfc = std::make_unique<control::PpfcController>(
        ocp, nlp::make_solver(solver_name, solver_options(sc.solver)), make_external(), co);
    ppfc->set_solution_hook([&, user = options_.solution_hook](control::OcpSolution& sol) {
      if (has_fault(active, FaultKind::kSolverFailure)) {
        sol.status = nlp::SolveStatus::kNumericalFailure;
        sol.message = "injected fault: solver_failure";
      }
      if (has_fault(active, FaultKind::kBudgetOverrun)) {
        sol.status = nlp::SolveStatus::kTimeBudget;
        sol.solve_time = fault_magnitude(FaultKind::kBudgetOverrun, 3.0 * dt);
        sol.message = "injected fault: budget_overrun";
      }
      if (user) user(sol);
    });
    controller = std::move(ppfc);
  } else {
    control::TrackingOptions to;
    to.position_gain = sc.controller.position_gain;
    to.orientation_gain = sc.controller.orientation_gain;
    to.damping = sc.controller.tracking_damping;
    to.dt = dt;
    to.v_d = sc.ocp.v_d;
    controller = std::make_unique<control::TrackingController>(chain, path, make_external(), to);
  }

  RobotSimulator robot(chain, world_.q0, make_robot_options(sc));
  DistanceSensor sensor(*world_.true_surface, sc.sensor);
  kinematics::ChainData kin(chain);
  // Process variants: a simulated contact force replaces the distance reading of the
  // external controller; the monitor collects the variant's own metrics.
  const bool force_contact = sc.external_controller.kind == ExternalControllerKind::kContactForce;
  std::unique_ptr<ContactForceSensor> force_sensor;
  if (force_contact) {
    ContactForceOptions fo;
    fo.stiffness = sc.external_controller.stiffness;
    fo.noise_std = sc.external_controller.noise;
    fo.seed = sc.sensor.seed + 1;
    force_sensor = std::make_unique<ContactForceSensor>(*world_.true_surface, fo);
  }
  ProcessMonitor monitor(process_targets(sc, registry_));
  ContactReading contact;

  RunSummary sum;
  sum.scenario = sc.name;
  sum.controller = to_string(kind);
  sum.solver = kind == ControllerKind::kPpfc ? solver_name : "none";
  sum.formulation = problems::to_string(sc.ocp.formulation);
  sum.settling_time = sc.simulation.settling_time;
  sum.path_length = path.length();
  sum.v_d_mm_s = 1e3 * sc.ocp.v_d;
  sum.desired_height_mm = 1e3 * sc.external_controller.h_d;
  sum.machine = machine_description();

  std::vector<double> lateral, axis, height, speed, solve_ms, iters, outers;
  nlp::SolveTimers timer_sum;  // over the solved periods
  nlp::SolveCounters counter_sum;
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt / sc.simulation.dt - 1e-9)));
  VectorXd previous_cmd = robot.qd(), ramp = robot.qd();
  const long max_periods = static_cast<long>(std::floor(sc.simulation.duration / dt)) + 1;
  double prev_arc = 0.0;
  PeriodRecord rec;
  SensorReading held;  // the reading a stale_measurement fault keeps returning
  for (long k = 0; k < max_periods; ++k) {
    const double t = static_cast<double>(k) * dt;
    active = active_faults(sc.faults, t);
    *nan_armed = has_fault(active, FaultKind::kNanCost);
    for (int f = 0; f < kNumFaultKinds; ++f) {
      if (has_fault(active, static_cast<FaultKind>(f)))
        ++sum.faults[to_string(static_cast<FaultKind>(f))];
    }
    kinematics::compute_pose(chain, kin, robot.q());
    SensorReading reading = sensor.measure(t, kin.position, kin.axis);
    if (has_fault(active, FaultKind::kStaleMeasurement) && held.status != ReadingStatus::kNone) {
      reading = held;
      reading.stale = true;
    } else {
      held = reading;
    }
    if (has_fault(active, FaultKind::kSensorOutlier) && reading.valid) {
      reading.value += fault_magnitude(FaultKind::kSensorOutlier, 0.002);
      reading.outlier = true;
    }
    if (has_fault(active, FaultKind::kSensorDropout)) {
      reading.valid = false;
      reading.value = std::nan("");
      reading.status = ReadingStatus::kDropout;
    }
    const SensorReading truth = sensor.ideal(t, kin.position, kin.axis);
    control::Measurement m;
    m.time = t;
    m.q = robot.q();
    m.qd = robot.qd();
    m.process.reading_valid = reading.valid;
    m.process.reading_stale = reading.stale;
    m.process.reading = reading.value;
    m.process.reading_age = std::max(0.0, t - reading.time);
    if (force_sensor) {
      contact = force_sensor->measure(t, kin.position, kin.axis);
      m.process.reading_valid = true;
      m.process.reading_stale = false;
      m.process.reading = contact.force;
    }
    VectorXd cmd = controller->update(m);
    const control::ControlStatus& st = controller->status();
    if (!cmd.allFinite()) {
      // Never reached by the controllers (they sanitise their commands); counted so that
      // the campaigns can prove it.
      ++sum.nonfinite_commands;
      cmd.setZero();
    }

    rec.time = t;
    rec.q = m.q;
    rec.qd = m.qd;
    rec.position = kin.position;
    rec.axis = kin.axis;
    rec.segment = st.tracked.k;
    rec.lambda = st.tracked.lambda;
    rec.arc_length = st.tracked.arc_length;
    const double lam = std::clamp(rec.lambda, 0.0, path.segment(rec.segment).length);
    rec.desired_point = path.desired_point(rec.segment, lam);
    rec.desired_axis = path.desired_axis(rec.segment, rec.lambda);
    rec.height_valid = reading.valid;
    rec.height_measured = reading.valid ? reading.value : std::nan("");
    rec.height_true = truth.valid ? truth.true_distance : std::nan("");
    rec.lateral_error = path.lateral_error(rec.segment, kin.position);
    rec.axis_error_deg =
        std::acos(std::clamp(kin.axis.dot(rec.desired_axis), -1.0, 1.0)) * 180.0 / M_PI;
    rec.height_error = rec.height_true - sc.external_controller.h_d;
    rec.speed = k == 0 ? 0.0 : (rec.arc_length - prev_arc) / dt;
    prev_arc = rec.arc_length;
    rec.solve_time = options_.record_timing ? st.solve_time : 0.0;
    rec.iterations = st.iterations;
    rec.outer_iterations = st.outer_iterations;
    rec.solve_status = kind == ControllerKind::kPpfc ? nlp::to_string(st.solve_status) : "-";
    rec.mode = st.mode;
    rec.limited_joints = st.limited_joints;
    rec.normal_velocity = st.normal_velocity;
    rec.event = st.message;
    if (!st.external_event.empty()) {
      if (!rec.event.empty()) rec.event += "; ";
      rec.event += st.external_event;
      ++sum.external_holds;
    }
    rec.fault = fault_names(active);
    rec.contact_force = force_sensor ? contact.force : std::nan("");

    ++sum.modes[control::to_string(st.mode)];
    if (st.solve_failed) ++sum.solver_failures;
    if (st.solve_late) ++sum.late_solves;
    if (st.limited_joints > 0) ++sum.limited_commands;
    if (!reading.valid) ++sum.invalid_readings;
    const bool moving =
        st.mode == control::ControlMode::kNormal || st.mode == control::ControlMode::kReuse;
    if (t >= sc.simulation.settling_time && st.mode != control::ControlMode::kStopped) {
      lateral.push_back(1e3 * rec.lateral_error);
      axis.push_back(rec.axis_error_deg);
      if (std::isfinite(rec.height_error)) height.push_back(1e3 * rec.height_error);
      // Progress speed away from the start and the stopping ramp at the end.
      if (moving && rec.arc_length < path.length() - sc.ocp.v_d * 2.0 * sc.controller.stop_time) {
        speed.push_back(1e3 * rec.speed);
      }
    }
    if (kind == ControllerKind::kPpfc && st.mode != control::ControlMode::kFinishing &&
        st.mode != control::ControlMode::kStopped) {
      solve_ms.push_back(options_.record_timing ? 1e3 * st.solve_time : 0.0);
      iters.push_back(st.iterations);
      outers.push_back(st.outer_iterations);
      if (options_.record_timing) timer_sum.add(st.timers);
      counter_sum.add(st.counters);
    }
    if (monitor.targets().any()) {
      monitor.add(dt, t >= sc.simulation.settling_time && moving, kin.axis,
                  path.segment(rec.segment).e, rec.desired_axis, rec.lateral_error, rec.arc_length,
                  force_sensor ? &contact : nullptr);
    }
    if (options_.keep_records) records_.push_back(rec);
    if (options_.progress && options_.progress_every > 0 && k % options_.progress_every == 0) {
      options_.progress(std::clamp(rec.arc_length / path.length(), 0.0, 1.0), rec);
    }
    sum.periods = k + 1;
    sum.duration = t;
    sum.progress = rec.arc_length;
    if (controller->finished()) {
      sum.completed = true;
      break;
    }
    // The robot's 1 kHz loop receives the command as a linear ramp from the previous
    // one: joint velocities are continuous, and the motion over the period is the
    // constant-acceleration motion the OCP's model (eq. 1) predicts.
    for (int s = 1; s <= substeps; ++s) {
      ramp = previous_cmd + (static_cast<double>(s) / substeps) * (cmd - previous_cmd);
      robot.step(ramp, dt / substeps);
    }
    previous_cmd = cmd;
  }
  sum.lateral_error_mm = statistic(lateral);
  sum.axis_error_deg = statistic(axis);
  sum.height_error_mm = statistic(height);
  sum.speed_mm_s = statistic(speed);
  sum.solve_time_ms = statistic(solve_ms);
  sum.iterations = statistic(iters);
  sum.outer_iterations = statistic(outers);
  const double solved = std::max<double>(1.0, static_cast<double>(solve_ms.size()));
  if (kind == ControllerKind::kPpfc) {
    timer_sum.for_each(
        [&](const char* name, double v) { sum.solve_phase_ms[name] = 1e3 * v / solved; });
    counter_sum.for_each([&](const char* name, int v, bool structural) {
      sum.solver_counters[name] = structural ? v : v / solved;
    });
  }
  sum.min_joint_margin = robot.min_limit_margin();
  sum.joint_limit_violations = robot.violations();
  sum.saturated_commands = robot.saturated_steps();
  sum.process_metrics = monitor.metrics();
  return sum;
}

}  // namespace ppfc::sim
