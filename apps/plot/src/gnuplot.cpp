#include "ppfc/plot/gnuplot.hpp"

#include <cstdlib>
#include <fstream>
#include <system_error>

namespace ppfc::plot {

namespace {

// For a single-quoted shell word: ' becomes '\''.
std::string shell_quoted(std::string text) {
  for (std::size_t at = 0; (at = text.find('\'', at)) != std::string::npos; at += 4) {
    text.replace(at, 1, "'\\''");
  }
  return "'" + text + "'";
}

}  // namespace

bool gnuplot_available() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

bool run_gnuplot(const std::filesystem::path& dir, const std::string& script_name,
                 const std::string& script, std::string& message) {
  if (!gnuplot_available()) {
    message = "gnuplot not found: no plots written (scripts/install-deps.sh installs it)";
    return false;
  }
  const std::filesystem::path file = dir / script_name;
  {
    std::ofstream out(file, std::ios::binary);
    out << script;
    if (!out) {
      message = "cannot write " + file.string();
      return false;
    }
  }
  const std::string log = "gnuplot.log";
  const std::string cmd =
      "cd " + shell_quoted(dir.string()) + " && gnuplot " + shell_quoted(script_name) + " 2>" + log;
  if (std::system(cmd.c_str()) != 0) {
    message = "gnuplot failed; see " + (dir / log).string();
    return false;
  }
  std::error_code ec;
  std::filesystem::remove(dir / log, ec);
  return true;
}

}  // namespace ppfc::plot
