// The scenario's defaults and the names of its enum-like fields; reading, validation and
// writing are in scenario_reader.cpp, scenario_validation.cpp and scenario_writer.cpp.
#include "ppfc/sim/scenario.hpp"

#include <array>
#include <numbers>
#include <utility>

#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/kinematics/panda.hpp"

namespace ppfc::sim {

Eigen::VectorXd panda_home() {
  Eigen::VectorXd q(7);
  const double pi = std::numbers::pi;
  q << 0.0, -pi / 4, 0.0, -3 * pi / 4, 0.0, pi / 2, pi / 4;
  return q;
}

Eigen::Isometry3d ToolOffset::transform() const {
  return kinematics::transform_from_xyz_rpy(x, y, z, roll, pitch, yaw);
}

Eigen::Isometry3d CalibrationConfig::transform() const {
  return calibration_error(translation_mm, rotation_deg, translation_direction, rotation_axis,
                           pivot);
}

Scenario default_scenario() {
  Scenario s;
  s.description =
      "3-D bio-printing on a forearm-like cylinder (radius 40 mm, axis along y through "
      "(0.45, 0, 0.36) m) with the embedded Panda and a 0.1 m print head; 28 mm x 28 mm "
      "raster at 0.8 mm; true surface off by 2 mm and 1 degree";
  s.simulation.start.q = panda_home();
  s.simulation.start.seed = panda_home();
  s.simulation.start.nominal = panda_home();
  s.robot.acceleration_limits.assign(kinematics::kPandaAccelerationLimits.begin(),
                                     kinematics::kPandaAccelerationLimits.end());
  // Recovery from a state outside the OCP's feasible set (docs/ocp.md "Limits that bind").
  s.ocp.braking_constraint = true;
  s.ocp.position_slack_penalty = 1e6;
  s.robot.jerk_limits.assign(kinematics::kPandaJerkLimits.begin(),
                             kinematics::kPandaJerkLimits.end());
  return s;
}

// ============================================================ enum-like fields
namespace {

template <class E, std::size_t N>
using NameTable = std::array<std::pair<E, const char*>, N>;

// One table per type, in the order error messages list the names.
constexpr NameTable<SurfaceShape, 5> kSurfaceShapes{{{SurfaceShape::kCylinder, "cylinder"},
                                                     {SurfaceShape::kEllipsoid, "ellipsoid"},
                                                     {SurfaceShape::kPlane, "plane"},
                                                     {SurfaceShape::kFillet, "fillet"},
                                                     {SurfaceShape::kScan, "scan"}}};
constexpr NameTable<PathSource, 3> kPathSources{
    {{PathSource::kRaster, "raster"}, {PathSource::kCsv, "csv"}, {PathSource::kFillet, "fillet"}}};
constexpr NameTable<ExternalControllerKind, 3> kExternalKinds{
    {{ExternalControllerKind::kLayerHeight, "layer_height"},
     {ExternalControllerKind::kContactForce, "contact_force"},
     {ExternalControllerKind::kNone, "none"}}};
constexpr NameTable<ControllerKind, 2> kControllerKinds{
    {{ControllerKind::kPpfc, "ppfc"}, {ControllerKind::kTracking, "tracking"}}};
constexpr NameTable<PlantKind, 2> kPlantKinds{
    {{PlantKind::kKinematic, "kinematic"}, {PlantKind::kMujoco, "mujoco"}}};
constexpr NameTable<StartMode, 2> kStartModes{
    {{StartMode::kAuto, "auto"}, {StartMode::kExplicit, "explicit"}}};
constexpr NameTable<DeadlineClock, 2> kDeadlineClocks{
    {{DeadlineClock::kWall, "wall"}, {DeadlineClock::kInjected, "injected"}}};
constexpr NameTable<problems::SegmentSwitching, 2> kSegmentSwitchings{
    {{problems::SegmentSwitching::kEndPlane, "end_plane"},
     {problems::SegmentSwitching::kBisector, "bisector"}}};
constexpr NameTable<problems::AxisInterpolation, 3> kAxisInterpolations{
    {{problems::AxisInterpolation::kExtrapolated, "extrapolated"},
     {problems::AxisInterpolation::kClamped, "clamped"},
     {problems::AxisInterpolation::kBlended, "blended"}}};
// The scenario's names ("gauss_newton"), not nlp::to_string's ("gauss-newton").
constexpr NameTable<nlp::HessianChoice, 4> kHessianChoices{
    {{nlp::HessianChoice::kAuto, "auto"},
     {nlp::HessianChoice::kExact, "exact"},
     {nlp::HessianChoice::kGaussNewton, "gauss_newton"},
     {nlp::HessianChoice::kQuasiNewton, "quasi_newton"}}};
constexpr NameTable<control::NormalProjection, 3> kProjections{
    {{control::NormalProjection::kJointSpace, "joint_space"},
     {control::NormalProjection::kTaskSpace, "task_space"},
     {control::NormalProjection::kNone, "none"}}};

constexpr NameTable<control::SolveMode, 2> kSolveModes{
    {{control::SolveMode::kConverged, "converged"}, {control::SolveMode::kRealTime, "rti"}}};

constexpr const auto& names_of(control::SolveMode) {
  return kSolveModes;
}
constexpr const auto& names_of(SurfaceShape) {
  return kSurfaceShapes;
}
constexpr const auto& names_of(PathSource) {
  return kPathSources;
}
constexpr const auto& names_of(ExternalControllerKind) {
  return kExternalKinds;
}
constexpr const auto& names_of(ControllerKind) {
  return kControllerKinds;
}
constexpr const auto& names_of(PlantKind) {
  return kPlantKinds;
}
constexpr const auto& names_of(StartMode) {
  return kStartModes;
}
constexpr const auto& names_of(DeadlineClock) {
  return kDeadlineClocks;
}
constexpr const auto& names_of(problems::SegmentSwitching) {
  return kSegmentSwitchings;
}
constexpr const auto& names_of(problems::AxisInterpolation) {
  return kAxisInterpolations;
}
constexpr const auto& names_of(nlp::HessianChoice) {
  return kHessianChoices;
}
constexpr const auto& names_of(control::NormalProjection) {
  return kProjections;
}

}  // namespace

template <class E>
const char* enum_name(E value) {
  for (const auto& [v, name] : names_of(E{})) {
    if (v == value) return name;
  }
  return "?";
}

template <class E>
std::optional<E> enum_from_name(std::string_view name) {
  for (const auto& [v, n] : names_of(E{})) {
    if (name == n) return v;
  }
  return std::nullopt;
}

template <class E>
std::string enum_names() {
  std::string list;
  for (const auto& entry : names_of(E{})) {
    if (!list.empty()) list += ", ";
    list += entry.second;
  }
  return list;
}

template <class E>
E parse_enum(std::string_view name, std::string_view key) {
  if (const auto value = enum_from_name<E>(name)) return *value;
  throw ScenarioError(std::string(key) + ": unknown value \"" + std::string(name) +
                      "\" (known: " + enum_names<E>() + ")");
}

#define PPFC_SIM_SCENARIO_ENUM(E)                                \
  template const char* enum_name<E>(E);                          \
  template std::optional<E> enum_from_name<E>(std::string_view); \
  template std::string enum_names<E>();                          \
  template E parse_enum<E>(std::string_view, std::string_view);
PPFC_SIM_SCENARIO_ENUM(SurfaceShape)
PPFC_SIM_SCENARIO_ENUM(PathSource)
PPFC_SIM_SCENARIO_ENUM(ExternalControllerKind)
PPFC_SIM_SCENARIO_ENUM(ControllerKind)
PPFC_SIM_SCENARIO_ENUM(PlantKind)
PPFC_SIM_SCENARIO_ENUM(StartMode)
PPFC_SIM_SCENARIO_ENUM(DeadlineClock)
PPFC_SIM_SCENARIO_ENUM(problems::SegmentSwitching)
PPFC_SIM_SCENARIO_ENUM(problems::AxisInterpolation)
PPFC_SIM_SCENARIO_ENUM(nlp::HessianChoice)
PPFC_SIM_SCENARIO_ENUM(control::NormalProjection)
PPFC_SIM_SCENARIO_ENUM(control::SolveMode)
#undef PPFC_SIM_SCENARIO_ENUM

const char* to_string(SurfaceShape shape) {
  return enum_name(shape);
}
const char* to_string(PathSource source) {
  return enum_name(source);
}
const char* to_string(PlantKind kind) {
  return enum_name(kind);
}
const char* to_string(ExternalControllerKind kind) {
  return kind == ExternalControllerKind::kRegistered ? "registered" : enum_name(kind);
}
const char* to_string(ControllerKind kind) {
  return enum_name(kind);
}
const char* to_string(StartMode mode) {
  return enum_name(mode);
}

}  // namespace ppfc::sim
