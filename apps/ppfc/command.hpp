#pragma once
// Subcommands of the ppfc program. Each cmd_*.cpp defines one static
// CommandRegistration; main.cpp builds the CLI11 tree from the registry and runs the
// chosen command. A command returns its exit status; it reports errors by throwing
// ppfc::app::UsageError (exit 2) or any std::exception (exit 1), whose message main
// prints as "ppfc <command>: error: ...".
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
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

// A CLI11 check for a number that must be finite and > 0 (CLI::PositiveNumber lets nan
// through and prints DBL_MAX in its message).
inline CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size())
          return "'" + text + "' is not a number";
        if (!std::isfinite(x) || !(x > 0.0)) return "must be a finite number > 0, got " + text;
        return {};
      },
      "NUMBER > 0");
}

// Creates the --out folder (and its parents); throws naming it when that is impossible.
inline std::filesystem::path make_output_folder(const std::string& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) {
    throw std::runtime_error("--out " + out + ": cannot create the folder");
  }
  return out;
}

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
