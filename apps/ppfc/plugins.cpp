// --plugin FILE (plugins.hpp): dlopen, check the interface version, register.
#include "plugins.hpp"

#include <dlfcn.h>

#include <exception>
#include <filesystem>
#include <stdexcept>

#include "ppfc/problems/plugin.hpp"

namespace ppfc::app {

void add_plugin_option(CLI::App& sub, std::vector<std::string>& plugins) {
  sub.add_option("--plugin", plugins,
                 "Shared library adding cost terms (PPFC_REGISTER_TERMS; repeatable)")
      ->check(CLI::ExistingFile);
}

void load_plugins(const std::vector<std::string>& plugins, problems::CostTermRegistry& registry) {
  for (const std::string& file : plugins) {
    const auto fail = [&](const std::string& what) {
      throw std::runtime_error("--plugin " + file + ": " + what);
    };
    // dlopen searches the library path for a name without a slash: load what was named.
    const std::string path = std::filesystem::absolute(file).string();
    // RTLD_NOW: an unresolved symbol is an error here, not a crash mid-run.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) fail(std::string("cannot be loaded: ") + dlerror());
    using VersionFunction = int (*)();
    using RegisterFunction = void (*)(problems::CostTermRegistry&);
    const auto version =
        reinterpret_cast<VersionFunction>(dlsym(handle, "ppfc_plugin_interface_version"));
    const auto register_terms =
        reinterpret_cast<RegisterFunction>(dlsym(handle, "ppfc_register_terms"));
    if (version == nullptr || register_terms == nullptr) {
      fail(
          "not a ppfc plugin (no ppfc_register_terms: define it with PPFC_REGISTER_TERMS, "
          "ppfc/problems/plugin.hpp)");
    }
    if (const int v = version(); v != problems::kPluginInterfaceVersion) {
      fail("built for plugin interface " + std::to_string(v) + ", this program has " +
           std::to_string(problems::kPluginInterfaceVersion) + ": rebuild it against this ppfc");
    }
    try {
      register_terms(registry);
    } catch (const std::exception& e) {
      fail(std::string("its registration failed: ") + e.what());
    }
  }
}

}  // namespace ppfc::app
