#pragma once
// The plant of a closed-loop run (docs/simulation.md "Plants"): what receives the
// controller's joint-velocity command and returns the robot's joint state. Two kinds:
//   - kinematic: the model itself (RobotSimulator, sim/robot.hpp): a joint-velocity
//     integrator with an optional first-order lag, exact q and q';
//   - mujoco: the Panda's rigid-body dynamics in MuJoCo behind a 1 kHz joint
//     controller (torque limits, friction, noise, latency; ppfc::sim_mujoco,
//     ppfc/sim/mujoco_plant.hpp), built only where MuJoCo is installed.
// The closed loop reads the true state for its figures (forward kinematics, the
// sensors) and hands the measured one (noise, delays) to the controller.
#include <Eigen/Core>

#include <functional>
#include <memory>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/sim/sensor.hpp"

namespace ppfc::sim {

struct StepReport {
  bool command_saturated = false;  // some |q'_cmd,j| exceeded its velocity limit
  int saturated_joints = 0;        // how many
  double max_command_ratio = 0.0;  // max_j |q'_cmd,j| / q'_max,j
  bool limit_violated = false;     // q left [q_min, q_max] during this step
  int substeps = 0;
  double min_limit_margin = 0.0;  // smallest margin to the position limits in this step
  // Some joint was at a limit in this step: within kActiveMargin of a position limit,
  // or at kActiveRatio or more of its velocity or acceleration limit.
  bool limit_active = false;
};

// When a limit counts as active (StepReport::limit_active, the summary's
// limit_active_periods): 5 mrad (0.29 deg) from a position limit, 98 % of a rate limit.
inline constexpr double kActiveMargin = 5e-3;
inline constexpr double kActiveRatio = 0.98;

// The joint-limit counters of a simulated arm, fed every 1 ms sample of its state (the
// kinematic plant's and the MuJoCo plant's alike): position, velocity, acceleration
// (the difference of consecutive q') and jerk (of consecutive q'') limits, each kind
// counted separately (the real robot would stop with a reflex error), and the smallest
// margin to the position limits.
class JointLimitMonitor {
 public:
  /// `jerk_limits` empty: the chain's; throws std::invalid_argument for a wrong size.
  JointLimitMonitor(const kinematics::Chain& chain, const Eigen::VectorXd& jerk_limits);
  /// Forgets every count; (q0, q'0) is the first sample.
  void reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0);
  /// The state h seconds after the last sample: counts its violations into the totals
  /// and `rep` (limit_violated, limit_active, min_limit_margin).
  void sample(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double h, StepReport& rep);

  [[nodiscard]] const Eigen::VectorXd& position_lower() const { return q_min_; }
  [[nodiscard]] const Eigen::VectorXd& position_upper() const { return q_max_; }
  [[nodiscard]] const Eigen::VectorXd& velocity_limits() const { return qd_max_; }
  /// Number of (sample, joint) pairs with q_j outside [q_min,j, q_max,j].
  [[nodiscard]] long violations() const { return violations_; }
  /// Number of (sample, joint) pairs beyond the velocity / acceleration / jerk limit
  /// (relative tolerance 1e-9 for rounding), measured from the robot's state.
  [[nodiscard]] long velocity_violations() const { return velocity_violations_; }
  [[nodiscard]] long acceleration_violations() const { return acceleration_violations_; }
  [[nodiscard]] long jerk_violations() const { return jerk_violations_; }
  /// Largest ratio of |q'_j|, |q''_j| (0 without finite acceleration limits) and
  /// |q'''_j| to its limit seen.
  [[nodiscard]] double max_velocity_ratio() const { return max_vel_ratio_; }
  [[nodiscard]] double max_acceleration_ratio() const { return max_acc_ratio_; }
  [[nodiscard]] double max_jerk_ratio() const { return max_jerk_ratio_; }
  /// Per joint.
  [[nodiscard]] const Eigen::VectorXi& joint_violations() const { return joint_violations_; }
  /// Smallest min_j min(q_j - q_min,j, q_max,j - q_j) seen so far [rad] (negative once
  /// a limit was crossed), including the first sample.
  [[nodiscard]] double min_limit_margin() const { return min_margin_; }

 private:
  double margin(const Eigen::VectorXd& q) const;
  // Counts the rate violations of the last sample; true if a rate limit was active.
  bool check_derivatives(const Eigen::VectorXd& qd, double h);

  Eigen::VectorXd q_min_, q_max_, qd_max_, qdd_max_, qdj_max_;
  Eigen::VectorXd qd_old_, acc_;  // the last sample's q' and q''
  bool have_acc_ = false;         // acc_ holds a sample (jerk needs two)
  long violations_ = 0;
  Eigen::VectorXi joint_violations_;
  double min_margin_ = 0.0;
  double max_acc_ratio_ = 0.0;
  long velocity_violations_ = 0, acceleration_violations_ = 0, jerk_violations_ = 0;
  double max_vel_ratio_ = 0.0, max_jerk_ratio_ = 0.0;
};

struct Scenario;
struct World;

// A plant's own figures beyond the joint-limit counters (JointLimitMonitor).
struct PlantFigures {
  // (1 ms sample, joint) pairs whose demanded torque exceeded the torque limit (and was
  // clipped to it), and the largest |tau_demand| / tau_max seen; 0 on a kinematic plant.
  long torque_limit_violations = 0;
  double max_torque_ratio = 0.0;
  long torque_rate_limited = 0;  // (sample, joint) pairs clipped by the torque-rate limit
};

// The contact of the tool with the true surface as a physics plant computes it (the
// MuJoCo plant's contact of its tool geometry), after the last step.
struct PlantContact {
  bool contact = false;
  double penetration = 0.0;  // [m] deepest
  double force = 0.0;        // [N] total normal force on the tool
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// Holds q'_cmd for dt_step seconds (the robot's 1 kHz loop inside); throws
  /// std::invalid_argument for a command of the wrong size or not finite.
  virtual StepReport step(const Eigen::VectorXd& qd_cmd, double dt_step) = 0;
  /// The true joint state (the figures and the sensors use it).
  [[nodiscard]] virtual const Eigen::VectorXd& q() const = 0;
  [[nodiscard]] virtual const Eigen::VectorXd& qd() const = 0;
  /// The joint state as the controller reads it (noise; equal to q(), qd() if none).
  [[nodiscard]] virtual const Eigen::VectorXd& measured_q() const { return q(); }
  [[nodiscard]] virtual const Eigen::VectorXd& measured_qd() const { return qd(); }
  /// How old the command the joint controller tracks now is [s] (its latency; 0: none).
  [[nodiscard]] virtual double command_delay() const { return 0.0; }
  [[nodiscard]] virtual const JointLimitMonitor& limits() const = 0;
  [[nodiscard]] virtual PlantFigures figures() const { return {}; }
  /// The plant's own ray cast onto the true surface, for the distance sensor (null: the
  /// closed loop casts on ppfc's true surface; the kinematic plant).
  [[nodiscard]] virtual const RayCaster* ray_caster() const { return nullptr; }
  /// Whether contact() is the plant's (the closed loop's contact_force sensor reads it
  /// instead of its spring model).
  [[nodiscard]] virtual bool simulates_contact() const { return false; }
  [[nodiscard]] virtual PlantContact contact() const { return {}; }
  /// Robot-side velocity command saturations: steps, and the worst ratio.
  [[nodiscard]] virtual long saturated_steps() const = 0;
};

/// Makes the plant of a scenario whose plant.kind is not kinematic (RunOptions).
using PlantFactory =
    std::function<std::unique_ptr<Plant>(const Scenario& scenario, const World& world)>;

/// The kinematic plant (RobotSimulator) of a scenario.
[[nodiscard]] std::unique_ptr<Plant> make_kinematic_plant(const Scenario& scenario,
                                                          const World& world);

}  // namespace ppfc::sim
