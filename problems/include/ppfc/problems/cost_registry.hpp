#pragma once
// Cost terms by name, so that a scenario file can list terms and weights:
//   "costs": [{"term": "lateral_error", "weight": 2e7},
//             {"term": "work_angle", "weight": 1e3, "params": {"angle_deg": 45}}]
// A registry is a value: letter_term_registry() holds the six terms of the letter,
// builtin_term_registry() (ppfc/problems/variants.hpp) adds the process variants' terms;
// a user's program adds its own with add() and passes the registry to whatever builds
// cost terms from a scenario. Factories check their parameters and throw
// std::invalid_argument naming an unknown or bad one. A term may also declare the
// process metrics it implies (ProcessTargets), so that a run measures what it asks for.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ppfc/problems/stage.hpp"

namespace ppfc::problems {

using TermParameters = std::map<std::string, double>;
using ResidualFactory =
    std::function<std::shared_ptr<const StageResidual>(const TermParameters& params)>;

/// The process metrics a run collects beyond the letter's figures (docs/variants.md):
/// "welding" (torch angles, weave fit), "polishing" (force, contact, tilt vs a cone).
/// All angles in degrees, lengths in mm.
struct ProcessTargets {
  bool torch = false;
  double work_angle_deg = 0.0, travel_angle_deg = 0.0;
  bool weave = false;
  double weave_amplitude_mm = 0.0, weave_wavelength_mm = 10.0;
  bool force = false;
  double desired_force = 0.0;
  bool cone = false;
  double cone_half_angle_deg = 0.0;
  [[nodiscard]] bool any() const { return torch || weave || force || cone; }
};
/// Sets the targets a term with these (already checked) parameters implies.
using ProcessTargetsHook = std::function<void(const TermParameters& params, ProcessTargets&)>;

class CostTermRegistry {
 public:
  // Throws std::invalid_argument if the name is taken. `targets` (optional): the
  // process metrics the term implies.
  void add(const std::string& name, ResidualFactory factory, std::string description = {},
           ProcessTargetsHook targets = {});
  bool contains(const std::string& name) const { return entries_.count(name) != 0; }
  // Throws std::invalid_argument listing the known names for an unknown one.
  std::shared_ptr<const StageResidual> create(const std::string& name,
                                              const TermParameters& params = {}) const;
  std::vector<std::string> names() const;
  const std::string& description(const std::string& name) const;
  // Applies the process-targets hook of `name` (if it has one) to `targets`.
  void add_process_targets(const std::string& name, const TermParameters& params,
                           ProcessTargets& targets) const;

  // Helper for factories: throws if `params` holds a key not in `allowed`.
  static void check_parameters(const std::string& term, const TermParameters& params,
                               const std::vector<std::string>& allowed);

 private:
  struct Entry {
    ResidualFactory factory;
    std::string description;
    ProcessTargetsHook targets;
  };
  std::map<std::string, Entry> entries_;
};

/// A registry with the six terms of the letter (lateral_error, axis_alignment,
/// tangential_speed, input, input_rate, joint_velocity).
[[nodiscard]] CostTermRegistry letter_term_registry();

/// Registers ppfc's unbiased forms (docs/ocp.md): axis_cross and
/// joint_velocity_deviation. Idempotent: names already present are left alone.
void register_unbiased_terms(CostTermRegistry& registry);

}  // namespace ppfc::problems
