#include "ppfc/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ppfc::control {

using Eigen::VectorXd;

const char* to_string(ControlMode mode) {
  switch (mode) {
    case ControlMode::kNormal:
      return "normal";
    case ControlMode::kReuse:
      return "reuse";
    case ControlMode::kDecelerate:
      return "decelerate";
    case ControlMode::kFinishing:
      return "finishing";
    case ControlMode::kStopped:
      return "stopped";
    case ControlMode::kSafeStop:
      return "safe_stop";
  }
  return "?";
}

const char* to_string(NormalProjection p) {
  switch (p) {
    case NormalProjection::kJointSpace:
      return "joint_space";
    case NormalProjection::kTaskSpace:
      return "task_space";
    case NormalProjection::kNone:
      return "none";
  }
  return "?";
}

const char* to_string(SolveMode mode) {
  switch (mode) {
    case SolveMode::kConverged:
      return "converged";
    case SolveMode::kRealTime:
      return "rti";
  }
  return "?";
}

// --- PpfcController ------------------------------------------------------------------------

PpfcController::PpfcController(std::shared_ptr<problems::PpfcOcp> ocp,
                               std::unique_ptr<nlp::Solver> solver,
                               std::unique_ptr<ExternalController> external,
                               ControllerOptions options)
    : ocp_(std::move(ocp)),
      solver_(std::move(solver)),
      external_(std::move(external)),
      options_(options),
      chain_(ocp_->chain()),
      kin_(ocp_->chain()),
      tracker_(ocp_->path()),
      dls_(6, ocp_->num_joints(), options.external_damping),
      projection_(6, ocp_->num_joints(), 1e-9),
      n_(ocp_->num_joints()),
      hp_(ocp_->horizon()),
      dt_(ocp_->options().dt),
      driver_(*ocp_) {
  if (!solver_) throw std::invalid_argument("PPFC controller: no solver");
  if (options_.solve_mode == SolveMode::kRealTime && !solver_->offers_real_time_iterations()) {
    throw std::invalid_argument(
        "PPFC controller: controller.mode \"rti\" needs a solver with real-time iterations "
        "(gpsqp); \"" +
        std::string(solver_->name()) + "\" has none");
  }
  if (!external_) external_ = std::make_unique<NoExternalController>();
  mu_prev_.setZero(n_ * hp_);
  mu_guess_.setZero(n_ * hp_);
  u_prev_.setZero(n_);
  u1_.setZero(n_);
  qd_ppfc_.setZero(n_);
  qd_c_.setZero(n_);
  qd_dec_.setZero(n_);
  cmd_.setZero(n_);
  bounds_.resize(n_);
  wanted_.setZero(n_);
  jerk_ = options_.jerk_limits.size() == 0 ? chain_.jerk_limits() : options_.jerk_limits;
  if (jerk_.size() != n_ || !(jerk_.array() > 0.0).all()) {
    throw std::invalid_argument("PPFC controller: jerk_limits: expected " + std::to_string(n_) +
                                " values > 0 (+inf: none)");
  }
  if (!(options_.interpolation_step > 0.0) || !std::isfinite(options_.interpolation_step)) {
    throw std::invalid_argument("PPFC controller: interpolation_step must be finite and > 0");
  }
  // Without an acceleration limit the jerk bound alone sets the ramp: never a hold.
  jerk_delay_ =
      (2.0 * chain_.acceleration_limits().array() / (jerk_.array() * options_.interpolation_step))
          .ceil()
          .matrix();
  jerk_cuts_.assign(static_cast<std::size_t>(n_), 0);
  twist_.setZero(6);
  jn_.setZero(n_);
  if (!(options_.stall_time > 0.0) || !std::isfinite(options_.stall_time)) {
    throw std::invalid_argument("PPFC controller: stall_time must be finite and > 0");
  }
  if (!(options_.max_tool_speed_factor >= 1.0)) {
    throw std::invalid_argument("PPFC controller: max_tool_speed_factor must be >= 1");
  }
  const double periods = std::ceil(options_.stall_time / dt_ - 1e-9);
  const auto window = static_cast<std::size_t>(std::clamp(periods, 1.0, 1e6)) + 1;
  window_arcs_.assign(window, 0.0);
  window_held_.assign(window, 0);
  window_expected_.assign(window, 0.0);
  window_lateral_.assign(window, 0.0);
  if (!(options_.held_drift > 0.0)) {
    throw std::invalid_argument("PPFC controller: held_drift must be > 0");
  }
}

// Braking to rest with every joint's velocity scaled by one common factor: the tool
// keeps its direction of motion while it slows (braking joint by joint at each one's
// own rate would turn it off the path). The factor is set by the joint that needs the
// longest to stop at brake_fraction of its acceleration limit.
void PpfcController::decelerate(const Measurement& m, VectorXd& u) const {
  double keep = 0.0;  // the common factor q'_next = keep q'
  for (int a = 0; a < n_; ++a) {
    const double dv = options_.brake_fraction * chain_.acceleration_limits()[a] * dt_;
    if (std::abs(m.qd[a]) > dv) keep = std::max(keep, 1.0 - dv / std::abs(m.qd[a]));
  }
  u = (keep - 1.0) / dt_ * m.qd;
}

// A joint cut only by the jerk bound is on its way, a few interface steps late (the
// welding start, issue 14): not held, unless the cut lasts longer than a full reversal of
// its acceleration takes (the plan then keeps asking for what the joint cannot do: the
// chatter at a singular edge, workspace_edge.json).
int PpfcController::held_joint(const CorrectionResult& limited) {
  int held = -1;
  for (int a = 0; a < n_; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const bool at_edge = ((limited.held >> a) & 1U) != 0U;
    const bool by_jerk = at_edge && held_kind(bounds_, cmd_, a) == LimitKind::kJerk;
    jerk_cuts_[i] = by_jerk ? jerk_cuts_[i] + 1 : 0;
    const bool holds = at_edge && (!by_jerk || static_cast<double>(jerk_cuts_[i]) > jerk_delay_[a]);
    if (holds && held < 0) held = a;
  }
  return held;
}

void PpfcController::watch_for_safe_stop(int held) {
  if (!stop_code_.empty()) return;
  char why[224];
  const auto& path = ocp_->path();
  const double lateral = path.lateral_error(status_.tracked.k, kin_.position);
  if (std::abs(lateral) > options_.max_lateral_error) {
    std::snprintf(why, sizeof why, "left_path: lateral error %.3g mm > %.3g mm: stopping",
                  1e3 * std::abs(lateral), 1e3 * options_.max_lateral_error);
    stop_code_ = "left_path";
    stop_message_ = why;
    return;
  }
  const bool moving = status_.mode == ControlMode::kNormal || status_.mode == ControlMode::kReuse;
  if (!moving) {
    window_filled_ = held_in_window_ = 0;
    expected_in_window_ = 0.0;
    return;
  }
  // The window: the arc lengths, lateral errors and holds of the last stall_time of
  // moving periods. A stall is no progress over it, or a drift off the path, with a joint
  // held in at least half of its periods (the held joint may change, and a period may pass
  // without one, while the arm is stuck). The drift: a tool capped at v_d while held
  // still advances, sideways (campaign seed 7 run 14, issue 14).
  const auto window = static_cast<long>(window_arcs_.size());
  const auto slot = static_cast<std::size_t>(window_filled_ % window);
  if (window_filled_ >= window) {
    held_in_window_ -= window_held_[slot];
    expected_in_window_ -= window_expected_[slot];
  }
  // The progress asked for: the desired speed of this period, ramped down before the
  // path end (update()), so that the slow last millimetre is not taken for a stall.
  const double remaining = std::max(0.0, ocp_->path().length() - status_.tracked.arc_length);
  window_expected_[slot] = std::min(ocp_->options().v_d, remaining / options_.stop_time) * dt_;
  expected_in_window_ += window_expected_[slot];
  window_arcs_[slot] = status_.tracked.arc_length;
  window_lateral_[slot] = std::abs(lateral);
  window_held_[slot] = held >= 0 ? 1 : 0;
  held_in_window_ += window_held_[slot];
  if (held >= 0) last_held_ = held;
  ++window_filled_;
  if (window_filled_ < window || 2 * held_in_window_ < window) return;
  // The oldest entry: stall_time ago.
  const auto oldest = static_cast<std::size_t>(window_filled_ % window);
  const double advanced = status_.tracked.arc_length - window_arcs_[oldest];
  const double drift = std::abs(lateral) - window_lateral_[oldest];
  const bool no_progress = advanced < 0.25 * expected_in_window_;
  if (!no_progress && !(drift > options_.held_drift)) return;
  std::snprintf(why, sizeof why,
                "stalled_at_limit: joint %d held at its limit in %ld of the last %ld periods, "
                "the tool %s %.3g mm in %.3g s: stopping",
                last_held_ + 1, held_in_window_, window,
                no_progress ? "advanced" : "drifted off the path by",
                1e3 * (no_progress ? advanced : drift), options_.stall_time);
  stop_code_ = "stalled_at_limit";
  stop_message_ = why;
}

bool PpfcController::cap_tool_speed(VectorXd& qd, bool held) const {
  // Without a fresh plan (reuse, braking, safe stop, finishing) the tool moves no faster
  // than v_d (issue 14): a plan reused open loop or a brake from a fast state must not
  // carry the tool away from the path. Nor while a joint is held at its limit: a safe
  // stop may follow, and it brakes from the speed it is given (workspace_edge chattered
  // across the path at 4 v_d before its stop). Otherwise no faster than
  // max_tool_speed_factor v_d (near a singular edge the limit-keeping corrections can
  // ask for far more).
  const bool fresh = status_.mode == ControlMode::kNormal && !held;
  const double cap = ocp_->options().v_d * (fresh ? options_.max_tool_speed_factor : 1.0);
  const double v = (kin_.jacobian.topRows<3>() * qd).norm();
  if (!(v > cap)) return false;
  qd *= cap / v;
  return true;
}

const VectorXd& PpfcController::update(const Measurement& m) {
  status_ = ControlStatus{};
  if (m.q.size() != n_ || m.qd.size() != n_) {
    throw std::invalid_argument("PPFC controller: measurement has " + std::to_string(m.q.size()) +
                                "/" + std::to_string(m.qd.size()) + " joints, expected " +
                                std::to_string(n_));
  }
  if (!m.q.allFinite() || !m.qd.allFinite()) {
    // Nothing sensible can be computed from a broken measurement: hold still.
    cmd_.setZero();
    status_.mode = ControlMode::kDecelerate;
    status_.message = "non-finite joint measurement: holding";
    status_.solve_failed = true;
    return cmd_;
  }
  kinematics::compute_jacobian(chain_, kin_, m.q);
  status_.tracked = tracker_.update(kin_.position);
  const auto& path = ocp_->path();
  const double remaining = path.length() - status_.tracked.arc_length;
  // The speed ramp v = remaining / stop_time approaches the end exponentially: without
  // a tolerance the path end would be reached only in the limit (found by the campaigns).
  if (status_.tracked.past_end || remaining <= options_.end_tolerance) end_reached_ = true;

  const bool at_rest = m.qd.lpNorm<Eigen::Infinity>() < options_.rest_speed;
  if (!stop_code_.empty()) {
    decelerate(m, u1_);
    status_.mode = ControlMode::kSafeStop;
    status_.message = stop_message_;
    status_.stop_reason = stop_code_;
    at_rest_stop_ = at_rest;
  } else if (end_reached_) {
    decelerate(m, u1_);
    status_.mode = at_rest ? ControlMode::kStopped : ControlMode::kFinishing;
  } else {
    // Slow down over the last stop_time seconds of path so that it ends at rest.
    ocp_->set_desired_speed(
        std::min(ocp_->options().v_d, std::max(0.0, remaining) / options_.stop_time));
    state_.q = m.q;
    state_.qd = m.qd;
    state_.u0 = u_prev_;
    state_.k0 = tracker_.index();
    ocp_->set_state(state_);
    solution_.deadline_time = -1.0;
    solve_ocp();
    if (hook_) hook_(solution_);
    status_.solve_status = solution_.status;
    status_.solve_time = solution_.solve_time;
    status_.iterations = solution_.inner_iterations;
    status_.outer_iterations = solution_.outer_iterations;
    status_.counters = solution_.counters;
    status_.timers = solution_.timers;
    const double charged =
        solution_.deadline_time >= 0.0 ? solution_.deadline_time : solution_.solve_time;
    status_.solve_late = options_.solve_deadline > 0.0 && !(charged <= options_.solve_deadline);
    if (nlp::usable(solution_.status) && !status_.solve_late && solution_.mu.size() == n_ * hp_ &&
        solution_.mu.allFinite() && std::isfinite(solution_.objective)) {
      mu_prev_ = solution_.mu;
      have_solution_ = true;
      reuse_ = 0;
      u1_ = mu_prev_.head(n_);
      status_.mode = ControlMode::kNormal;
      if (!nlp::succeeded(solution_.status) && options_.solve_mode == SolveMode::kConverged) {
        status_.message = std::string("solve stopped early (") + nlp::to_string(solution_.status) +
                          "): using its best iterate";
      }
    } else {
      status_.solve_failed = true;
      char late[96];
      std::snprintf(late, sizeof late, "solve late (%.3g ms > deadline %.3g ms)", 1e3 * charged,
                    1e3 * options_.solve_deadline);
      const std::string why =
          status_.solve_late ? std::string(late)
          : nlp::usable(solution_.status)
              ? std::string("solve returned a non-finite solution")
              : std::string("solve failed (") + nlp::to_string(solution_.status) + ")";
      if (have_solution_ && reuse_ < hp_ - 1) {
        // Degrade 1: the previous plan, one more period along.
        ++reuse_;
        mu_prev_.head((hp_ - 1) * n_) = mu_prev_.tail((hp_ - 1) * n_).eval();
        u1_ = mu_prev_.head(n_);
        status_.mode = ControlMode::kReuse;
        status_.message = why + ": reusing the shifted previous solution";
      } else {
        // Degrade 2: brake to rest.
        have_solution_ = false;
        decelerate(m, u1_);
        status_.mode = ControlMode::kDecelerate;
        status_.message = why + ", no previous solution left: decelerating";
      }
    }
  }

  // (b) integrate the input over one period.
  qd_ppfc_ = m.qd + dt_ * u1_;
  // (c) remove the tool velocity along n: n^T J_p q'_c = 0.
  jn_.noalias() = kin_.axis.transpose() * kin_.jacobian.topRows<3>();
  qd_c_ = qd_ppfc_;
  if (options_.projection == NormalProjection::kJointSpace) {
    const double jj = jn_.squaredNorm();
    if (jj > 1e-12) qd_c_ -= jn_.transpose() * (jn_.dot(qd_ppfc_) / jj);
  } else if (options_.projection == NormalProjection::kTaskSpace) {
    twist_.head<3>() = jn_.dot(qd_ppfc_) * kin_.axis;
    twist_.tail<3>().setZero();
    projection_.solve(kin_.jacobian, twist_, qd_dec_);
    qd_c_ -= qd_dec_;
  }
  cap_tool_speed(qd_c_, false);
  // (d) the external controller on the decoupled DoF: translation along n only.
  ExternalInput in = m.process;
  in.time = m.time;
  in.dt = dt_;
  double vn = external_->normal_velocity(in);
  if (!std::isfinite(vn)) vn = 0.0;
  status_.normal_velocity = vn;
  status_.external_event = external_->event();
  twist_.head<3>() = vn * kin_.axis;
  twist_.tail<3>().setZero();
  dls_.solve(kin_.jacobian, twist_, qd_dec_);
  if (status_.mode == ControlMode::kStopped) qd_c_.setZero();
  wanted_ = qd_c_ + qd_dec_;
  // The limits, keeping the tool velocity along n (joint_limits.hpp).
  status_.nonviable_joints = safe_command_bounds(chain_, m.q, m.qd, dt_, u_prev_, jerk_,
                                                 options_.interpolation_step, bounds_);
  // Where the plan's acceleration change is beyond J h (the clamp then cuts it).
  for (int a = 0; a < n_; ++a) {
    const double change = (wanted_[a] - m.qd[a]) / dt_ - u_prev_[a];
    if (std::abs(change) > jerk_[a] * options_.interpolation_step) ++status_.jerk_limited_joints;
  }
  const CorrectionResult limited =
      limit_keeping_normal(bounds_.lower, bounds_.upper, wanted_, jn_, cmd_);
  const int held = held_joint(limited);
  const char* held_by = held >= 0 ? to_string(held_kind(bounds_, cmd_, held)) : "";
  // Once more on the sum, then the limits again: the clamp's interval always holds the
  // command actually sent, so a motion faster than the cap is braked as hard as the
  // acceleration limits allow.
  if (cap_tool_speed(cmd_, held >= 0)) {
    cmd_ = cmd_.cwiseMax(bounds_.lower).cwiseMin(bounds_.upper);
    status_.speed_capped = true;
  }
  status_.limited_joints = limited.limited;
  status_.decoupled = limited.decoupled;
  watch_for_safe_stop(held);
  if (limited.binding >= 0) {
    char why[160];
    char what[48];
    if (held >= 0) {
      std::snprintf(what, sizeof what, "held at its limit (%s)", held_by);
    } else {
      std::snprintf(what, sizeof what, "limited by the jerk bound");
    }
    std::snprintf(why, sizeof why, "joint %d %s%s", (held >= 0 ? held : limited.binding) + 1, what,
                  limited.decoupled ? ", the others keep the normal velocity"
                                    : ": normal velocity not kept (no free joint moves along n)");
    if (!status_.message.empty()) status_.message += "; ";
    status_.message += why;
  }
  // The input actually applied this period, for the input-rate term of the next solve and
  // the next jerk bound (the acceleration of the ramp the robot interface makes of it).
  u_prev_ = (cmd_ - m.qd) / dt_;
  if (!u_prev_.allFinite()) u_prev_.setZero();
  if (options_.solve_mode == SolveMode::kRealTime) prepare_next(m);
  return cmd_;
}

// (a) warm start: the previous solution, shifted by one period.
void PpfcController::shifted_guess() {
  if (have_solution_) {
    mu_guess_.head((hp_ - 1) * n_) = mu_prev_.tail((hp_ - 1) * n_);
    mu_guess_.tail(n_) = mu_prev_.tail(n_);
  } else {
    mu_guess_.setZero();
  }
}

void PpfcController::solve_ocp() {
  shifted_guess();
  if (options_.solve_mode == SolveMode::kConverged) {
    driver_.solve(*solver_, mu_guess_, solution_);
    return;
  }
  // The first period, or one after a failure or a stop, has no preparation yet: it is
  // made at the measured state (and counted as preparation, not as latency).
  if (!driver_.prepared()) {
    nlp::Stopwatch clock;
    driver_.prepare(*solver_, mu_guess_);
    status_.preparation_time += clock.seconds();
  }
  driver_.feedback(*solver_, solution_);
}

// The state the next measurement is expected at: the command held over the period (the
// plant tracks velocity commands), the input just applied, the current segment.
void PpfcController::prepare_next(const Measurement& m) {
  const bool solving =
      stop_code_.empty() && !end_reached_ &&
      (status_.mode == ControlMode::kNormal || status_.mode == ControlMode::kReuse);
  if (!solving) return;
  nlp::Stopwatch clock;
  state_.q = m.q + dt_ * cmd_;
  state_.qd = cmd_;
  state_.u0 = u_prev_;
  state_.k0 = tracker_.index();
  ocp_->set_state(state_);
  shifted_guess();
  driver_.prepare(*solver_, mu_guess_);
  status_.preparation_time += clock.seconds();
}

// --- TrackingController -------------------------------------------------------------------

TrackingController::TrackingController(kinematics::Chain chain, problems::Path path,
                                       std::unique_ptr<ExternalController> external,
                                       TrackingOptions options)
    : chain_(std::move(chain)),
      path_(std::move(path)),
      external_(std::move(external)),
      options_(options),
      kin_(chain_),
      tracker_(path_),
      dls_(5, chain_.num_joints(), options.damping) {
  if (!external_) external_ = std::make_unique<NoExternalController>();
  cmd_.setZero(chain_.num_joints());
  task_.setZero(5, chain_.num_joints());
  twist_.setZero(5);
}

const VectorXd& TrackingController::update(const Measurement& m) {
  status_ = ControlStatus{};
  if (m.q.size() != chain_.num_joints() || !m.q.allFinite() || !m.qd.allFinite()) {
    cmd_.setZero();
    status_.mode = ControlMode::kDecelerate;
    status_.message = "invalid joint measurement: holding";
    return cmd_;
  }
  if (start_time_ < 0.0) start_time_ = m.time;
  kinematics::compute_jacobian(chain_, kin_, m.q);
  status_.tracked = tracker_.update(kin_.position);

  // The time law: arc length v_d t along the path.
  const double s = std::min(path_.length(), options_.v_d * (m.time - start_time_));
  while (ref_segment_ < path_.last_segment() &&
         path_.segment(ref_segment_).arc_start + path_.segment(ref_segment_).length < s) {
    ++ref_segment_;
  }
  const auto& seg = path_.segment(ref_segment_);
  const double lambda = s - seg.arc_start;
  const Eigen::Vector3d p_ref = path_.desired_point(ref_segment_, lambda);
  const Eigen::Vector3d n_ref = path_.desired_axis(ref_segment_, lambda);
  const Eigen::Vector3d& n = kin_.axis;
  const bool moving = s < path_.length();

  // Tangential position (the normal component belongs to the external controller).
  const Eigen::Matrix3d Pt = Eigen::Matrix3d::Identity() - n * n.transpose();
  Eigen::Vector3d v = Pt * ((moving ? options_.v_d : 0.0) * seg.e +
                            options_.position_gain * (p_ref - kin_.position));
  ExternalInput in = m.process;
  in.time = m.time;
  in.dt = options_.dt;
  double vn = external_->normal_velocity(in);
  if (!std::isfinite(vn)) vn = 0.0;
  status_.normal_velocity = vn;
  status_.external_event = external_->event();
  v += vn * n;
  // Axis alignment: the two rotations that tilt n; the rotation about n stays free.
  const Eigen::Vector3d w = options_.orientation_gain * n.cross(n_ref);
  const Eigen::Vector3d b1 = problems::perpendicular_unit(n);
  const Eigen::Vector3d b2 = n.cross(b1);
  task_.topRows<3>() = kin_.jacobian.topRows<3>();
  task_.row(3) = b1.transpose() * kin_.jacobian.bottomRows<3>();
  task_.row(4) = b2.transpose() * kin_.jacobian.bottomRows<3>();
  twist_.head<3>() = v;
  twist_[3] = b1.dot(w);
  twist_[4] = b2.dot(w);
  dls_.solve(task_, twist_, cmd_);
  status_.limited_joints = limit_to_joint_limits(chain_, m.q, m.qd, options_.dt, cmd_);
  // At the end: tangentially at the last point (the normal offset belongs to the
  // external controller) and at rest up to the external controller's corrections.
  const Eigen::Vector3d to_end = path_.point(path_.num_points() - 1) - kin_.position;
  if (!moving && (Pt * to_end).norm() < 1e-4 && m.qd.lpNorm<Eigen::Infinity>() < 1e-3) {
    status_.mode = ControlMode::kStopped;
  } else if (!moving) {
    status_.mode = ControlMode::kFinishing;
  }
  return cmd_;
}

}  // namespace ppfc::control
