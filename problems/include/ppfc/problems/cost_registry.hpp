#pragma once
// Cost terms by name, so that a scenario file can list terms and weights:
//   "costs": [{"term": "lateral_error", "weight": 2e7},
//             {"term": "work_angle", "weight": 1e3, "params": {"angle_deg": 45}}]
// The six terms of the letter are registered from the start; a variant (or a user's
// program) registers its own with add() before reading the scenario. Factories check
// their parameters and throw std::invalid_argument naming an unknown or bad one.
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

class CostTermRegistry {
 public:
  // The process-wide registry, with the letter's terms.
  static CostTermRegistry& global();

  // Throws std::invalid_argument if the name is taken.
  void add(const std::string& name, ResidualFactory factory, std::string description = {});
  bool contains(const std::string& name) const { return entries_.count(name) != 0; }
  // Throws std::invalid_argument listing the known names for an unknown one.
  std::shared_ptr<const StageResidual> create(const std::string& name,
                                              const TermParameters& params = {}) const;
  std::vector<std::string> names() const;
  const std::string& description(const std::string& name) const;

  // Helper for factories: throws if `params` holds a key not in `allowed`.
  static void check_parameters(const std::string& term, const TermParameters& params,
                               const std::vector<std::string>& allowed);

 private:
  struct Entry {
    ResidualFactory factory;
    std::string description;
  };
  std::map<std::string, Entry> entries_;
};

}  // namespace ppfc::problems
