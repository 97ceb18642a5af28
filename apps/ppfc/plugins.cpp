// --plugin FILE (plugins.hpp): dlopen, check the interface version, register.
#include "plugins.hpp"

#include <dlfcn.h>

#include <exception>
#include <filesystem>
#include <stdexcept>

#include "ppfc/control/plugin.hpp"
#include "ppfc/problems/plugin.hpp"

namespace ppfc::app {

void add_plugin_option(CLI::App& sub, std::vector<std::string>& plugins) {
  sub.add_option("--plugin", plugins,
                 "Shared library adding cost terms and/or external controllers "
                 "(PPFC_REGISTER_TERMS, PPFC_REGISTER_EXTERNAL_CONTROLLERS; repeatable)")
      ->check(CLI::ExistingFile);
}

namespace {

// The registration function `name` of `handle` when the library defines it and its
// interface version function `version_name` matches `expected`; null when it defines
// neither. `fail` throws.
template <class Function, class Fail>
Function registration(void* handle, const char* name, const char* version_name, int expected,
                      const Fail& fail) {
  using VersionFunction = int (*)();
  const auto version = reinterpret_cast<VersionFunction>(dlsym(handle, version_name));
  const auto function = reinterpret_cast<Function>(dlsym(handle, name));
  if (version == nullptr || function == nullptr) return nullptr;
  if (const int v = version(); v != expected) {
    fail(std::string(name) + " built for plugin interface " + std::to_string(v) +
         ", this program has " + std::to_string(expected) + ": rebuild it against this ppfc");
  }
  return function;
}

}  // namespace

void load_plugins(const std::vector<std::string>& plugins, problems::CostTermRegistry& terms,
                  control::ExternalControllerRegistry* externals) {
  control::ExternalControllerRegistry unused;
  control::ExternalControllerRegistry& controllers = externals != nullptr ? *externals : unused;
  for (const std::string& file : plugins) {
    const auto fail = [&](const std::string& what) {
      throw std::runtime_error("--plugin " + file + ": " + what);
    };
    // dlopen searches the library path for a name without a slash: load what was named.
    const std::string path = std::filesystem::absolute(file).string();
    // RTLD_NOW: an unresolved symbol is an error here, not a crash mid-run.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) fail(std::string("cannot be loaded: ") + dlerror());
    using TermsFunction = void (*)(problems::CostTermRegistry&);
    using ExternalsFunction = void (*)(control::ExternalControllerRegistry&);
    const auto register_terms =
        registration<TermsFunction>(handle, "ppfc_register_terms", "ppfc_plugin_interface_version",
                                    problems::kPluginInterfaceVersion, fail);
    const auto register_externals = registration<ExternalsFunction>(
        handle, "ppfc_register_external_controllers", "ppfc_external_plugin_interface_version",
        control::kExternalPluginInterfaceVersion, fail);
    if (register_terms == nullptr && register_externals == nullptr) {
      fail(
          "not a ppfc plugin (neither ppfc_register_terms nor "
          "ppfc_register_external_controllers: define them with PPFC_REGISTER_TERMS, "
          "ppfc/problems/plugin.hpp, or PPFC_REGISTER_EXTERNAL_CONTROLLERS, "
          "ppfc/control/plugin.hpp)");
    }
    try {
      if (register_terms != nullptr) register_terms(terms);
      if (register_externals != nullptr) register_externals(controllers);
    } catch (const std::exception& e) {
      fail(std::string("its registration failed: ") + e.what());
    }
  }
}

}  // namespace ppfc::app
