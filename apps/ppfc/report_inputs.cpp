// The inputs of `ppfc report`: Google Benchmark JSON files (bench_solve, bench_ocp,
// ppfc_kinematics_bench: --benchmark_format=json) and the summary.json files of
// `ppfc simulate --out DIR` runs. bench/README.md documents the names and counters.
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "report.hpp"

namespace ppfc::app::report {
namespace {

double to_ns(double value, const std::string& unit) {
  if (unit == "us") return value * 1e3;
  if (unit == "ms") return value * 1e6;
  if (unit == "s") return value * 1e9;
  return value;
}

std::string base_name(const std::string& run_name) {
  std::string out;
  for (const auto& part : split(run_name, '/')) {
    if (part.rfind("iterations:", 0) == 0 || part.rfind("min_time:", 0) == 0 ||
        part.rfind("repeats:", 0) == 0 || part == "manual_time" || part == "real_time") {
      continue;
    }
    out += (out.empty() ? "" : "/") + part;
  }
  return out;
}

// Google Benchmark writes non-finite counters as bare NaN / inf: make them null.
std::string null_non_finite(std::string text) {
  for (const std::string bad : {"-nan", "-NaN", "NaN", "nan", "-inf", "inf"}) {
    const std::string from = ": " + bad + ",", from_end = ": " + bad + "\n";
    for (std::size_t pos; (pos = text.find(from)) != std::string::npos;) {
      text.replace(pos, from.size(), ": null,");
    }
    for (std::size_t pos; (pos = text.find(from_end)) != std::string::npos;) {
      text.replace(pos, from_end.size(), ": null\n");
    }
  }
  return text;
}

// The fields of a benchmark run that are not user counters.
const std::set<std::string>& fixed_fields() {
  static const std::set<std::string> fixed{"name",
                                           "family_index",
                                           "per_family_instance_index",
                                           "run_name",
                                           "run_type",
                                           "repetitions",
                                           "repetition_index",
                                           "threads",
                                           "iterations",
                                           "real_time",
                                           "cpu_time",
                                           "time_unit",
                                           "label",
                                           "aggregate_name",
                                           "aggregate_unit",
                                           "error_occurred",
                                           "error_message"};
  return fixed;
}

// The repetitions `reps` of benchmark `name` pooled into one Bench (medians).
Bench pool_repetitions(const std::string& name, const std::string& exe,
                       const std::vector<json>& reps) {
  const std::set<std::string>& fixed = fixed_fields();
  Bench r;
  r.name = name;
  r.executable = exe;
  r.repetitions = static_cast<int>(reps.size());
  std::vector<double> real, cpu;
  std::map<std::string, std::vector<double>> counters;
  for (const auto& b : reps) {
    const std::string unit = b.value("time_unit", std::string("ns"));
    real.push_back(to_ns(b.value("real_time", kNaN), unit));
    cpu.push_back(to_ns(b.value("cpu_time", kNaN), unit));
    if (b.contains("label")) r.label = b["label"].get<std::string>();
    for (const auto& [key, value] : b.items()) {
      if (!fixed.count(key) && value.is_number()) counters[key].push_back(value.get<double>());
    }
  }
  r.real_ns = median(real);
  r.cpu_ns = median(cpu);
  for (auto& [key, values] : counters) r.counters[key] = median(values);
  return r;
}

// Well-formed JSON of the wrong shape is refused here, naming the file and the key,
// before the output folder exists (the field types are checked where they are read).
[[noreturn]] void wrong_shape(const std::string& file, const std::string& key, const char* expected,
                              const json& got) {
  throw std::runtime_error(file + ": " + key + ": expected " + expected + ", got " +
                           got.type_name());
}

void check_bench_shape(const std::string& file, const json& j) {
  if (!j.is_object()) wrong_shape(file, "(top level)", "an object", j);
  if (j.contains("context") && !j["context"].is_object()) {
    wrong_shape(file, "context", "an object", j["context"]);
  }
  if (!j.contains("benchmarks")) {
    throw std::runtime_error(file + ": benchmarks: missing (not a Google Benchmark JSON file)");
  }
  const json& benchmarks = j["benchmarks"];
  if (!benchmarks.is_array()) wrong_shape(file, "benchmarks", "an array", benchmarks);
  for (std::size_t i = 0; i < benchmarks.size(); ++i) {
    if (!benchmarks[i].is_object()) {
      wrong_shape(file, "benchmarks[" + std::to_string(i) + "]", "an object", benchmarks[i]);
    }
  }
}

// The fields the closed-loop table reads; null (a non-finite figure, as nlohmann writes
// it) becomes NaN so that it prints as n/a.
void check_summary_shape(const std::string& file, json& j) {
  if (!j.is_object()) wrong_shape(file, "(top level)", "an object", j);
  for (const char* key : {"controller", "solver"}) {
    if (j.contains(key) && !j[key].is_string()) wrong_shape(file, key, "a string", j[key]);
  }
  if (j.contains("completed") && !j["completed"].is_boolean()) {
    wrong_shape(file, "completed", "true or false", j["completed"]);
  }
  for (const char* key : {"solver_failures", "solves_over_period"}) {
    if (j.contains(key) && !j[key].is_number_integer())
      wrong_shape(file, key, "an integer", j[key]);
  }
  auto number = [&](json& v, const std::string& key) {
    if (v.is_null()) v = kNaN;
    if (!v.is_number()) wrong_shape(file, key, "a number", v);
  };
  for (const char* key : {"duration_s", "control_period_ms"}) {
    if (j.contains(key)) number(j[key], key);
  }
  for (const char* key : {"lateral_error_mm", "axis_misalignment_deg", "layer_height_error_mm",
                          "solve_time_ms", "iterations"}) {
    if (!j.contains(key)) continue;
    json& stat = j[key];
    if (!stat.is_object()) wrong_shape(file, key, "an object", stat);
    for (const char* field : {"rms", "max", "mean", "p99", "count"}) {
      if (stat.contains(field)) number(stat[field], std::string(key) + "." + field);
    }
  }
}

void load_benchmarks(const std::string& file, std::vector<Bench>& out,
                     std::vector<BenchFile>& files) {
  const json j = json::parse(null_non_finite(read_text(file)));
  check_bench_shape(file, j);
  files.push_back({file, j.value("context", json::object())});
  std::map<std::string, std::vector<json>> runs;
  std::vector<std::string> order;
  for (const auto& b : j.value("benchmarks", json::array())) {
    if (b.value("run_type", std::string("iteration")) != "iteration") continue;
    if (b.value("error_occurred", false)) continue;
    const std::string name = base_name(b.value("run_name", b.value("name", std::string())));
    if (!runs.count(name)) order.push_back(name);
    runs[name].push_back(b);
  }
  const std::string exe = fs::path(file).stem().string();
  for (const auto& name : order) out.push_back(pool_repetitions(name, exe, runs[name]));
}

}  // namespace

ReportInputs read_inputs(const ReportOptions& o) {
  ReportInputs in;
  for (const auto& f : o.bench) {
    try {
      load_benchmarks(f, in.benches, in.files);
    } catch (const json::exception& e) {
      throw std::runtime_error(f + ": invalid benchmark JSON: " + e.what());
    }
  }
  for (const auto& dir : o.sims) {
    const fs::path file = fs::path(dir) / "summary.json";
    json summary;
    try {
      summary = json::parse(read_text(file));
    } catch (const json::exception& e) {
      throw std::runtime_error(file.string() + ": invalid summary JSON: " + e.what());
    }
    check_summary_shape(file.string(), summary);
    in.sims.push_back({dir, std::move(summary)});
  }
  return in;
}

}  // namespace ppfc::app::report
