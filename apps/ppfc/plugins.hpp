#pragma once
// --plugin FILE: shared libraries that add cost terms to the program's registry
// (ppfc/problems/plugin.hpp).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "ppfc/problems/cost_registry.hpp"

namespace ppfc::app {

void add_plugin_option(CLI::App& sub, std::vector<std::string>& plugins);

// Loads each library (never unloaded: the registry keeps its factories) and calls its
// ppfc_register_terms on `registry`. Throws naming the file and the problem (cannot be
// loaded, not a ppfc plugin, built for another plugin interface, or its registration
// failed, e.g. a name already taken).
void load_plugins(const std::vector<std::string>& plugins, problems::CostTermRegistry& registry);

}  // namespace ppfc::app
