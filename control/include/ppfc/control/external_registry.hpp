#pragma once
// External controllers by name, so that a scenario can select one that is not built in:
//   "external_controller": {"kind": "deadband_height",
//                           "params": {"gain": 4, "desired_height": 0.0008}}
// The built-in kinds (layer_height, contact_force, none) are the simulator's own
// (ppfc/sim/scenario.hpp); a registry holds the others: a user's program adds them with
// add(), a plugin with PPFC_REGISTER_EXTERNAL_CONTROLLERS (ppfc/control/plugin.hpp).
// Like problems::CostTermRegistry, a registry is a value (there is no process-wide one).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ppfc/control/external.hpp"

namespace ppfc::control {

// The scenario's external_controller.params: numbers by name.
using ExternalParameters = std::map<std::string, double>;
// Makes a controller from its parameters; throws std::invalid_argument naming an
// unknown or bad parameter (check_parameters helps).
using ExternalControllerFactory =
    std::function<std::unique_ptr<ExternalController>(const ExternalParameters& params)>;

class ExternalControllerRegistry {
 public:
  // Throws std::invalid_argument if the name is taken, is a built-in kind or is empty.
  void add(const std::string& kind, ExternalControllerFactory factory,
           std::string description = {});
  bool contains(const std::string& kind) const { return entries_.count(kind) != 0; }
  bool empty() const { return entries_.empty(); }
  // Throws std::invalid_argument listing the registered names for an unknown one, and
  // passes on the factory's for bad parameters.
  std::unique_ptr<ExternalController> create(const std::string& kind,
                                             const ExternalParameters& params = {}) const;
  std::vector<std::string> names() const;
  const std::string& description(const std::string& kind) const;
  // Helper for factories: throws if `params` holds a key not in `allowed`.
  static void check_parameters(const std::string& kind, const ExternalParameters& params,
                               const std::vector<std::string>& allowed);

 private:
  struct Entry {
    ExternalControllerFactory factory;
    std::string description;
  };
  std::map<std::string, Entry> entries_;
};

// The kinds the simulator builds itself, which a registry refuses.
inline const std::vector<std::string>& builtin_external_kinds() {
  static const std::vector<std::string> kinds{"layer_height", "contact_force", "none"};
  return kinds;
}

}  // namespace ppfc::control
