#pragma once
// `ppfc simulate`'s robot, path and surface flags (--urdf, --base, --tip, --tool, --path,
// --surface): a first run on one's own arm and path needs no JSON. They become a JSON
// merge patch over the scenario (sim::load_scenario_with_overrides), so every default
// and check of a scenario file applies to them too.
#include <CLI/CLI.hpp>

#include <string>

#include "ppfc/kinematics/chain.hpp"
#include "ppfc/sim/scenario.hpp"

namespace ppfc::app {

struct RobotPathFlags {
  std::string urdf, base, tip, tool, path, surface;
  bool any() const {
    return !urdf.empty() || !base.empty() || !tip.empty() || !tool.empty() || !path.empty() ||
           !surface.empty();
  }
};

void add_robot_path_flags(CLI::App& sub, RobotPathFlags& flags);
// --urdf, --base, --tip, --tool only (`ppfc campaign` draws its own paths and surfaces).
void add_robot_flags(CLI::App& sub, RobotPathFlags& flags);

// The scenario file `scenario_file` (empty: the embedded one) with the flags applied.
// Without --surface, a --path CSV run on the embedded scenario prints on the plane
// fitted to the path's points moved back by the layer height along the mean tool axis
// (said on stderr). Bad flag values throw UsageError naming the flag; a scenario refused
// for a value a flag set names that flag too.
sim::Scenario load_scenario_with_flags(const std::string& scenario_file,
                                       const RobotPathFlags& flags,
                                       const problems::CostTermRegistry& registry);

// Warns on stderr (as `command`) when a joint of `chain` (the scenario's robot, with the
// scenario's limits applied) has no acceleration limit, neither from the scenario nor
// from the URDF's extensions: the OCP then bounds and the plant counts none for it.
void warn_missing_limits(const sim::Scenario& scenario, const kinematics::Chain& chain,
                         const std::string& command);

}  // namespace ppfc::app
