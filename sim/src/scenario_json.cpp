// The strict JSON layer shared by the scenario and problem readers (scenario_json.hpp):
// parsing with duplicate-key detection, error messages with a place, file paths.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "ppfc/sim/scenario.hpp"
#include "scenario_json.hpp"

namespace ppfc::sim {
namespace detail {

// The message of a JSON syntax error. nlohmann's parse errors carry the line and column;
// a number too large for a double (out_of_range.406, "number overflow parsing '1e999'")
// does not, so the token is looked up in the text to name its line.
std::string json_error(const json::exception& e, std::string_view text) {
  std::string what = e.what();
  const std::size_t open = what.find('\'');
  const std::size_t close = what.rfind('\'');
  if (e.id == 406 && open != std::string::npos && close > open + 1) {
    const std::string token = what.substr(open + 1, close - open - 1);
    const std::size_t at = text.find(token);
    if (at != std::string_view::npos) {
      const auto line =
          1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
      const std::size_t line_start = text.rfind('\n', at);
      const std::size_t column = line_start == std::string_view::npos ? at + 1 : at - line_start;
      what += " at line " + std::to_string(line) + ", column " + std::to_string(column) +
              " (not representable as a double)";
    }
  }
  return what;
}

namespace {
// Duplicate keys, seen while parsing (the DOM keeps only the last one). One frame per open
// object or array: the keys seen so far, or the index of the current element, which also
// name the place of a duplicate.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& source) : source_(&source) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        frames_.push_back(Frame{true, {}, {}, 0});
        break;
      case json::parse_event_t::array_start:
        frames_.push_back(Frame{false, {}, {}, 0});
        break;
      case json::parse_event_t::key: {
        Frame& top = frames_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) {
          throw ScenarioError(*source_ + ": " + path() + ": duplicate key (each key may " +
                              "appear once in an object)");
        }
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        next_element();
        break;
      case json::parse_event_t::value:
        next_element();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::unordered_set<std::string> keys;
    std::string key;
    std::size_t index;
  };
  void next_element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.object) {
        p += (p.empty() ? "" : ".") + f.key;
      } else {
        p += "[" + std::to_string(f.index) + "]";
      }
    }
    return p;
  }

  const std::string* source_;
  std::vector<Frame> frames_;
};
}  // namespace

json parse_json_text(std::string_view text, const std::string& source) {
  try {
    return json::parse(text.begin(), text.end(), DuplicateKeyCheck(source));
  } catch (const json::exception& e) {
    throw ScenarioError(source + ": (top level): invalid JSON: " + json_error(e, text));
  }
}

std::string resolve_file(const std::string& name, const std::filesystem::path& base) {
  if (name.empty()) return name;
  std::filesystem::path p(name);
  if (p.is_relative() && !base.empty()) p = base / p;
  return p.lexically_normal().string();
}

}  // namespace detail

}  // namespace ppfc::sim
