#pragma once
// --plugin FILE: shared libraries that add cost terms (ppfc/problems/plugin.hpp) and
// external controllers (ppfc/control/plugin.hpp) to the program's registries.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "ppfc/control/external_registry.hpp"
#include "ppfc/problems/cost_registry.hpp"

namespace ppfc::app {

void add_plugin_option(CLI::App& sub, std::vector<std::string>& plugins);

// Loads each library (never unloaded: the registries keep its factories) and calls its
// ppfc_register_terms on `terms` and its ppfc_register_external_controllers on
// `externals`, whichever it defines (at least one). Throws naming the file and the
// problem (cannot be loaded, not a ppfc plugin, built for another plugin interface, or
// its registration failed, e.g. a name already taken). `externals` null: a command
// that runs no external controller (ocp eval/check) registers the plugin's into a
// registry of its own, so that the same library loads everywhere.
void load_plugins(const std::vector<std::string>& plugins, problems::CostTermRegistry& terms,
                  control::ExternalControllerRegistry* externals = nullptr);

}  // namespace ppfc::app
