#pragma once
// Runs the ppfc program (PPFC_CLI, set by the test target) with arguments and returns its
// exit status and combined stdout + stderr: shared by the CLI tests of tests/sim/.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace ppfc_test {

struct CliRun {
  int status = -1;
  std::string output;
};

inline CliRun run_cli(const std::string& args) {
  CliRun r;
  const std::string cmd = std::string(PPFC_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) r.output += buf.data();
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace ppfc_test
