#pragma once
// Subcommands of the ppfc program. Each cmd_*.cpp defines one static
// CommandRegistration; main.cpp builds the CLI11 tree from the registry and runs the
// chosen command. A command returns its exit status; it reports errors by throwing
// ppfc::app::UsageError (exit 2) or any std::exception (exit 1), whose message main
// prints as "ppfc <command>: error: ...".
#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ppfc::app {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Command {
  std::string name;
  std::string description;
  // Adds the command's options to `sub` and returns the function that runs it.
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

inline std::vector<Command>& command_registry() {
  static std::vector<Command> commands;
  return commands;
}

struct CommandRegistration {
  explicit CommandRegistration(Command command) {
    command_registry().push_back(std::move(command));
  }
};

}  // namespace ppfc::app
