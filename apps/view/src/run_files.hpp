#pragma once
// Reading a run folder's files for the view (internal to ppfc_view).
#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ppfc::view {

/// The numeric columns of log.csv that were asked for, by header name (NaN where the
/// log wrote nan).
struct RunLog {
  std::size_t rows = 0;
  std::map<std::string, std::vector<double>> columns;
  [[nodiscard]] const std::vector<double>& at(const std::string& name) const {
    return columns.at(name);
  }
};

/// Reads `names` from a log.csv (sim::write_records_csv); throws ViewError naming the
/// file and the missing column or bad line.
RunLog read_log(const std::filesystem::path& file, const std::vector<std::string>& names);

/// Reads a text file; throws ViewError naming it when it is missing or unreadable.
std::string read_text(const std::filesystem::path& file);

/// Reads a JSON file; throws ViewError naming it when it is missing or not JSON.
nlohmann::json read_json(const std::filesystem::path& file);

}  // namespace ppfc::view
