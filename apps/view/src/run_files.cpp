#include "run_files.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ppfc/view/view.hpp"

namespace ppfc::view {

namespace {

std::ifstream open(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw ViewError(file.string() + ": cannot be read (" +
                    (std::filesystem::exists(file) ? "not readable" : "missing") +
                    "; `ppfc simulate --out DIR` writes it)");
  }
  return in;
}

std::vector<std::string> split(const std::string& line, std::size_t max_fields) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (fields.size() < max_fields) {
    const std::size_t end = line.find(',', begin);
    fields.push_back(line.substr(begin, end - begin));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return fields;
}

}  // namespace

RunLog read_log(const std::filesystem::path& file, const std::vector<std::string>& names) {
  std::ifstream in = open(file);
  std::string line;
  if (!std::getline(in, line)) throw ViewError(file.string() + ": empty (no header line)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = split(line, std::string::npos);
  std::vector<std::size_t> index;
  for (const std::string& name : names) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw ViewError(file.string() + ": no column '" + name + "'");
    index.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  // The numeric columns come before the text ones (status, event, ...): only the fields
  // up to the last one asked for are split.
  std::size_t fields_needed = 0;
  for (const std::size_t i : index) fields_needed = std::max(fields_needed, i + 1);
  RunLog log;
  std::vector<std::vector<double>*> targets;
  for (const std::string& name : names) targets.push_back(&log.columns[name]);
  for (std::size_t line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty()) continue;
    const std::vector<std::string> fields = split(line, fields_needed);
    if (fields.size() < fields_needed) {
      throw ViewError(file.string() + ": line " + std::to_string(line_number) + " has " +
                      std::to_string(fields.size()) + " fields, expected at least " +
                      std::to_string(fields_needed));
    }
    for (std::size_t c = 0; c < index.size(); ++c) {
      const std::string& text = fields[index[c]];
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size()) {
        throw ViewError(file.string() + ": line " + std::to_string(line_number) + ", column '" +
                        names[c] + "': '" + text + "' is not a number");
      }
      targets[c]->push_back(value);
    }
    ++log.rows;
  }
  if (log.rows == 0) throw ViewError(file.string() + ": no periods (only the header line)");
  return log;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in = open(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json read_json(const std::filesystem::path& file) {
  // The summary writes a statistic of no samples as nan, which JSON lacks.
  std::string json = read_text(file);
  try {
    for (const std::string bad : {"-nan", "nan", "-inf", "inf"}) {
      for (const char* after : {",", "\n"}) {
        const std::string from = ": " + bad + after;
        for (std::size_t at; (at = json.find(from)) != std::string::npos;) {
          json.replace(at, from.size(), std::string(": null") + after);
        }
      }
    }
    return nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    throw ViewError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace ppfc::view
