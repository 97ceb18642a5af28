#pragma once
// `ppfc report` (cmd_report.cpp), private to the ppfc program: the inputs it reads
// (report_inputs.cpp: Google Benchmark JSON files, `ppfc simulate` folders), the tables
// (report_tables.cpp) and the plots (report_plots.cpp) it writes into report.md.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ppfc::app::report {

namespace fs = std::filesystem;
using nlohmann::json;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ReportOptions {
  std::vector<std::string> bench;
  std::vector<std::string> sims;
  std::vector<std::string> notes;
  std::string out = "report";
};

// ---- small helpers (report_tables.cpp) ---------------------------------------------

std::vector<std::string> split(const std::string& s, char sep);
// Median of the finite values; NaN when there are none.
double median(std::vector<double> v);
// `digits` significant digits, scientific outside [1e-3, 1e6); "-" when not finite.
std::string num(double v, int digits = 3);
std::string read_text(const fs::path& file);
void write_text(const fs::path& file, const std::string& text);

// A markdown table and its CSV twin.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::string markdown() const;
  std::string csv() const;
};

// ---- inputs (report_inputs.cpp) ----------------------------------------------------

// One benchmark (all repetitions pooled: each figure is the median over repetitions).
struct Bench {
  std::string name;        // run_name without the /iterations:, /min_time:, ... suffixes
  std::string executable;  // which JSON file
  double real_ns = kNaN, cpu_ns = kNaN;
  int repetitions = 0;
  std::string label;
  std::map<std::string, double> counters;
  double counter(const std::string& key) const {
    auto it = counters.find(key);
    return it == counters.end() ? kNaN : it->second;
  }
};

// A benchmark JSON file and its "context" (machine, date, load).
struct BenchFile {
  std::string file;
  json context;
};

// A `ppfc simulate --out DIR` folder and its parsed summary.json.
struct SimRun {
  std::string dir;
  json summary;
};

struct ReportInputs {
  std::vector<Bench> benches;  // in file order, then in first-appearance order
  std::vector<BenchFile> files;
  std::vector<SimRun> sims;
};

// Reads and parses every input; throws naming the file on a bad one (so that a bad
// input is refused before anything is written).
ReportInputs read_inputs(const ReportOptions& o);

// ---- report.md and the files beside it --------------------------------------------

// The report being written: report.md's text and the files written into `out` so far.
struct ReportOutput {
  fs::path out;
  std::ostringstream md;
  std::vector<std::string> written;

  // Writes OUT/<name>.csv and lists it.
  void save_csv(const std::string& name, const Table& t);
};

// OcpSolve/<solver>/<formulation>/hp:<hp>/<start>
struct OcpRow {
  std::string solver, formulation, start;
  int hp = 0;
  const Bench* bench = nullptr;
  double median_ms() const { return bench->counter("t_median_ms"); }
};

// The OcpSolve benchmarks, sorted by solver, formulation, start (warm first) and hp.
std::vector<OcpRow> ocp_rows(const std::vector<Bench>& benches);
// The distinct horizons of `rows`, ascending.
std::vector<int> horizons(const std::vector<OcpRow>& rows);
const OcpRow* find_row(const std::vector<OcpRow>& rows, const std::string& solver,
                       const std::string& formulation, int hp, const std::string& start);

// The report's sections, in the order report.md shows them; each writes nothing when
// its benchmarks are absent.
void write_ocp_tables(const std::vector<OcpRow>& rows, const std::vector<int>& hps,
                      ReportOutput& output);  // report_tables.cpp
void write_ocp_plots(const std::vector<OcpRow>& rows, const std::vector<int>& hps,
                     ReportOutput& output);  // report_plots.cpp
void write_derivatives_table(const std::vector<Bench>& benches, ReportOutput& output);
void write_hs_table(const std::vector<Bench>& benches, ReportOutput& output);
void write_other_benchmarks_table(const std::vector<Bench>& benches, ReportOutput& output);
void write_closed_loop_table(const std::vector<SimRun>& sims, ReportOutput& output);

}  // namespace ppfc::app::report
