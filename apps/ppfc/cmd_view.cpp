// `ppfc view DIR`: writes DIR/view.html, the 3D page of a run folder that
// `ppfc simulate --out DIR` wrote (which also writes the page itself), docs/view.md.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "plugins.hpp"
#include "ppfc/view/view.hpp"

namespace {

struct ViewCommandOptions {
  std::string dir;
  std::vector<std::string> plugins;
  std::size_t max_frames = ppfc::view::ViewOptions{}.max_frames;
};

int run_view(const ViewCommandOptions& o) {
  // A run whose scenario names a plugin's cost terms needs the plugin to be read back.
  ppfc::problems::CostTermRegistry registry = ppfc::problems::builtin_term_registry();
  ppfc::app::load_plugins(o.plugins, registry);
  ppfc::view::ViewOptions options;
  options.max_frames = o.max_frames;
  const auto file = ppfc::view::write_view(o.dir, registry, options);
  std::cout << "wrote " << file.string() << "\n";
  return 0;
}

const ppfc::app::CommandRegistration kViewCommand{ppfc::app::Command{
    "view", "Write DIR/view.html, the 3D page of a run folder (ppfc simulate --out DIR)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ViewCommandOptions>();
      sub.add_option("dir", o->dir, "Run folder (scenario.json, log.csv, summary.json)")
          ->required();
      sub.add_option("--max-frames", o->max_frames,
                     "Periods on the page; a longer run shows every k-th (default 2500)")
          ->check(CLI::Range(std::size_t{2}, std::size_t{1000000}));
      ppfc::app::add_plugin_option(sub, o->plugins);
      return [o] { return run_view(*o); };
    }}};

}  // namespace
