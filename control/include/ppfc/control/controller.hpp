#pragma once
// The closed-loop controllers (method.md section 6, Fig. 4). Each control period a
// controller receives the measured joint state and the process sensor reading and
// returns a joint-velocity command for the robot's velocity interface.
//
// PpfcController, per period:
//   (a) OCP solve (Algorithm 2) warm-started from the shifted previous solution -> u_1
//   (b) q'_ppfc = q' + dt u_1
//   (c) q'_c = (I - j_n^T j_n / (j_n j_n^T)) q'_ppfc with j_n = n^T J_p: no tool velocity
//       along n from the PPFC
//   (d) q'_dec = J^+ [p'_dec n; 0] from the external controller (damped pseudo-inverse)
//   command q'_cmd = q'_c + q'_dec, then limited (joint_limits.hpp) so that no joint
//   position, velocity, acceleration or jerk limit is exceeded and every joint can still
//   stop inside its range (the jerk as the robot interface's interpolation makes it:
//   ControllerOptions::interpolation_step).
// On a failed or unusable solve it degrades in steps: reuse the shifted previous
// solution (up to hp - 1 periods), then decelerate to rest; it says so in the status.
// At the end of the path it ramps the speed down, stops, and reports finished().
#include <Eigen/Core>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ppfc/control/external.hpp"
#include "ppfc/control/joint_limits.hpp"
#include "ppfc/control/ocp_driver.hpp"
#include "ppfc/kinematics/chain.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/path.hpp"

namespace ppfc::control {

// What the controller measures each period.
struct Measurement {
  double time = 0.0;
  Eigen::VectorXd q, qd;
  ExternalInput process;  // the process sensor (time and dt are filled by the controller)
};

// How a period's command was obtained.
enum class ControlMode {
  kNormal,      // fresh OCP solution
  kReuse,       // solve failed: the shifted previous solution
  kDecelerate,  // no usable solution left: braking to rest
  kFinishing,   // end of the path reached: braking to rest
  kStopped,     // at rest at the end of the path
  kSafeStop,    // stopped short of the end (stalled at a limit, left the path): braking
};
const char* to_string(ControlMode mode);

struct ControlStatus {
  ControlMode mode = ControlMode::kNormal;
  nlp::SolveStatus solve_status = nlp::SolveStatus::kConverged;
  std::string message;            // why the mode is not kNormal
  double solve_time = 0.0;        // seconds (OCP solve only; RTI: the feedback, i.e. the latency)
  double preparation_time = 0.0;  // seconds, RTI: the preparations run this period
  int iterations = 0;             // inner solver iterations, summed over Algorithm 2
  int outer_iterations = 0;
  nlp::SolveCounters counters;      // what the inner solves did, summed over Algorithm 2
  nlp::SolveTimers timers;          // where their time went [s]
  problems::TrackedPoint tracked;   // Algorithm 1 at the measured tool position
  double normal_velocity = 0.0;     // external controller output [m/s]
  std::string_view external_event;  // the external controller's event (empty: none)
  int limited_joints = 0;           // joints whose command was limited for safety
  int jerk_limited_joints = 0;      // of which the plan wanted more than the jerk bound allows
  // False: a joint at its limit left no free joint to keep the tool velocity along n
  // (the decoupling) while keeping the limits.
  bool decoupled = true;
  int nonviable_joints = 0;   // joints that could not stop inside their range any more
  bool speed_capped = false;  // the sum command was slowed to the tool speed cap
  bool solve_failed = false;
  bool solve_late = false;  // the solution came after the deadline and was discarded
  // Why the controller is stopping short of the path end (kSafeStop): "stalled_at_limit"
  // or "left_path"; empty otherwise. The message says more.
  std::string_view stop_reason;
};

// Block (c): how the tool velocity along n induced by the PPFC is removed.
enum class NormalProjection {
  kJointSpace,  // the letter's: q'_c = (I - j_n^T j_n / (j_n j_n^T)) q'_ppfc, j_n = n^T J_p
  kTaskSpace,   // q'_c = q'_ppfc - J^+ [n n^T J_p q'_ppfc; 0]: removes only the normal
                // translation, leaving the other five tool velocities as planned
  kNone,        // no projection (for comparisons)
};
const char* to_string(NormalProjection p);

// How block (a) solves the OCP each period.
enum class SolveMode {
  kConverged,  // Algorithm 2 to convergence (the letter's)
  kRealTime,   // one SQP iteration, prepared before the measurement (OcpDriver::prepare)
};
const char* to_string(SolveMode mode);

struct ControllerOptions {
  SolveMode solve_mode = SolveMode::kConverged;
  NormalProjection projection = NormalProjection::kTaskSpace;
  // Damping of the pseudo-inverse used for the external controller's joint velocities.
  double external_damping = 1e-3;
  // Braking acceleration used when decelerating, as a fraction of each joint's
  // acceleration limit.
  double brake_fraction = 0.5;
  // Speed ramp at the end of the path: v = min(v_d, remaining arc length / stop_time).
  double stop_time = 0.5;
  // The controller reports finished() when the path end is reached and |q'| < this.
  double rest_speed = 1e-4;
  // [m] the path end counts as reached this close to it (along the path).
  double end_tolerance = 1e-6;
  // Safe stops (docs/simulation.md "When a limit binds"): a joint held at its limit for
  // stall_time [s] while the tool advanced less than a quarter of v_d stall_time is a
  // stall ("stalled_at_limit"), and so is a lateral error that grew by more than
  // held_drift [m] over that window with a joint held (the tool still advances, but the
  // held joint no longer lets it keep the path); a lateral error beyond
  // max_lateral_error [m] is "left_path". Each brakes to rest and ends the run short of
  // the path end.
  double stall_time = 0.5;
  double held_drift = 5e-4;
  // The command's tool speed is capped at max_tool_speed_factor v_d with a fresh plan and
  // no joint held, and at v_d otherwise (a joint held at its limit, reuse, braking, safe
  // stop, finishing): near a singular edge the plan's joint motion can carry the tool at
  // hundreds of mm/s (scenarios/workspace_edge).
  double max_tool_speed_factor = 4.0;
  double max_lateral_error = 0.005;
  // [s] a solution whose solve took longer is late: a real-time loop has already had
  // to act, so it is discarded like a failed one (reuse / decelerate). <= 0: no
  // deadline (the default: a simulation then does not depend on the machine's speed).
  double solve_deadline = 0.0;
  // The robot interface's interpolation step [s] (the Panda's 1 kHz loop): it ramps the
  // velocity linearly from one command to the next in steps of h, so a period's
  // acceleration a_k = (c_k - c_{k-1}) / dt jumps within one step at its start and the
  // jerk the robot sees is (a_k - a_{k-1}) / h: the clamp keeps |a_k - a_{k-1}| <= J h.
  double interpolation_step = 1e-3;
  // [rad/s^3] per joint; empty: the chain's (URDF extension limits; +infinity: none,
  // the clamp is then the acceleration-limited one).
  Eigen::VectorXd jerk_limits;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  // One control period: returns q'_cmd (size n).
  virtual const Eigen::VectorXd& update(const Measurement& m) = 0;
  virtual const ControlStatus& status() const = 0;
  virtual bool finished() const = 0;
  // Why it finished short of the path end (empty: it did not).
  virtual std::string_view stop_reason() const { return {}; }
};

// Test and fault-injection hook: called with the OCP solution before it is used; may
// overwrite the status (to simulate a solver failure or a budget overrun) or the inputs.
using SolutionHook = std::function<void(OcpSolution&)>;

class PpfcController final : public Controller {
 public:
  PpfcController(std::shared_ptr<problems::PpfcOcp> ocp, std::unique_ptr<nlp::Solver> solver,
                 std::unique_ptr<ExternalController> external, ControllerOptions options = {});

  std::string name() const override { return "ppfc"; }
  const Eigen::VectorXd& update(const Measurement& m) override;
  const ControlStatus& status() const override { return status_; }
  bool finished() const override { return status_.mode == ControlMode::kStopped || at_rest_stop_; }
  std::string_view stop_reason() const override { return stop_code_; }

  void set_solution_hook(SolutionHook hook) { hook_ = std::move(hook); }
  problems::PpfcOcp& ocp() { return *ocp_; }
  const OcpSolution& last_solution() const { return solution_; }
  ExternalController& external() { return *external_; }

 private:
  void decelerate(const Measurement& m, Eigen::VectorXd& u) const;
  // The first joint held at a limit that stops it (-1: none); counts the jerk cuts.
  int held_joint(const CorrectionResult& limited);
  // held: held_joint()'s.
  void watch_for_safe_stop(int held);
  // Scales qd so that the tool's speed is at most the cap (v_d without a fresh plan or
  // with a joint held, max_tool_speed_factor v_d otherwise); true if it did.
  bool cap_tool_speed(Eigen::VectorXd& qd, bool held) const;
  // Block (a): fills solution_ from the OCP at the measured state (set before).
  void solve_ocp();
  // RTI: after the command, the preparation of the next period at its predicted state.
  void prepare_next(const Measurement& m);
  void shifted_guess();

  std::shared_ptr<problems::PpfcOcp> ocp_;
  std::unique_ptr<nlp::Solver> solver_;
  std::unique_ptr<ExternalController> external_;
  ControllerOptions options_;
  SolutionHook hook_;
  const kinematics::Chain& chain_;
  kinematics::ChainData kin_;
  problems::SegmentTracker tracker_;
  DampedLeastSquares dls_;
  DampedLeastSquares projection_;  // nearly undamped: the normal velocity must vanish
  int n_, hp_;
  double dt_;
  problems::OcpState state_;  // the OCP's state, assigned in place

  OcpDriver driver_;
  OcpSolution solution_;
  Eigen::VectorXd mu_prev_;  // last usable solution, shifted as periods pass
  int reuse_ = 0;            // periods served from mu_prev_
  bool have_solution_ = false;
  Eigen::VectorXd u_prev_, u1_, mu_guess_, qd_ppfc_, qd_c_, qd_dec_, cmd_, twist_;
  SafeIntervals bounds_;    // the safety limits of the command
  Eigen::VectorXd wanted_;  // the command before them
  Eigen::VectorXd jerk_;    // the jerk limits (u_prev_: the last period's acceleration)
  // Per joint: the longest the jerk bound can delay a change of acceleration (a full
  // reversal, 2 q''_max / (J h) periods) and how many periods in a row it has cut it.
  Eigen::VectorXd jerk_delay_;
  std::vector<long> jerk_cuts_;
  Eigen::RowVectorXd jn_;
  ControlStatus status_;
  bool end_reached_ = false;
  // Safe stop: its code ("stalled_at_limit", "left_path"; empty: none) and message; the
  // stall window, a ring over the last stall_time of moving periods: arc length, |lateral
  // error| and whether a joint was held, how many of them were, the last held joint.
  std::string stop_code_, stop_message_;
  long window_filled_ = 0, held_in_window_ = 0;
  int last_held_ = -1;
  double expected_in_window_ = 0.0;  // the progress the desired speeds asked for [m]
  std::vector<double> window_arcs_, window_expected_, window_lateral_;
  std::vector<int> window_held_;
  bool at_rest_stop_ = false;
};

// The classical alternative the letter argues against: a time-parameterised reference
// along the same path at v_d, tracked by resolved-rate (damped least-squares
// differential IK) control of the same DoFs (tangential position, tool axis), with the
// same external controller on the translation along n.
struct TrackingOptions {
  double position_gain = 20.0;     // [1/s]
  double orientation_gain = 20.0;  // [1/s]
  double damping = 1e-3;
  double dt = 0.01;
  double v_d = 0.005;
};

class TrackingController final : public Controller {
 public:
  TrackingController(kinematics::Chain chain, problems::Path path,
                     std::unique_ptr<ExternalController> external, TrackingOptions options);
  std::string name() const override { return "tracking"; }
  const Eigen::VectorXd& update(const Measurement& m) override;
  const ControlStatus& status() const override { return status_; }
  bool finished() const override { return status_.mode == ControlMode::kStopped; }

 private:
  kinematics::Chain chain_;
  problems::Path path_;
  std::unique_ptr<ExternalController> external_;
  TrackingOptions options_;
  kinematics::ChainData kin_;
  problems::SegmentTracker tracker_;
  DampedLeastSquares dls_;
  double start_time_ = -1.0;
  std::size_t ref_segment_ = 0;
  Eigen::VectorXd cmd_;
  Eigen::MatrixXd task_;
  Eigen::VectorXd twist_;
  ControlStatus status_;
};

}  // namespace ppfc::control
