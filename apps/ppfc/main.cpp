// ppfc: command-line front end. See `ppfc --help` and docs/cli.md.
#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"

int main(int argc, char** argv) {
  using ppfc::app::command_registry;
  CLI::App app{"ppfc - predictive path following control on surfaces"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  app.set_version_flag("--version", std::string("ppfc ") + PPFC_VERSION);

  auto& commands = command_registry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::function<int()> chosen;
  std::string chosen_name;
  for (auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    auto run = std::make_shared<std::function<int()>>(command.setup(*sub));
    sub->callback([run, &chosen, &chosen_name, name = command.name] {
      chosen = *run;
      chosen_name = name;
    });
  }

  // Every command-line error exits with 2, as a UsageError does (CLI11's own codes,
  // 105 for a failed check and so on, are its internals); --help and --version with 0.
  const auto usage_exit = [&app](const CLI::ParseError& e) { return app.exit(e) == 0 ? 0 : 2; };
  try {
    app.parse(argc, argv);
  } catch (const CLI::RequiredError& e) {
    // CLI11 checks requirements before unexpected arguments: `ppfc frobnicate` or
    // `ppfc fk --bogus` would report the missing subcommand / option rather than the
    // argument that is wrong. Report the unexpected arguments first.
    if (const auto extras = app.remaining(true); !extras.empty()) {
      return usage_exit(CLI::ExtrasError(extras));
    }
    return usage_exit(e);
  } catch (const CLI::ParseError& e) {
    return usage_exit(e);
  }
  // "ocp eval" rather than "ocp" in messages: the chain of parsed subcommands.
  std::string full_name;
  for (const CLI::App* a = &app; !a->get_subcommands().empty();) {
    a = a->get_subcommands().front();
    full_name += (full_name.empty() ? "" : " ") + a->get_name();
  }
  if (full_name.empty()) full_name = chosen_name;
  try {
    return chosen();
  } catch (const ppfc::app::UsageError& e) {
    std::cerr << "ppfc " << full_name << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ppfc " << full_name << ": error: " << e.what() << "\n";
    return 1;
  }
}
