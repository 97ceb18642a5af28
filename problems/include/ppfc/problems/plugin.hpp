#pragma once
// Cost terms from a shared library: `ppfc simulate --plugin libmyterms.so` (and `ppfc ocp
// eval/check --plugin`) loads the library and calls its registration function on the
// program's registry before reading the scenario (docs/tutorial-new-cost-term.md,
// section 6). A plugin defines it with
//
//   PPFC_REGISTER_TERMS(registry) {
//     registry.add("my_term", factory, "what it penalises");
//   }
//
// and is built with ppfc_add_plugin(name sources...) from the installed package: headers
// only, its references to ppfc resolved against the program that loads it (which
// exports its symbols), so both share one copy of the library code.
#include "ppfc/problems/cost_registry.hpp"

namespace ppfc::problems {

// Bumped whenever CostTermRegistry, StageResidual or ToolSpaceResidual change layout or
// meaning: the program refuses a plugin built against another interface.
inline constexpr int kPluginInterfaceVersion = 1;

}  // namespace ppfc::problems

#define PPFC_REGISTER_TERMS(registry)                 \
  extern "C" int ppfc_plugin_interface_version() {    \
    return ::ppfc::problems::kPluginInterfaceVersion; \
  }                                                   \
  extern "C" void ppfc_register_terms(::ppfc::problems::CostTermRegistry& registry)
