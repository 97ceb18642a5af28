#include "ppfc/problems/variants.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

namespace ppfc::problems {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double parameter(const TermParameters& params, const std::string& key, double fallback) {
  const auto it = params.find(key);
  return it == params.end() ? fallback : it->second;
}

}  // namespace

void register_variant_terms(CostTermRegistry& registry) {
  if (!registry.contains("torch_angles")) {
    registry.add(
        "torch_angles",
        [](const TermParameters& params) -> std::shared_ptr<const StageResidual> {
          CostTermRegistry::check_parameters("torch_angles", params,
                                             {"work_angle_deg", "travel_angle_deg"});
          TorchAngles f;
          f.work_angle = kDeg * parameter(params, "work_angle_deg", 0.0);
          f.travel_angle = kDeg * parameter(params, "travel_angle_deg", 0.0);
          if (std::abs(f.work_angle) >= 0.5 * std::numbers::pi ||
              std::abs(f.travel_angle) >= 0.5 * std::numbers::pi) {
            throw std::invalid_argument(
                "cost term 'torch_angles': work_angle_deg and travel_angle_deg must be in "
                "(-90, 90)");
          }
          return std::make_shared<ToolSpaceResidual<TorchAngles>>("torch_angles", f, false);
        },
        "n - R(e_k, work) R(w_k, travel) n_d(p): torch work and travel (lead/lag) angles "
        "in the path frame (3 residuals)",
        [](const TermParameters& params, ProcessTargets& t) {
          t.torch = true;
          t.work_angle_deg = parameter(params, "work_angle_deg", 0.0);
          t.travel_angle_deg = parameter(params, "travel_angle_deg", 0.0);
        });
  }
  if (!registry.contains("weave_lateral")) {
    registry.add(
        "weave_lateral",
        [](const TermParameters& params) -> std::shared_ptr<const StageResidual> {
          CostTermRegistry::check_parameters("weave_lateral", params,
                                             {"amplitude_mm", "wavelength_mm"});
          WeaveLateral f;
          f.amplitude = 1e-3 * parameter(params, "amplitude_mm", 0.0);
          f.wavelength = 1e-3 * parameter(params, "wavelength_mm", 10.0);
          if (!(f.wavelength > 0.0)) {
            throw std::invalid_argument("cost term 'weave_lateral': wavelength_mm must be > 0");
          }
          return std::make_shared<ToolSpaceResidual<WeaveLateral>>("weave_lateral", f, false);
        },
        "w_k . (p - p_d,k) - A sin(2 pi s / lambda_w): lateral error against a weave "
        "pattern along the arc length s",
        [](const TermParameters& params, ProcessTargets& t) {
          t.weave = true;
          t.weave_amplitude_mm = parameter(params, "amplitude_mm", 0.0);
          t.weave_wavelength_mm = parameter(params, "wavelength_mm", 10.0);
        });
  }
  if (!registry.contains("axis_cone")) {
    registry.add(
        "axis_cone",
        [](const TermParameters& params) -> std::shared_ptr<const StageResidual> {
          CostTermRegistry::check_parameters("axis_cone", params, {"half_angle_deg"});
          const double half = parameter(params, "half_angle_deg", 5.0);
          if (!(half >= 0.0 && half < 90.0)) {
            throw std::invalid_argument("cost term 'axis_cone': half_angle_deg must be in [0, 90)");
          }
          AxisCone f;
          f.cos_half_angle = std::cos(kDeg * half);
          return std::make_shared<ToolSpaceResidual<AxisCone>>("axis_cone", f, false);
        },
        "max(0, cos(half_angle) - n . n_d(p)): tool tilt free inside a cone around n_d",
        [](const TermParameters& params, ProcessTargets& t) {
          t.cone = true;
          t.cone_half_angle_deg = parameter(params, "half_angle_deg", 5.0);
        });
  }
}

CostTermRegistry builtin_term_registry() {
  CostTermRegistry registry = letter_term_registry();
  register_unbiased_terms(registry);
  register_variant_terms(registry);
  return registry;
}

Eigen::Vector3d torch_axis(const Eigen::Vector3d& n_d, const Eigen::Vector3d& e,
                           const Eigen::Vector3d& w, double work_angle, double travel_angle) {
  return rotation_matrix(e, work_angle) * (rotation_matrix(w, travel_angle) * n_d);
}

TorchAnglesMeasured measure_torch_angles(const Eigen::Vector3d& n, const Eigen::Vector3d& e,
                                         const Eigen::Vector3d& n_d) {
  const Eigen::Vector3d np = (n_d - n_d.dot(e) * e).normalized();
  const Eigen::Vector3d wp = e.cross(np);
  TorchAnglesMeasured m;
  m.travel = std::asin(std::clamp(-n.dot(e), -1.0, 1.0));
  m.work = std::atan2(n.dot(wp), n.dot(np));
  return m;
}

}  // namespace ppfc::problems
