#pragma once
// External controllers from a shared library: `ppfc simulate --plugin libmine.so` loads
// the library and, when it defines this function, calls it on the program's registry
// before the scenario is read, so that external_controller.kind may name what it adds
// (docs/tutorial-new-cost-term.md, section 7). A plugin defines it with
//
//   PPFC_REGISTER_EXTERNAL_CONTROLLERS(registry) {
//     registry.add("my_controller", factory, "what it does");
//   }
//
// beside PPFC_REGISTER_TERMS (ppfc/problems/plugin.hpp) or alone, and is built with
// ppfc_add_plugin like a cost-term plugin.
#include "ppfc/control/external_registry.hpp"

namespace ppfc::control {

// Bumped whenever ExternalController, ExternalInput or ExternalControllerRegistry change
// layout or meaning: the program refuses a plugin built against another interface.
inline constexpr int kExternalPluginInterfaceVersion = 1;

}  // namespace ppfc::control

#define PPFC_REGISTER_EXTERNAL_CONTROLLERS(registry)         \
  extern "C" int ppfc_external_plugin_interface_version() {  \
    return ::ppfc::control::kExternalPluginInterfaceVersion; \
  }                                                          \
  extern "C" void ppfc_register_external_controllers(        \
      ::ppfc::control::ExternalControllerRegistry& registry)
