#include "ppfc/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>

#include "ppfc/control/external.hpp"
#include "ppfc/control/force.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/residuals.hpp"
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
  const auto mid = static_cast<std::size_t>(std::ceil(0.5 * n)) - 1;
  std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(mid), a.end());
  s.median = a[mid];
  return s;
}

const char* speed_window_description() {
  return "t >= simulation.settling_time (start transient), modes normal and reuse, and arc "
         "length before the last 2 v_d controller.stop_time of the path (the stop ramp "
         "lowers the desired speed over the last v_d stop_time)";
}

ClosedLoop::ClosedLoop(Scenario scenario, RunOptions options,
                       const problems::CostTermRegistry& registry)
    : scenario_(std::move(scenario)),
      options_(std::move(options)),
      registry_(registry),
      world_(build_world(scenario_)) {
  // The scenario reader checked the solver options against the scenario's solver; a run
  // may name another one (RunOptions::solver, --solver): refuse them here, before any
  // output exists, not at the first solve.
  const std::string solver = options_.solver.empty() ? scenario_.solver.name : options_.solver;
  if (options_.controller.value_or(scenario_.controller.kind) == ControllerKind::kPpfc) {
    if (const std::string refused =
            nlp::make_solver(solver, make_solver_options(scenario_.solver))->option_problems();
        !refused.empty()) {
      throw ScenarioError("solver.backend: solver \"" + solver +
                          "\" refuses its options: " + refused);
    }
    if (scenario_.controller.mode == control::SolveMode::kRealTime &&
        !nlp::make_solver(solver)->offers_real_time_iterations()) {
      throw ScenarioError(
          "controller.mode: \"rti\" needs a solver with real-time iterations "
          "(gpsqp); the run's solver is \"" +
          solver + "\"");
    }
    // The OCP is built at the first period; a formulation that would not fit is refused
    // now, so that `simulate` leaves no empty output folder behind.
    auto terms = make_cost_terms(scenario_, registry_);
    if (terms.empty()) terms = problems::default_cost_terms(scenario_.ocp);
    try {
      problems::check_formulation_memory(scenario_.ocp, world_.chain.num_joints(), terms);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(std::string("ocp: ") + e.what());
    }
  }
  // A registered external controller: its kind and params, before any output exists.
  (void)make_external_controller(scenario_, options_);
  // The plant too (a physics plant refuses a robot without inertial data).
  if (scenario_.plant.kind != PlantKind::kKinematic) (void)make_plant();
}

ClosedLoop::ClosedLoop(Scenario scenario, RunOptions options)
    : ClosedLoop(std::move(scenario), std::move(options), problems::builtin_term_registry()) {}

ClosedLoop::~ClosedLoop() = default;

std::unique_ptr<control::ExternalController> make_external_controller(const Scenario& sc,
                                                                      const RunOptions& options) {
  const ExternalControllerConfig& ec = sc.external_controller;
  if (options.external_off || ec.kind == ExternalControllerKind::kNone) {
    return std::make_unique<control::NoExternalController>();
  }
  if (ec.kind == ExternalControllerKind::kRegistered) {
    try {
      return options.external_controllers.create(ec.registered, ec.params);
    } catch (const std::invalid_argument& e) {
      // Unknown kind (a misspelling, or the plugin not loaded) or bad params.
      const bool known = options.external_controllers.contains(ec.registered);
      throw ScenarioError(
          std::string(known ? "external_controller.params: " : "external_controller.kind: ") +
          e.what());
    }
  }
  if (ec.kind == ExternalControllerKind::kContactForce) {
    return std::make_unique<control::ContactForceController>(ec.gain, ec.desired_force,
                                                             ec.max_speed);
  }
  control::ReadingGuard guard;
  guard.max_reading_age = ec.max_reading_age;
  guard.outlier_gate = ec.outlier_gate;
  return std::make_unique<control::LayerHeightController>(
      ec.k_h, ec.h_d, std::numeric_limits<double>::infinity(), guard, ec.k_i, ec.integral_limit);
}

control::ControllerOptions make_controller_options(const Scenario& sc) {
  control::ControllerOptions co;
  co.external_damping = sc.controller.external_damping;
  co.brake_fraction = sc.controller.brake_fraction;
  co.stop_time = sc.controller.stop_time;
  co.stall_time = sc.controller.stall_time;
  co.held_drift = sc.controller.held_drift;
  co.max_tool_speed_factor = sc.controller.max_tool_speed_factor;
  co.max_lateral_error = sc.controller.max_lateral_error;
  co.solve_deadline = sc.controller.solve_deadline;
  co.projection = sc.controller.projection;
  co.solve_mode = sc.controller.mode;
  // The jerk bound as the closed loop's robot interface interpolates (apply_command): the
  // period in substeps of at most simulation.dt, with the robot's jerk limits.
  co.interpolation_step = sc.ocp.dt / std::max(1.0, std::ceil(sc.ocp.dt / sc.simulation.dt - 1e-9));
  co.jerk_limits = Eigen::Map<const Eigen::VectorXd>(
      sc.robot.jerk_limits.data(), static_cast<Eigen::Index>(sc.robot.jerk_limits.size()));
  return co;
}

namespace {

// The magnitude of an active fault window of this kind, `fallback` when none sets one.
double fault_magnitude(const std::vector<FaultWindow>& faults, unsigned active, FaultKind fault,
                       double fallback) {
  for (const FaultWindow& w : faults) {
    if (w.kind == fault && has_fault(active, fault) && w.magnitude > 0.0) return w.magnitude;
  }
  return fallback;
}

// Process variants: a simulated contact force replaces the distance reading of the
// external controller (contact_force only; null otherwise).
std::unique_ptr<ContactForceSensor> make_force_sensor(const Scenario& sc, const World& world) {
  if (sc.external_controller.kind != ExternalControllerKind::kContactForce) return nullptr;
  ContactForceOptions fo;
  fo.stiffness = sc.external_controller.stiffness;
  fo.noise_std = sc.external_controller.noise;
  fo.seed = sc.sensor.seed + 1;
  return std::make_unique<ContactForceSensor>(*world.true_surface, fo);
}

}  // namespace

// What one run() works on: the controller, the simulated robot and sensors, the faults
// of the current period, the record being filled and the figures being collected. Built
// in declaration order: the controller's solution hook points at `active`, so that comes
// first.
struct ClosedLoop::RunState {
  explicit RunState(const ClosedLoop& loop);

  const ControllerKind kind;
  const std::string solver_name;
  const double dt;
  // Fault injection (sim/faults.hpp): the windows active in the current period. Declared
  // before the controller, whose solution hook reads them.
  unsigned active = 0;
  const std::shared_ptr<bool> nan_armed = std::make_shared<bool>(false);
  std::unique_ptr<control::Controller> controller;
  std::unique_ptr<Plant> robot;  // the plant (sim/plant.hpp)
  DistanceSensor sensor;
  kinematics::ChainData kin;
  std::unique_ptr<ContactForceSensor> force_sensor;
  ProcessMonitor monitor;  // the process variant's own metrics
  // This period's readings; `held` is the one a stale_measurement fault keeps returning.
  SensorReading reading, truth, held;
  ContactReading contact;
  RunSummary sum;
  std::vector<double> lateral, axis, height, tool_speed, arc_rate, solve_ms, iters, outers;
  std::vector<double> preparation_ms;  // RTI
  double delay_sum = 0.0;              // of the plant's command delay, over the periods
  nlp::SolveTimers timer_sum;          // over the solved periods
  nlp::SolveCounters counter_sum;
  const int substeps;  // robot steps per control period
  const long max_periods;
  Eigen::VectorXd previous_cmd, ramp;
  double prev_arc = 0.0;
  Eigen::Vector3d tool_velocity = Eigen::Vector3d::Zero();
  PeriodRecord rec;  // reused: its vectors and strings are allocated once
};

ClosedLoop::RunState::RunState(const ClosedLoop& loop)
    : kind(loop.options_.controller.value_or(loop.scenario_.controller.kind)),
      solver_name(loop.options_.solver.empty() ? loop.scenario_.solver.name : loop.options_.solver),
      dt(loop.scenario_.ocp.dt),
      controller(loop.make_controller(*this)),
      robot(loop.make_plant()),
      sensor(*loop.world_.true_surface, loop.scenario_.sensor),
      kin(loop.world_.chain),
      force_sensor(make_force_sensor(loop.scenario_, loop.world_)),
      monitor(process_targets(loop.scenario_, loop.registry_)),
      substeps(std::max(1, static_cast<int>(std::ceil(dt / loop.scenario_.simulation.dt - 1e-9)))),
      max_periods(static_cast<long>(std::floor(loop.scenario_.simulation.duration / dt)) + 1),
      previous_cmd(robot->qd()),
      ramp(robot->qd()) {
  sensor.set_ray_caster(robot->ray_caster());  // a physics plant's own geometry
  const Scenario& sc = loop.scenario_;
  sum.scenario = sc.name;
  sum.controller = to_string(kind);
  sum.solver = kind == ControllerKind::kPpfc ? solver_name : "none";
  sum.formulation = problems::to_string(sc.ocp.formulation);
  sum.controller_mode = control::to_string(sc.controller.mode);
  sum.plant = to_string(sc.plant.kind);
  sum.settling_time = sc.simulation.settling_time;
  sum.path_length = loop.world_.path.length();
  sum.v_d_mm_s = 1e3 * sc.ocp.v_d;
  sum.desired_height_mm = 1e3 * sc.external_controller.h_d;
  sum.machine = machine_description();
}

RunSummary ClosedLoop::run() {
  records_.clear();
  RunState state(*this);
  const double path_length = world_.path.length();
  for (long k = 0; k < state.max_periods; ++k) {
    const double t = static_cast<double>(k) * state.dt;
    activate_faults(state, t);
    const control::Measurement m = measure(state, t);
    VectorXd cmd = state.controller->update(m);
    if (!cmd.allFinite()) {
      // Never reached by the controllers (they sanitise their commands); counted so that
      // the campaigns can prove it.
      ++state.sum.nonfinite_commands;
      cmd.setZero();
    }
    record_period(state, k, m);
    accumulate(state, t);
    const PeriodRecord& rec = state.rec;
    if (options_.keep_records) records_.push_back(rec);
    if (options_.progress && options_.progress_every > 0 && k % options_.progress_every == 0) {
      options_.progress(std::clamp(rec.arc_length / path_length, 0.0, 1.0), rec);
    }
    state.sum.periods = k + 1;
    state.sum.duration = t;
    state.sum.progress = rec.arc_length;
    if (state.controller->finished()) {
      const std::string_view reason = state.controller->stop_reason();
      state.sum.completed = reason.empty();
      state.sum.outcome = reason.empty() ? "completed" : std::string(reason);
      state.sum.outcome_detail = reason.empty() ? "at rest at the path end" : rec.event;
      break;
    }
    apply_command(state, cmd);
  }
  return finish_summary(state);
}

std::unique_ptr<Plant> ClosedLoop::make_plant() const {
  if (scenario_.plant.kind == PlantKind::kKinematic) return make_kinematic_plant(scenario_, world_);
  const auto found = options_.plants.find(scenario_.plant.kind);
  if (found == options_.plants.end() || !found->second) {
    throw ScenarioError(std::string("plant.kind: \"") + to_string(scenario_.plant.kind) +
                        "\" is not available in this program (the MuJoCo plant is "
                        "ppfc::sim_mujoco's, RunOptions::plants)");
  }
  return found->second(scenario_, world_);
}

std::unique_ptr<control::Controller> ClosedLoop::make_controller(RunState& state) const {
  const Scenario& sc = scenario_;
  const double dt = state.dt;
  if (state.kind != ControllerKind::kPpfc) {
    control::TrackingOptions to;
    to.position_gain = sc.controller.position_gain;
    to.orientation_gain = sc.controller.orientation_gain;
    to.damping = sc.controller.tracking_damping;
    to.dt = dt;
    to.v_d = sc.ocp.v_d;
    return std::make_unique<control::TrackingController>(
        world_.chain, world_.path, make_external_controller(sc, options_), to);
  }
  auto terms = make_cost_terms(sc, registry_);
  if (!terms.empty() && std::any_of(sc.faults.begin(), sc.faults.end(), [](const FaultWindow& w) {
        return w.kind == FaultKind::kNanCost;
      })) {
    terms.front().residual =
        std::make_shared<NanInjectingResidual>(terms.front().residual, state.nan_armed);
  }
  auto ocp =
      std::make_shared<problems::PpfcOcp>(world_.chain, world_.path, sc.ocp, std::move(terms));
  auto ppfc = std::make_unique<control::PpfcController>(
      ocp, nlp::make_solver(state.solver_name, make_solver_options(sc.solver)),
      make_external_controller(sc, options_), make_controller_options(sc));
  // The hook points into `state`, which owns the controller and so outlives it.
  ppfc->set_solution_hook(
      [faults = &sc.faults, active = &state.active, dt,
       injected_clock = sc.controller.deadline_clock == DeadlineClock::kInjected,
       user = options_.solution_hook](control::OcpSolution& sol) {
        if (injected_clock) sol.deadline_time = 0.0;
        if (has_fault(*active, FaultKind::kSolverFailure)) {
          sol.status = nlp::SolveStatus::kNumericalFailure;
          sol.message = "injected fault: solver_failure";
        }
        if (has_fault(*active, FaultKind::kBudgetOverrun)) {
          sol.status = nlp::SolveStatus::kTimeBudget;
          sol.solve_time = fault_magnitude(*faults, *active, FaultKind::kBudgetOverrun, 3.0 * dt);
          if (injected_clock) sol.deadline_time = sol.solve_time;
          sol.message = "injected fault: budget_overrun";
        }
        if (user) user(sol);
      });
  return ppfc;
}

void ClosedLoop::activate_faults(RunState& state, double t) const {
  state.active = active_faults(scenario_.faults, t);
  *state.nan_armed = has_fault(state.active, FaultKind::kNanCost);
  for (int f = 0; f < kNumFaultKinds; ++f) {
    if (has_fault(state.active, static_cast<FaultKind>(f)))
      ++state.sum.faults[to_string(static_cast<FaultKind>(f))];
  }
}

control::Measurement ClosedLoop::measure(RunState& state, double t) const {
  const unsigned active = state.active;
  // The Jacobian too: the tool's velocity J_p q' gives the logged tool speed.
  kinematics::compute_jacobian(world_.chain, state.kin, state.robot->q());
  const Eigen::Vector3d& position = state.kin.position;
  const Eigen::Vector3d& axis = state.kin.axis;
  SensorReading& reading = state.reading;
  reading = state.sensor.measure(t, position, axis);
  if (has_fault(active, FaultKind::kStaleMeasurement) &&
      state.held.status != ReadingStatus::kNone) {
    reading = state.held;
    reading.stale = true;
  } else {
    state.held = reading;
  }
  if (has_fault(active, FaultKind::kSensorOutlier) && reading.valid) {
    reading.value += fault_magnitude(scenario_.faults, active, FaultKind::kSensorOutlier, 0.002);
    reading.outlier = true;
  }
  if (has_fault(active, FaultKind::kSensorDropout)) {
    reading.valid = false;
    reading.value = std::nan("");
    reading.status = ReadingStatus::kDropout;
  }
  state.truth = state.sensor.ideal(t, position, axis);
  control::Measurement m;
  m.time = t;
  m.q = state.robot->measured_q();
  m.qd = state.robot->measured_qd();
  m.process.reading_valid = reading.valid;
  m.process.reading_stale = reading.stale;
  m.process.reading = reading.value;
  m.process.reading_age = std::max(0.0, t - reading.time);
  if (state.force_sensor) {
    if (state.robot->simulates_contact()) {
      const PlantContact c = state.robot->contact();
      state.contact = state.force_sensor->measure(c.contact, c.penetration, c.force);
    } else {
      state.contact = state.force_sensor->measure(t, position, axis);
    }
    m.process.reading_valid = true;
    m.process.reading_stale = false;
    m.process.reading = state.contact.force;
  }
  return m;
}

void ClosedLoop::record_period(RunState& state, long k, const control::Measurement& m) const {
  const auto& path = world_.path;
  const control::ControlStatus& st = state.controller->status();
  PeriodRecord& rec = state.rec;
  rec.time = m.time;
  rec.q = m.q;
  rec.qd = m.qd;
  rec.position = state.kin.position;
  rec.axis = state.kin.axis;
  rec.segment = st.tracked.k;
  rec.lambda = st.tracked.lambda;
  rec.arc_length = st.tracked.arc_length;
  const double lam = std::clamp(rec.lambda, 0.0, path.segment(rec.segment).length);
  rec.desired_point = path.desired_point(rec.segment, lam);
  rec.desired_axis = path.desired_axis(rec.segment, rec.lambda);
  rec.height_valid = state.reading.valid;
  rec.height_measured = state.reading.valid ? state.reading.value : std::nan("");
  rec.height_true = state.truth.valid ? state.truth.true_distance : std::nan("");
  rec.lateral_error = path.lateral_error(rec.segment, state.kin.position);
  rec.axis_error_deg =
      std::acos(std::clamp(state.kin.axis.dot(rec.desired_axis), -1.0, 1.0)) * 180.0 / M_PI;
  rec.height_error = rec.height_true - scenario_.external_controller.h_d;
  state.tool_velocity.noalias() = state.kin.jacobian.topRows<3>() * m.qd;
  rec.tool_speed = path.segment(rec.segment).e.dot(state.tool_velocity);
  rec.arc_length_rate = k == 0 ? 0.0 : (rec.arc_length - state.prev_arc) / state.dt;
  state.prev_arc = rec.arc_length;
  rec.solve_time = options_.record_timing ? st.solve_time : 0.0;
  rec.iterations = st.iterations;
  rec.outer_iterations = st.outer_iterations;
  rec.solve_status = state.kind == ControllerKind::kPpfc ? nlp::to_string(st.solve_status) : "-";
  rec.mode = st.mode;
  rec.limited_joints = st.limited_joints;
  rec.normal_velocity = st.normal_velocity;
  rec.event = st.message;
  if (!st.external_event.empty()) {
    if (!rec.event.empty()) rec.event += "; ";
    rec.event += st.external_event;
  }
  rec.fault = fault_names(state.active);
  rec.contact_force = state.force_sensor ? state.contact.force : std::nan("");
  rec.command_delay =
      scenario_.plant.kind == PlantKind::kKinematic ? std::nan("") : state.robot->command_delay();
  if (std::isfinite(rec.command_delay)) state.delay_sum += rec.command_delay;
}

void ClosedLoop::accumulate(RunState& state, double t) const {
  using control::ControlMode;
  const Scenario& sc = scenario_;
  const auto& path = world_.path;
  const control::ControlStatus& st = state.controller->status();
  const PeriodRecord& rec = state.rec;
  RunSummary& sum = state.sum;
  ++sum.modes[control::to_string(st.mode)];
  if (!st.external_event.empty()) ++sum.external_holds;
  if (st.solve_failed) ++sum.solver_failures;
  if (st.solve_late) ++sum.late_solves;
  if (st.limited_joints > 0) ++sum.limited_commands;
  if (st.jerk_limited_joints > 0) ++sum.jerk_limited_commands;
  if (st.limited_joints > 0 && !st.decoupled) ++sum.undecoupled_periods;
  if (st.nonviable_joints > 0) ++sum.nonviable_periods;
  if (st.speed_capped) ++sum.speed_capped_periods;
  if (!state.reading.valid) ++sum.invalid_readings;
  const bool moving = st.mode == ControlMode::kNormal || st.mode == ControlMode::kReuse;
  const bool settled = t >= sc.simulation.settling_time;
  if (settled && st.mode != ControlMode::kStopped) {
    state.lateral.push_back(1e3 * rec.lateral_error);
    state.axis.push_back(rec.axis_error_deg);
    if (std::isfinite(rec.height_error)) state.height.push_back(1e3 * rec.height_error);
    // Speeds away from the start and the stop ramp (speed_window_description()).
    if (moving && rec.arc_length < path.length() - sc.ocp.v_d * 2.0 * sc.controller.stop_time) {
      state.tool_speed.push_back(1e3 * rec.tool_speed);
      state.arc_rate.push_back(1e3 * rec.arc_length_rate);
    }
  }
  // Solver figures only over the periods that solved an OCP (not the final braking).
  if (state.kind == ControllerKind::kPpfc && st.mode != ControlMode::kFinishing &&
      st.mode != ControlMode::kStopped) {
    state.solve_ms.push_back(options_.record_timing ? 1e3 * st.solve_time : 0.0);
    state.preparation_ms.push_back(options_.record_timing ? 1e3 * st.preparation_time : 0.0);
    state.iters.push_back(st.iterations);
    state.outers.push_back(st.outer_iterations);
    if (options_.record_timing) state.timer_sum.add(st.timers);
    state.counter_sum.add(st.counters);
  }
  if (state.monitor.targets().any()) {
    state.monitor.add(state.dt, settled && moving, state.kin.axis, path.segment(rec.segment).e,
                      rec.desired_axis, rec.lateral_error, rec.arc_length,
                      state.force_sensor ? &state.contact : nullptr);
  }
}

void ClosedLoop::apply_command(RunState& state, const VectorXd& cmd) const {
  // The robot's 1 kHz loop receives the command as a linear ramp from the previous
  // one: joint velocities are continuous, and the motion over the period is the
  // constant-acceleration motion the OCP's model (eq. 1) predicts.
  const int n = state.substeps;
  bool active = false;
  for (int s = 1; s <= n; ++s) {
    state.ramp = state.previous_cmd + (static_cast<double>(s) / n) * (cmd - state.previous_cmd);
    active = state.robot->step(state.ramp, state.dt / n).limit_active || active;
  }
  if (active) ++state.sum.limit_active_periods;
  state.previous_cmd = cmd;
}

RunSummary ClosedLoop::finish_summary(RunState& state) const {
  RunSummary& sum = state.sum;
  if (sum.outcome == "timeout") {
    char why[128];
    std::snprintf(why, sizeof why, "simulation.duration ran out at %.1f of %.1f mm",
                  1e3 * sum.progress, 1e3 * sum.path_length);
    sum.outcome_detail = why;
  }
  sum.lateral_error_mm = statistic(state.lateral);
  sum.axis_error_deg = statistic(state.axis);
  sum.height_error_mm = statistic(state.height);
  sum.tool_speed_mm_s = statistic(state.tool_speed);
  for (double& v : state.tool_speed) v -= sum.v_d_mm_s;
  sum.tool_speed_error_mm_s = statistic(state.tool_speed);
  sum.arc_length_rate_mm_s = statistic(state.arc_rate);
  sum.solve_time_ms = statistic(state.solve_ms);
  sum.preparation_time_ms = statistic(state.preparation_ms);
  sum.control_period_ms = 1e3 * state.dt;
  sum.solves_over_period = std::count_if(state.solve_ms.begin(), state.solve_ms.end(),
                                         [&](double ms) { return ms > sum.control_period_ms; });
  sum.iterations = statistic(state.iters);
  sum.outer_iterations = statistic(state.outers);
  // Per solved period; structural counters (sizes) are the same every period.
  const double solved = std::max<double>(1.0, static_cast<double>(state.solve_ms.size()));
  if (state.kind == ControllerKind::kPpfc) {
    state.timer_sum.for_each(
        [&](const char* name, double v) { sum.solve_phase_ms[name] = 1e3 * v / solved; });
    state.counter_sum.for_each([&](const char* name, int v, bool structural) {
      sum.solver_counters[name] = structural ? v : v / solved;
    });
  }
  const JointLimitMonitor& limits = state.robot->limits();
  sum.min_joint_margin = limits.min_limit_margin();
  sum.joint_limit_violations = limits.violations();
  sum.velocity_limit_violations = limits.velocity_violations();
  sum.acceleration_limit_violations = limits.acceleration_violations();
  sum.jerk_limit_violations = limits.jerk_violations();
  sum.max_velocity_ratio = limits.max_velocity_ratio();
  sum.max_acceleration_ratio = limits.max_acceleration_ratio();
  sum.max_jerk_ratio = limits.max_jerk_ratio();
  sum.saturated_commands = state.robot->saturated_steps();
  sum.plant_figures = state.robot->figures();
  sum.mean_command_delay_ms =
      1e3 * state.delay_sum / std::max<double>(1.0, static_cast<double>(sum.periods));
  sum.process_metrics = state.monitor.metrics();
  return std::move(sum);
}

}  // namespace ppfc::sim
