#include "ppfc/problems/cost_registry.hpp"

#include <cmath>
#include <stdexcept>

#include "ppfc/problems/residuals.hpp"

namespace ppfc::problems {

namespace {

// Registers a term without parameters: `make` creates its residual.
template <class Make>
void add_parameterless(CostTermRegistry& r, const std::string& name, Make make, const char* what) {
  r.add(
      name,
      [name, make](const TermParameters& params) -> std::shared_ptr<const StageResidual> {
        CostTermRegistry::check_parameters(name, params, {});
        return make();
      },
      what);
}

}  // namespace

CostTermRegistry letter_term_registry() {
  CostTermRegistry r;
  auto simple = [&r](const std::string& name, auto make, const char* what) {
    add_parameterless(r, name, make, what);
  };
  simple(
      "lateral_error", [] { return std::make_shared<LateralErrorResidual>(); },
      "w_k . (p - p_d,k): distance to the path in the local plane (eq. 12)");
  simple(
      "axis_alignment", [] { return std::make_shared<AxisAlignmentResidual>(); },
      "1 - n . n_d(p): tool axis against the interpolated desired axis (eq. 12)");
  simple(
      "tangential_speed", [] { return std::make_shared<TangentialSpeedResidual>(); },
      "e_k . J_p q' - v_d: progress speed (eq. 13)");
  simple(
      "input", [] { return std::make_shared<InputResidual>(); },
      "u_i: joint accelerations (eq. 4)");
  simple(
      "input_rate", [] { return std::make_shared<InputRateResidual>(); },
      "u_i - u_{i-1}: change of joint accelerations (eq. 4)");
  simple(
      "joint_velocity", [] { return std::make_shared<JointVelocityResidual>(); },
      "q'_i: joint velocities (eq. 4)");
  return r;
}

void register_unbiased_terms(CostTermRegistry& r) {
  auto simple = [&r](const std::string& name, auto make, const char* what) {
    if (!r.contains(name)) add_parameterless(r, name, make, what);
  };
  simple(
      "axis_cross", [] { return std::make_shared<AxisCrossResidual>(); },
      "n x n_d(p): tool axis against the desired axis, quadratic in the angle");
  simple(
      "joint_velocity_deviation", [] { return std::make_shared<JointVelocityDeviationResidual>(); },
      "q'_i - q'_d: joint velocities against the ones that realise v_d along the path");
}

void CostTermRegistry::add(const std::string& name, ResidualFactory factory,
                           std::string description, ProcessTargetsHook targets) {
  if (name.empty() || !factory) throw std::invalid_argument("cost term registry: empty entry");
  if (contains(name)) {
    throw std::invalid_argument("cost term '" + name + "' is already registered");
  }
  entries_[name] = Entry{std::move(factory), std::move(description), std::move(targets)};
}

std::shared_ptr<const StageResidual> CostTermRegistry::create(const std::string& name,
                                                              const TermParameters& params) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [n, e] : entries_) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown cost term '" + name + "' (known: " + known + ")");
  }
  auto residual = it->second.factory(params);
  if (!residual) throw std::invalid_argument("cost term '" + name + "': factory returned null");
  return residual;
}

std::vector<std::string> CostTermRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [n, e] : entries_) out.push_back(n);
  return out;
}

const std::string& CostTermRegistry::description(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) throw std::invalid_argument("unknown cost term '" + name + "'");
  return it->second.description;
}

void CostTermRegistry::add_process_targets(const std::string& name, const TermParameters& params,
                                           ProcessTargets& targets) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) throw std::invalid_argument("unknown cost term '" + name + "'");
  if (it->second.targets) it->second.targets(params, targets);
}

void CostTermRegistry::check_parameters(const std::string& term, const TermParameters& params,
                                        const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : params) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == key;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw std::invalid_argument("cost term '" + term + "': unknown parameter '" + key +
                                  "' (accepted: " + (list.empty() ? "none" : list) + ")");
    }
    if (!std::isfinite(value)) {
      throw std::invalid_argument("cost term '" + term + "': parameter '" + key +
                                  "' is not finite");
    }
  }
}

}  // namespace ppfc::problems
