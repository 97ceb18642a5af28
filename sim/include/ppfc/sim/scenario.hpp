#pragma once
// A scenario: every parameter of one closed-loop run (docs/scenario.md documents the
// JSON format, every key, unit and default). default_scenario() is the embedded
// bio-printing case (scenarios/bioprinting.json is its to_json()).
//
// Reading is strict: unknown keys, wrong types, out-of-range values and inconsistent
// limits throw ScenarioError whose message is "<source>: <json.path>: <problem>".
// Missing keys take their defaults; to_json() writes every field of the resolved
// scenario (defaults filled in, relative files made absolute, random calibration
// directions drawn, the calibration transform and the tool offset written out).
//
// The scenario is data only; ppfc/sim/world.hpp builds the world (chain, surfaces, path,
// cost terms, start configuration) from it.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ppfc/control/controller.hpp"
#include "ppfc/nlp/solver.hpp"
#include "ppfc/problems/cost_registry.hpp"
#include "ppfc/problems/ocp_options.hpp"
#include "ppfc/problems/path.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/sim/faults.hpp"
#include "ppfc/sim/raster.hpp"
#include "ppfc/sim/sensor.hpp"
#include "ppfc/sim/variants.hpp"

namespace ppfc::sim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The Panda's usual home posture [0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4] (flange z down).
[[nodiscard]] Eigen::VectorXd panda_home();

/// Tool (print head) frame in the tip link frame: URDF-style xyz [m] and fixed-axis
/// roll-pitch-yaw [rad].
struct ToolOffset {
  double x = 0.0, y = 0.0, z = 0.1;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  [[nodiscard]] Eigen::Isometry3d transform() const;
};

struct RobotConfig {
  std::string urdf = "embedded:panda";  // "embedded:panda" or a URDF file
  std::string base_link = "panda_link0";
  std::string tip_link = "panda_link8";
  ToolOffset tool;
  /// [rad/s^2] one per joint; empty: the embedded Panda's (or +inf for other URDFs).
  std::vector<double> acceleration_limits;
  /// [rad/s^3] one per joint, kept by the safety clamp and counted by the simulated
  /// robot; empty: the embedded Panda's (none for other URDFs).
  std::vector<double> jerk_limits;
  /// [rad] narrower position limits than the URDF's, one per joint; empty: the URDF's.
  std::vector<double> position_lower, position_upper;
  double time_constant = 0.0;  // [s] low-level velocity tracking (RobotOptions)
  bool saturate_velocity = true;
};

// ---- the enum-like fields ---------------------------------------------------------
enum class SurfaceShape { kCylinder, kEllipsoid, kPlane, kFillet, kScan };
enum class PathSource { kRaster, kCsv, kFillet };  // "raster" | "csv" | "fillet"
// kRegistered: a kind from a control::ExternalControllerRegistry (a plugin's), named by
// ExternalControllerConfig::registered.
enum class ExternalControllerKind { kLayerHeight, kContactForce, kNone, kRegistered };
enum class ControllerKind { kPpfc, kTracking };  // "tracking": the time-parameterised baseline
enum class StartMode { kAuto, kExplicit };
enum class PlantKind { kKinematic, kMujoco };  // sim/plant.hpp
// What controller.solve_deadline is checked against: the solve's wall time, or only the
// injected budget_overrun faults (real solves count 0 s: reproducible under any load).
enum class DeadlineClock { kWall, kInjected };
const char* to_string(SurfaceShape shape);
const char* to_string(PathSource source);
const char* to_string(ExternalControllerKind kind);
const char* to_string(ControllerKind kind);
const char* to_string(StartMode mode);
const char* to_string(PlantKind kind);

// The JSON names of every enum-like field: the types above and the lower layers' enums
// the scenario uses (problems::SegmentSwitching, problems::AxisInterpolation,
// nlp::HessianChoice, control::NormalProjection, control::SolveMode), in the order errors list
// them.
/// The name of `value` as written in a scenario.
template <class E>
[[nodiscard]] const char* enum_name(E value);
/// The value named `name`; empty if there is none.
template <class E>
[[nodiscard]] std::optional<E> enum_from_name(std::string_view name);
/// The valid names, ", "-separated.
template <class E>
[[nodiscard]] std::string enum_names();
/// The value named `name`; throws ScenarioError "<key>: unknown value "<name>" (known:
/// <names>)".
template <class E>
[[nodiscard]] E parse_enum(std::string_view name, std::string_view key);

struct CylinderParams {
  double radius = 0.04;
  Eigen::Vector3d axis_point{0.45, 0.0, 0.36};
  Eigen::Vector3d axis_direction{0.0, 1.0, 0.0};
  Eigen::Vector3d reference_direction{0.0, 0.0, 1.0};
};
struct EllipsoidParams {
  Eigen::Vector3d center{0.45, 0.0, 0.32};
  Eigen::Vector3d semi_axes{0.05, 0.07, 0.08};
  Eigen::Vector3d rpy{0.0, 0.0, 0.0};  // orientation [rad]
};
struct PlaneParams {
  Eigen::Vector3d origin{0.45, 0.0, 0.40};
  Eigen::Vector3d normal{0.0, 0.0, 1.0};
  Eigen::Vector3d u_direction{1.0, 0.0, 0.0};
};
/// Two plates at 90 degrees (welding, docs/variants.md): see sim::Fillet.
struct FilletParams {
  Eigen::Vector3d origin{0.45, 0.0, 0.30};         // a point of the joint line
  Eigen::Vector3d joint_direction{0.0, 1.0, 0.0};  // along the joint
  Eigen::Vector3d bisector{0.0, 0.0, 1.0};         // into the free space between the plates
};
/// A scanned surface (docs/mesh.md): a mesh or point-cloud file and its projection
/// frame (the (u, v) of path.raster).
struct ScanParams {
  std::string file;       // .stl/.ply/.obj mesh or .ply/.xyz cloud (relative: to the scenario)
  std::string true_file;  // optional second scan as the truth (before the calibration error)
  double scale = 1.0;     // multiplies the file's coordinates (0.001: millimetres)
  Eigen::Vector3d frame_origin{0.45, 0.0, 0.40};
  Eigen::Vector3d frame_normal{0.0, 0.0, 1.0};
  Eigen::Vector3d frame_u_direction{1.0, 0.0, 0.0};
};
struct SurfaceConfig {
  SurfaceShape shape = SurfaceShape::kCylinder;
  ScanParams scan;  // written only when shape is "scan"
  CylinderParams cylinder;
  EllipsoidParams ellipsoid;
  PlaneParams plane;
  FilletParams fillet;  // written only when shape is "fillet"
};

/// The nominal -> true surface transform (see calibration_error()).
struct CalibrationConfig {
  double translation_mm = 2.0;
  double rotation_deg = 1.0;
  Eigen::Vector3d translation_direction{0.0, 0.0, -1.0};  // the true skin lies lower
  Eigen::Vector3d rotation_axis{1.0, 0.0, 0.0};           // tilts the arm's axis
  Eigen::Vector3d pivot{0.45, 0.0, 0.40};                 // the raster centre
  /// If true, the two directions are drawn from `seed` (random_calibration_directions)
  /// when the scenario is read and written resolved.
  bool random_directions = false;
  std::uint64_t seed = 1;
  [[nodiscard]] Eigen::Isometry3d transform() const;
};

struct PathConfig {
  PathSource source = PathSource::kRaster;  // kFillet needs surface.shape "fillet"
  std::string csv_file;                     // for kCsv (relative: to the scenario file)
  // Algorithm 1's switching rule: "bisector" (ppfc's default: the letter's rule can
  // stall at corners turning by more than 90 degrees, docs/path.md) or "end_plane" (the
  // letter's).
  problems::SegmentSwitching segment_switching = problems::SegmentSwitching::kBisector;
  RasterOptions raster;
  FilletPathOptions fillet;  // for "fillet" (written only then)
};

using BackendValue = std::variant<int, double, std::string>;
struct SolverConfig {
  std::string name = "gpsqp";  // a registered backend (nlp::solver_names())
  double tolerance = 1e-6;
  int max_iterations = 50;
  double time_budget = 0.0;  // [s] per solve; <= 0: none
  nlp::HessianChoice hessian = nlp::HessianChoice::kAuto;
  int print_level = 0;
  std::map<std::string, BackendValue> backend;
};

struct ExternalControllerConfig {
  ExternalControllerKind kind = ExternalControllerKind::kLayerHeight;
  double k_h = 5.0;     // [1/s] gain of eq. 22
  double h_d = 0.0008;  // [m] desired layer height
  // layer_height: an optional integral term (control::LayerHeightController), 0 = eq. 22.
  double k_i = 0.0;               // [1/s^2]
  double integral_limit = 0.002;  // [m/s] bound of the integral term's velocity
  // contact_force (polishing, docs/variants.md): v_n = gain (desired_force - F_m), the
  // force F_m = stiffness * penetration + noise from a simulated contact. Written only
  // when kind is "contact_force".
  double stiffness = 5000.0;    // [N/m]
  double desired_force = 10.0;  // [N]
  double gain = 1e-3;           // [m/(N s)]
  double noise = 0.1;           // [N] standard deviation of the force sensor
  double max_speed = 0.02;      // [m/s] saturation of v_n
  // layer_height: the reading guard (control::ReadingGuard).
  double max_reading_age = 0.1;  // [s] older (stale) readings hold the decoupled DoF
  double outlier_gate = 0.001;   // [m] jumps beyond are rejected as outliers
  // kRegistered: the kind's name in the registry (RunOptions::external_controllers)
  // and its parameters (external_controller.params), checked by its factory when the
  // ClosedLoop is built.
  std::string registered;
  std::map<std::string, double> params;
};

/// One entry of ocp.costs: a cost term by its name in a problems::CostTermRegistry, its
/// weight and its parameters.
struct CostTermConfig {
  std::string term;
  double weight = 1.0;
  problems::TermParameters params;
};

// Which controller runs the loop, and its own parameters.
struct ControllerConfig {
  ControllerKind kind = ControllerKind::kPpfc;
  // Block (a): converged (Algorithm 2 to convergence) | rti (one prepared SQP iteration).
  control::SolveMode mode = control::SolveMode::kConverged;
  // Block (c): task_space | joint_space (the letter's) | none.
  control::NormalProjection projection = control::NormalProjection::kTaskSpace;
  double external_damping = 1e-3;      // damped pseudo-inverse of the external controller
  double brake_fraction = 0.5;         // braking acceleration / acceleration limit
  double stop_time = 0.5;              // [s] speed ramp before the path end
  double stall_time = 0.5;             // [s] held at a limit without progress: safe stop
  double held_drift = 5e-4;            // [m] lateral growth over stall_time while held: stall
  double max_tool_speed_factor = 4.0;  // tool speed cap with a fresh plan [v_d]
  double max_lateral_error = 0.005;    // [m] beyond: safe stop ("left_path")
  double position_gain = 20.0;         // [1/s] tracking baseline
  double orientation_gain = 20.0;      // [1/s] tracking baseline
  double tracking_damping = 1e-3;      // tracking baseline
  double solve_deadline = 0.0;         // [s] later solutions are discarded; 0: no deadline
  DeadlineClock deadline_clock = DeadlineClock::kWall;
};

struct StartConfig {
  StartMode mode = StartMode::kAuto;      // kAuto: IK onto the path start (+ offset)
  Eigen::VectorXd q;                      // explicit start [rad] (default: the home posture)
  Eigen::Vector3d offset{0.0, 0.0, 0.0};  // [m] world offset of the IK target point
  Eigen::VectorXd seed;                   // IK seed (default: home)
  Eigen::VectorXd nominal;                // IK null-space posture (default: home)
  double limit_margin = 0.1;              // [rad] the IK keeps this far from the position limits
};

/// The most robot steps per control period (ocp.dt / simulation.dt) and control periods
/// per run (simulation.duration / ocp.dt) a scenario may ask for (docs/scenario.md).
inline constexpr double kMaxSubsteps = 1e4;
inline constexpr double kMaxPeriods = 1e7;

struct SimulationConfig {
  double dt = 1e-3;            // [s] integration step of the robot
  double duration = 120.0;     // [s] hard limit of a run
  double settling_time = 5.0;  // [s] statistics ignore t < settling_time
  StartConfig start;
};

/// The plant (sim/plant.hpp, docs/scenario.md "plant"). Every field but `kind` is the
/// MuJoCo plant's (ppfc/sim/mujoco_plant.hpp); written only when kind is "mujoco".
struct PlantConfig {
  PlantKind kind = PlantKind::kKinematic;
  double tool_mass = 0.3;             // [kg] the print head, known to the joint controller
  double payload_mass = 0.0;          // [kg] at the TCP, unknown to the joint controller
  double stiffness = 2500.0;          // [1/s^2] joint impedance K (per unit inertia)
  double damping = 100.0;             // [1/s] joint impedance D
  std::vector<double> torque_limits;  // [N m] one per joint; empty: the URDF's efforts
  double torque_rate_limit = 1000.0;  // [N m/s]
  double friction_scale = 1.0;        // x the identified Panda friction (0: none)
  bool friction_compensation = true;  // the joint controller compensates the friction model
  // x the identified friction in the joint controller's model (a friction mismatch
  // study); unset: friction_scale (the controller knows the plant's friction).
  std::optional<double> friction_model_scale;
  double latency_periods = 1.0;  // command latency [control periods, ocp.dt]
  double noise_q = 1e-6;         // [rad] standard deviation of the measured q
  double noise_qd = 1e-4;        // [rad/s] of the measured q'
  std::uint64_t seed = 1;
};

struct Scenario {
  std::string name = "bioprinting";
  std::string description;
  RobotConfig robot;
  SurfaceConfig surface;
  CalibrationConfig calibration;
  PathConfig path;
  problems::OcpOptions ocp;
  /// ocp.costs: the cost terms by registry name; empty: the letter's six terms with
  /// ocp.weights, the axis and velocity terms in the forms ocp.axis_term and
  /// ocp.velocity_term select (default_cost_terms).
  std::vector<CostTermConfig> costs;
  SolverConfig solver;
  ExternalControllerConfig external_controller;
  ControllerConfig controller;
  SensorOptions sensor;
  SimulationConfig simulation;
  PlantConfig plant;
  /// Fault injection windows (sim/faults.hpp); empty: none.
  std::vector<FaultWindow> faults;
};

/// The embedded bio-printing case on the embedded Panda (docs/scenario.md).
[[nodiscard]] Scenario default_scenario();
/// Reads a scenario file; relative file names inside are resolved against its folder.
/// ocp.costs are checked against `registry` (default: every built-in term).
[[nodiscard]] Scenario load_scenario(
    const std::filesystem::path& file,
    const problems::CostTermRegistry& registry = problems::builtin_term_registry());
/// A scenario file (empty: the embedded default) with `overrides`, a JSON object merged
/// over it (RFC 7386 merge patch) before it is read, so every default and check applies
/// to the result as to a file: what `ppfc simulate --urdf ... --path ...` reads.
[[nodiscard]] Scenario load_scenario_with_overrides(
    const std::filesystem::path& file, std::string_view overrides,
    const problems::CostTermRegistry& registry = problems::builtin_term_registry());
/// Parses JSON text; `source` names it in error messages; relative file names are
/// resolved against `base_directory` (empty: the current directory).
[[nodiscard]] Scenario parse_scenario(
    std::string_view text, std::string_view source = "<text>",
    const std::filesystem::path& base_directory = {},
    const problems::CostTermRegistry& registry = problems::builtin_term_registry());
/// The resolved scenario as JSON (every field; 2-space indented).
[[nodiscard]] std::string to_json(const Scenario& scenario);
/// Writes to_json(scenario) to a file; throws ScenarioError if it cannot.
void write_scenario(const Scenario& scenario, const std::filesystem::path& file);

/// An `ppfc ocp eval` problem file (docs/ocp-eval.md): the robot, path and ocp sections
/// of a scenario plus one OCP state and a decision vector.
struct OcpProblemFile {
  Scenario scenario;  // robot, surface/path and ocp sections as read (others default)
  Eigen::VectorXd q, qd, u0;
  std::size_t k0 = 0;
  Eigen::VectorXd mu;  // empty: zeros
};
[[nodiscard]] OcpProblemFile parse_ocp_problem(
    std::string_view text, std::string_view source,
    const std::filesystem::path& base_directory = {},
    const problems::CostTermRegistry& registry = problems::builtin_term_registry());
[[nodiscard]] OcpProblemFile load_ocp_problem(
    const std::filesystem::path& file,
    const problems::CostTermRegistry& registry = problems::builtin_term_registry());

}  // namespace ppfc::sim
