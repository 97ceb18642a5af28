#pragma once
// bench_solve's progress on stderr (bench/README.md): Google Benchmark's console output
// as usual on stdout, and, at most every few seconds, a line with the benchmarks done and
// an estimate of the time left. The estimate comes from a rough a-priori cost per
// benchmark (PlannedBenchmark::predicted_s), rescaled per family by what the benchmarks
// of that family done so far really took (their wall time, the untimed priming solves
// included; the references are computed before the first benchmark), so that a loaded
// machine lengthens the estimate.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace ppfc::bench {

struct PlannedBenchmark {
  std::string name;      // as registered (no /iterations: suffix)
  std::string family;    // the group the estimate is rescaled over ("OcpSolve/ipopt", ...)
  double predicted_s;    // a-priori wall time; only ratios within a family matter
  int reference_hp = 0;  // > 0: needs the reference at this horizon (computed up front)
};

// The benchmarks of `plan` that --benchmark_filter selects (Google Benchmark's rule:
// a regex search, a leading '-' negates; empty, "all" or "." select everything).
inline std::vector<PlannedBenchmark> selected(std::vector<PlannedBenchmark> plan,
                                              std::string filter) {
  if (filter.empty() || filter == "all" || filter == ".") return plan;
  const bool negate = filter.front() == '-';
  if (negate) filter.erase(0, 1);
  const std::regex re(filter, std::regex::extended);
  std::vector<PlannedBenchmark> out;
  for (auto& b : plan) {
    if (std::regex_search(b.name, re) != negate) out.push_back(std::move(b));
  }
  return out;
}

class ProgressReporter : public benchmark::ConsoleReporter {
 public:
  ProgressReporter(std::vector<PlannedBenchmark> plan, double every_s)
      : ConsoleReporter(OO_None), plan_(std::move(plan)), every_s_(every_s) {
    for (const auto& b : plan_) {
      remaining_[b.family] += b.predicted_s;
      predicted_[b.name] = b.predicted_s;
      family_of_[b.name] = b.family;
    }
  }

  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    const double now = seconds();
    for (const Run& r : reports) {
      const std::string name = r.run_name.function_name;
      if (r.run_type != Run::RT_Iteration || !done_.insert(name).second) continue;
      const auto it = predicted_.find(name);
      if (it == predicted_.end()) continue;
      const std::string& family = family_of_[name];
      remaining_[family] -= it->second;
      done_predicted_[family] += it->second;
      done_measured_[family] += now - last_report_;
    }
    last_report_ = now;
    if (now - last_line_ < every_s_ && done_.size() < plan_.size()) return;
    last_line_ = now;
    std::fprintf(stderr, "bench_solve: %zu/%zu benchmarks done, %.0f s elapsed, ~%.0f s left\n",
                 done_.size(), plan_.size(), now, estimate_left());
  }

 private:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  // Per family: remaining prediction x (measured / predicted) of its finished benchmarks;
  // a family not started yet takes the ratio over all finished ones.
  double estimate_left() const {
    double measured = 0.0, predicted = 0.0;
    for (const auto& [family, p] : done_predicted_) {
      predicted += p;
      measured += done_measured_.at(family);
    }
    const double overall = predicted > 0.0 ? measured / predicted : 1.0;
    double left = 0.0;
    for (const auto& [family, rest] : remaining_) {
      const auto p = done_predicted_.find(family);
      const double ratio = p != done_predicted_.end() && p->second > 0.0
                               ? done_measured_.at(family) / p->second
                               : overall;
      left += std::max(0.0, rest) * ratio;
    }
    return left;
  }

  std::vector<PlannedBenchmark> plan_;
  double every_s_;
  std::map<std::string, double> predicted_, remaining_, done_predicted_, done_measured_;
  std::map<std::string, std::string> family_of_;
  std::set<std::string> done_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double last_report_ = 0.0, last_line_ = 0.0;
};

}  // namespace ppfc::bench
