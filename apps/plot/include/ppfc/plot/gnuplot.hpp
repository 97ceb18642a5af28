#pragma once
// Drawing is the programs' business, not the library's: sim/ writes data (log, summary),
// and the plots of `ppfc simulate` and `ppfc report` are drawn here by gnuplot. One
// launcher for both, so that quoting and error handling are the same everywhere.
#include <filesystem>
#include <string>

namespace ppfc::plot {

// True when a gnuplot executable is on the PATH.
bool gnuplot_available();

// Writes `script` to dir/script_name and runs gnuplot on it with dir as the working
// directory (so the script's file names are relative to dir and the folder can be moved).
// Returns false with `message` set (naming the log file or the missing program) when
// gnuplot is missing or fails; the log is removed on success.
bool run_gnuplot(const std::filesystem::path& dir, const std::string& script_name,
                 const std::string& script, std::string& message);

}  // namespace ppfc::plot
