#pragma once
// Private to sim/: the strict JSON reader of scenario and problem files (every key
// checked, errors "<source>: <json.path>: <problem>") shared by the reader, the load-time
// validation and the writer's helpers.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ppfc/sim/scenario.hpp"

namespace ppfc::sim::detail {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

inline const char* type_name(const json& j) {
  return j.type_name();
}

class Reader {
 public:
  Reader(std::string source, const json& j, std::string path)
      : source_(std::move(source)), j_(&j), path_(std::move(path)) {
    if (!j.is_object()) fail("expected an object, got " + std::string(type_name(j)));
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(path_, what); }
  [[noreturn]] void fail_at(const std::string& path, const std::string& what) const {
    throw ScenarioError(source_ + ": " + (path.empty() ? std::string("(top level)") : path) + ": " +
                        what);
  }
  std::string child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const std::string& source() const { return source_; }

  const json* get(const std::string& key) {
    used_.insert(key);
    auto it = j_->find(key);
    return it == j_->end() ? nullptr : &*it;
  }
  bool has(const std::string& key) const { return j_->contains(key); }

  Reader object(const std::string& key) {
    static const json empty = json::object();
    const json* v = get(key);
    return Reader(source_, v ? *v : empty, child(key));
  }

  double number_value(const json& v, const std::string& p) const {
    if (!v.is_number()) fail_at(p, "expected a number, got " + std::string(type_name(v)));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail_at(p, "must be finite");
    return x;
  }
  void number(const std::string& key, double& out) {
    if (const json* v = get(key)) out = number_value(*v, child(key));
  }
  // Checked number: `ok(x)` false -> fail with `rule`.
  template <class Ok>
  void number(const std::string& key, double& out, Ok ok, const char* rule) {
    number(key, out);
    if (!ok(out)) fail_at(child(key), std::string(rule) + ", got " + repr(out));
  }
  void integer(const std::string& key, int& out) {
    if (const json* v = get(key)) {
      if (!v->is_number_integer()) {
        fail_at(child(key), "expected an integer, got " + std::string(type_name(*v)));
      }
      const auto x = v->get<long long>();
      if ((v->is_number_unsigned() &&
           v->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) ||
          x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
        fail_at(child(key), "integer out of range, got " + v->dump());
      }
      out = static_cast<int>(x);
    }
  }
  template <class Ok>
  void integer(const std::string& key, int& out, Ok ok, const char* rule) {
    integer(key, out);
    if (!ok(out)) fail_at(child(key), std::string(rule) + ", got " + std::to_string(out));
  }
  void unsigned64(const std::string& key, std::uint64_t& out) {
    if (const json* v = get(key)) {
      if (!v->is_number_integer() ||
          (v->is_number_integer() && !v->is_number_unsigned() && v->get<long long>() < 0)) {
        fail_at(child(key), "expected a non-negative integer, got " + v->dump());
      }
      out = v->get<std::uint64_t>();
    }
  }
  void boolean(const std::string& key, bool& out) {
    if (const json* v = get(key)) {
      if (!v->is_boolean()) {
        fail_at(child(key), "expected true or false, got " + std::string(type_name(*v)));
      }
      out = v->get<bool>();
    }
  }
  void string(const std::string& key, std::string& out) {
    if (const json* v = get(key)) {
      if (!v->is_string()) {
        fail_at(child(key), "expected a string, got " + std::string(type_name(*v)));
      }
      out = v->get<std::string>();
    }
  }
  void choice(const std::string& key, std::string& out, std::initializer_list<const char*> known) {
    string(key, out);
    std::string list;
    for (const char* k : known) {
      if (out == k) return;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    fail_at(child(key), "unknown value \"" + out + "\" (known: " + list + ")");
  }
  // An enum-like field by its JSON name (enum_name / enum_from_name).
  template <class E>
  void choice(const std::string& key, E& out) {
    std::string name = enum_name(out);
    string(key, name);
    if (const auto value = enum_from_name<E>(name)) {
      out = *value;
      return;
    }
    fail_at(child(key), "unknown value \"" + name + "\" (known: " + enum_names<E>() + ")");
  }
  std::vector<double> numbers_value(const json& v, const std::string& p) const {
    if (!v.is_array()) fail_at(p, "expected an array of numbers, got " + std::string(type_name(v)));
    std::vector<double> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.push_back(number_value(v[i], p + "[" + std::to_string(i) + "]"));
    }
    return out;
  }
  void numbers(const std::string& key, std::vector<double>& out) {
    if (const json* v = get(key)) out = numbers_value(*v, child(key));
  }
  void vector(const std::string& key, Eigen::VectorXd& out) {
    if (const json* v = get(key)) {
      const auto x = numbers_value(*v, child(key));
      out = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
    }
  }
  void vec3(const std::string& key, Eigen::Vector3d& out, bool nonzero = false) {
    if (const json* v = get(key)) {
      const auto x = numbers_value(*v, child(key));
      if (x.size() != 3) {
        fail_at(child(key), "expected 3 numbers, got " + std::to_string(x.size()));
      }
      out = Eigen::Vector3d(x[0], x[1], x[2]);
    }
    if (nonzero && out.norm() < 1e-12) fail_at(child(key), "must be a non-zero vector");
  }

  // Unknown keys.
  void finish() const {
    for (auto it = j_->begin(); it != j_->end(); ++it) {
      if (!used_.count(it.key())) {
        std::string known;
        for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
        fail_at(child(it.key()), "unknown key (known here: " + known + ")");
      }
    }
  }

  static std::string repr(double x) {
    std::ostringstream os;
    os.precision(17);
    os << x;
    return os.str();
  }

 private:
  std::string source_;
  const json* j_;
  std::string path_;
  std::set<std::string> used_;
};

// The most points a generated path (raster or fillet) may have.
inline constexpr double kMaxPathPoints = 1e6;
// The largest tool offset (robot.tool.x, y, z) [m]: far beyond any real tool.
inline constexpr double kMaxToolOffset = 10.0;
inline constexpr auto kToolOffset = [](double x) { return std::abs(x) <= kMaxToolOffset; };
inline constexpr auto kPositive = [](double x) { return x > 0.0; };
inline constexpr auto kNonNegative = [](double x) { return x >= 0.0; };
inline constexpr auto kProbability = [](double x) { return x >= 0.0 && x <= 1.0; };

/// The message of a JSON syntax error (with the line of a number too large for a double).
std::string json_error(const json::exception& e, std::string_view text);
/// `text` parsed, duplicate keys refused ("<source>: <json.path>: duplicate key ...").
json parse_json_text(std::string_view text, const std::string& source);
/// `name` against `base` (relative names), normalised; empty stays empty.
std::string resolve_file(const std::string& name, const std::filesystem::path& base);
/// surface.scan (scenario_scan.cpp): `required` when surface.shape is "scan".
void read_scan(Reader r, ScanParams& c, bool required, const std::filesystem::path& base);
[[nodiscard]] ojson scan_json(const ScanParams& c);
/// {"translation": [...], "rotation": [[...], [...], [...]]} (scenario_writer.cpp).
ojson transform_json(const Eigen::Isometry3d& transform);

}  // namespace ppfc::sim::detail
