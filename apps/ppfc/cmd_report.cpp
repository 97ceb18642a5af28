// `ppfc report`: the solver comparison report (issue 7). Reads Google Benchmark JSON
// files (bench_solve, bench_ocp, ppfc_kinematics_bench: --benchmark_format=json) and the
// summary.json files of `ppfc simulate --out DIR` runs, and writes OUT/report.md, one CSV
// per table and SVG plots (gnuplot). scripts/report.sh runs the whole chain;
// bench/README.md documents the benchmark names and counters this file reads.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "command.hpp"
#include "ppfc/plot/gnuplot.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ReportOptions {
  std::vector<std::string> bench;
  std::vector<std::string> sims;
  std::vector<std::string> notes;
  std::string out = "report";
};

// ---- small helpers -----------------------------------------------------------------

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream os;
  const double a = std::abs(v);
  if (a != 0.0 && (a < 1e-3 || a >= 1e6)) {
    os << std::scientific << std::setprecision(digits - 1) << v;
  } else {
    os << std::setprecision(digits) << v;
  }
  return os.str();
}

double to_ns(double value, const std::string& unit) {
  if (unit == "us") return value * 1e3;
  if (unit == "ms") return value * 1e6;
  if (unit == "s") return value * 1e9;
  return value;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

// A markdown table and its CSV twin.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::string markdown() const {
    std::ostringstream os;
    os << "|";
    for (const auto& h : header) os << ' ' << h << " |";
    os << "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) os << "---|";
    os << "\n";
    for (const auto& r : rows) {
      os << "|";
      for (const auto& c : r) os << ' ' << c << " |";
      os << "\n";
    }
    return os.str();
  }
  std::string csv() const {
    std::ostringstream os;
    auto line = [&](const std::vector<std::string>& r) {
      for (std::size_t i = 0; i < r.size(); ++i) {
        std::string c = r[i];
        if (c == "-") c.clear();
        if (c.find_first_of(",\"") != std::string::npos) {
          std::string q;
          for (char ch : c) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
          c = "\"" + q + "\"";
        }
        os << (i ? "," : "") << c;
      }
      os << "\n";
    };
    line(header);
    for (const auto& r : rows) line(r);
    return os.str();
  }
};

// ---- benchmark results -------------------------------------------------------------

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

struct BenchFile {
  std::string file;
  json context;
};

void load_benchmarks(const std::string& file, std::vector<Bench>& out,
                     std::vector<BenchFile>& files) {
  // Google Benchmark writes non-finite counters as bare NaN / inf: make them null.
  std::string text = read_text(file);
  for (const std::string bad : {"-nan", "-NaN", "NaN", "nan", "-inf", "inf"}) {
    const std::string from = ": " + bad + ",", from_end = ": " + bad + "\n";
    for (std::size_t pos; (pos = text.find(from)) != std::string::npos;) {
      text.replace(pos, from.size(), ": null,");
    }
    for (std::size_t pos; (pos = text.find(from_end)) != std::string::npos;) {
      text.replace(pos, from_end.size(), ": null\n");
    }
  }
  const json j = json::parse(text);
  files.push_back({file, j.value("context", json::object())});
  const std::set<std::string> fixed{"name",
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
  for (const auto& name : order) {
    const auto& reps = runs[name];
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
    out.push_back(r);
  }
}

// OcpSolve/<solver>/<formulation>/hp:<hp>/<start>
struct OcpRow {
  std::string solver, formulation, start;
  int hp = 0;
  const Bench* bench = nullptr;
  double median_ms() const { return bench->counter("t_median_ms"); }
};

std::vector<OcpRow> ocp_rows(const std::vector<Bench>& benches) {
  std::vector<OcpRow> rows;
  for (const auto& b : benches) {
    const auto p = split(b.name, '/');
    if (p.size() < 5 || p[0] != "OcpSolve" || p[3].rfind("hp:", 0) != 0) continue;
    rows.push_back({p[1], p[2], p[4], std::atoi(p[3].c_str() + 3), &b});
  }
  const std::map<std::string, int> solver_order{
      {"gpsqp", 0}, {"ipopt", 1}, {"ipopt-lbfgs", 2}, {"gpsqp-dense", 3}, {"gpsqp-cholmod", 4}};
  auto key = [&](const OcpRow& r) {
    const auto it = solver_order.find(r.solver);
    return std::make_tuple(it == solver_order.end() ? 9 : it->second, r.solver, r.formulation,
                           r.start == "cold", r.hp);
  };
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const OcpRow& a, const OcpRow& b) { return key(a) < key(b); });
  return rows;
}

const OcpRow* find_row(const std::vector<OcpRow>& rows, const std::string& solver,
                       const std::string& formulation, int hp, const std::string& start) {
  for (const auto& r : rows) {
    if (r.solver == solver && r.formulation == formulation && r.hp == hp && r.start == start) {
      return &r;
    }
  }
  return nullptr;
}

// Least-squares slope of log t against log hp.
struct Fit {
  double exponent = kNaN, r2 = kNaN;
  int points = 0, hp_min = 0, hp_max = 0;
};
Fit fit_power(const std::vector<std::pair<int, double>>& pts) {
  Fit f;
  std::vector<std::pair<double, double>> xy;
  for (const auto& [hp, t] : pts) {
    if (hp > 0 && std::isfinite(t) && t > 0.0) xy.emplace_back(std::log(hp), std::log(t));
  }
  f.points = static_cast<int>(xy.size());
  if (xy.size() < 2) return f;
  f.hp_min = pts.front().first;
  f.hp_max = pts.back().first;
  double mx = 0, my = 0;
  for (const auto& [x, y] : xy) {
    mx += x;
    my += y;
  }
  mx /= static_cast<double>(xy.size());
  my /= static_cast<double>(xy.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto& [x, y] : xy) {
    sxx += (x - mx) * (x - mx);
    sxy += (x - mx) * (y - my);
    syy += (y - my) * (y - my);
  }
  if (sxx <= 0) return f;
  f.exponent = sxy / sxx;
  f.r2 = syy > 0 ? sxy * sxy / (sxx * syy) : 1.0;
  return f;
}

// Where series a stops being faster than b (or the reverse), interpolated in log-log.
std::string crossover(const std::vector<int>& hps, const std::vector<double>& a,
                      const std::vector<double>& b, const std::string& name_a,
                      const std::string& name_b) {
  std::vector<int> h;
  std::vector<double> r;
  for (std::size_t i = 0; i < hps.size(); ++i) {
    if (std::isfinite(a[i]) && std::isfinite(b[i]) && a[i] > 0 && b[i] > 0) {
      h.push_back(hps[i]);
      r.push_back(std::log(a[i] / b[i]));
    }
  }
  if (h.size() < 2) return "not enough points";
  std::ostringstream os;
  bool any = false;
  for (std::size_t i = 1; i < h.size(); ++i) {
    if ((r[i - 1] < 0) != (r[i] < 0)) {
      const double x0 = std::log(h[i - 1]), x1 = std::log(h[i]);
      const double x = x0 + (0.0 - r[i - 1]) * (x1 - x0) / (r[i] - r[i - 1]);
      os << (any ? "; " : "") << "at hp ~ " << num(std::exp(x), 2) << " (between " << h[i - 1]
         << " and " << h[i] << ", " << (r[i] < 0 ? name_a : name_b) << " faster above)";
      any = true;
    }
  }
  if (!any) {
    os << "none in hp " << h.front() << ".." << h.back() << ": " << (r[0] < 0 ? name_a : name_b)
       << " is faster over the whole range (time ratio " << name_a << "/" << name_b << " "
       << num(std::exp(r.front()), 2) << " at hp " << h.front() << ", "
       << num(std::exp(r.back()), 2) << " at hp " << h.back() << ")";
  }
  return os.str();
}

// ---- machine -----------------------------------------------------------------------

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto pos = line.find(':');
      if (pos != std::string::npos) return line.substr(pos + 2);
    }
  }
  return "unknown";
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return buf;
}

// ---- plots -------------------------------------------------------------------------

struct Series {
  std::string title;
  std::vector<std::pair<double, double>> points;
};

// Writes OUT/<stem>.svg through gnuplot; data in OUT/plot-data/<stem>-<i>.dat.
bool plot(const fs::path& out, const std::string& stem, const std::string& title,
          const std::string& ylabel, bool logy, const std::vector<Series>& series) {
  const fs::path data = out / "plot-data";
  fs::create_directories(data);
  std::ostringstream gp;
  gp << "set terminal svg size 800,500 dynamic font 'sans,11'\n"
     // Paths relative to OUT (gnuplot runs there): the folder can be moved or committed.
     << "set output '" << stem << ".svg'\n"
     << "set title '" << title << "'\nset xlabel 'prediction horizon hp'\n"
     << "set ylabel '" << ylabel << "'\nset logscale x 2\n"
     << (logy ? "set logscale y\n" : "") << "set key left top\nset grid\n"
     << "set xtics (4, 8, 12, 16, 24, 32, 64)\nplot ";
  int used = 0;
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (series[i].points.empty()) continue;
    const fs::path file = data / (stem + "-" + std::to_string(i) + ".dat");
    std::ostringstream d;
    for (const auto& [x, y] : series[i].points) {
      if (std::isfinite(y)) d << x << ' ' << y << '\n';
    }
    write_text(file, d.str());
    gp << (used++ ? ", " : "") << "'plot-data/" << file.filename().string()
       << "' using 1:2 with linespoints title '" << series[i].title << "'";
  }
  if (used == 0) return false;
  gp << "\n";
  std::string message;
  return ppfc::plot::run_gnuplot(out, "plot-data/" + stem + ".gp", gp.str(), message);
}

// ---- the report --------------------------------------------------------------------

int run_report(const ReportOptions& o) {
  if (o.bench.empty() && o.sims.empty()) {
    throw ppfc::app::UsageError(
        "give benchmark JSON files (--bench) and/or simulation folders (--sim)");
  }
  // Every input is read (and its JSON parsed) before the output folder is created, so
  // that a bad input leaves nothing behind; errors name the file.
  std::vector<Bench> benches;
  std::vector<BenchFile> files;
  for (const auto& f : o.bench) {
    try {
      load_benchmarks(f, benches, files);
    } catch (const json::exception& e) {
      throw std::runtime_error(f + ": invalid benchmark JSON: " + e.what());
    }
  }
  for (const auto& dir : o.sims) {
    const fs::path file = fs::path(dir) / "summary.json";
    try {
      const json summary = json::parse(read_text(file));
      (void)summary;
    } catch (const json::exception& e) {
      throw std::runtime_error(file.string() + ": invalid summary JSON: " + e.what());
    }
  }
  const fs::path out = o.out;
  fs::create_directories(out);

  std::ostringstream md;
  std::vector<std::string> written;
  auto save_csv = [&](const std::string& name, const Table& t) {
    write_text(out / (name + ".csv"), t.csv());
    written.push_back(name + ".csv");
  };

  md << "# ppfc solver comparison report\n\n";
  md << "Generated by `ppfc report` (scripts/report.sh) on " << now_utc() << ".\n\n";
  md << "## Machine\n\n";
  md << "- CPU: " << cpu_model() << "\n";
  md << "- logical cores: " << std::thread::hardware_concurrency() << "\n";
  for (const auto& f : files) {
    const auto& c = f.context;
    md << "- `" << fs::path(f.file).filename().string() << "`: run " << c.value("date", "?") << ", "
       << c.value("num_cpus", 0) << " CPUs at " << c.value("mhz_per_cpu", 0) << " MHz"
       << ", Google Benchmark library build " << c.value("library_build_type", "?")
       << " (the Debian package's; ppfc itself is Release)";
    if (c.contains("load_avg") && c["load_avg"].is_array() && !c["load_avg"].empty()) {
      md << ", load average at start " << num(c["load_avg"][0].get<double>(), 2);
    }
    md << "\n";
  }
  for (const auto& n : o.notes) md << "- " << n << "\n";
  md << "\nAbsolute times come from a shared machine (other jobs may have been running); the "
        "ratios measured in the same run are the robust figures.\n\n";

  // --- OCP solves ---------------------------------------------------------------------
  const std::vector<OcpRow> rows = ocp_rows(benches);
  std::vector<int> hps;
  for (const auto& r : rows) hps.push_back(r.hp);
  std::sort(hps.begin(), hps.end());
  hps.erase(std::unique(hps.begin(), hps.end()), hps.end());
  if (!rows.empty()) {
    md << "## PPFC OCP solve (Algorithm 2) on a recorded closed-loop trajectory\n\n"
       << "Each benchmark solves consecutive states (as many as the denominator of the "
          "*failures* column: fewer for the expensive combinations) of a recorded closed-loop run "
          "of the default scenario "
          "(gpsqp controller), one solve per state. *warm*: from the previous solution shifted "
          "by one step, with its multipliers (as the controller does); *cold*: from mu = 0 "
          "without multipliers. Solver settings are the scenario's (tolerance 1e-6, at most 50 "
          "iterations). *unconverged*: usable but not converged (iteration cap: Algorithm 2 keeps "
          "the "
          "iterate); *failures*: unusable results / solves. *median* and *p95* are over the solves "
          "of one run (the median over "
          "repetitions when the benchmark was repeated); *mean* is Google Benchmark's time per "
          "iteration. *mu err* is |mu - mu_ref|_inf against Ipopt at tolerance 1e-10 on the same "
          "state (median / max over the solves whose reference converged). *vars*: NLP "
          "variables.\n\n";
    Table t{{"solver", "formulation", "hp", "start", "vars", "median ms", "p95 ms", "max ms",
             "mean ms", "inner it", "outer it", "cost", "mu err median", "mu err max", "violation",
             "unconverged", "failures"},
            {}};
    for (const auto& r : rows) {
      const Bench& b = *r.bench;
      t.rows.push_back({r.solver, r.formulation, std::to_string(r.hp), r.start,
                        num(b.counter("variables"), 4), num(b.counter("t_median_ms")),
                        num(b.counter("t_p95_ms")), num(b.counter("t_max_ms")),
                        num(b.real_ns * 1e-6), num(b.counter("inner_iterations")),
                        num(b.counter("outer_iterations")), num(b.counter("cost")),
                        num(b.counter("mu_error"), 2), num(b.counter("mu_error_max"), 2),
                        num(b.counter("violation"), 2), num(b.counter("unconverged"), 4),
                        num(b.counter("failures"), 4) + "/" + num(b.counter("solves"), 4)});
    }
    md << t.markdown() << "\n";
    save_csv("ocp_solve", t);

    // Speed-up.
    Table s{{"formulation", "start", "hp", "gpsqp median ms", "ipopt median ms", "ipopt / gpsqp",
             "gpsqp inner it", "ipopt inner it"},
            {}};
    for (const std::string f : {"condensed", "sparse"}) {
      for (const std::string start : {"warm", "cold"}) {
        for (int hp : hps) {
          const OcpRow* g = find_row(rows, "gpsqp", f, hp, start);
          const OcpRow* i = find_row(rows, "ipopt", f, hp, start);
          if (!g || !i) continue;
          s.rows.push_back({f, start, std::to_string(hp), num(g->median_ms()), num(i->median_ms()),
                            num(i->median_ms() / g->median_ms()),
                            num(g->bench->counter("inner_iterations")),
                            num(i->bench->counter("inner_iterations"))});
        }
      }
    }
    md << "### Speed-up of gpsqp over Ipopt (same run, median solve time)\n\n"
       << s.markdown() << "\n";
    save_csv("speedup", s);

    // Scaling exponents.
    Table e{
        {"solver", "formulation", "start", "exponent a (t ~ hp^a)", "R^2", "hp range", "points"},
        {}};
    std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::pair<int, double>>>
        series;
    for (const auto& r : rows)
      series[{r.solver, r.formulation, r.start}].push_back({r.hp, r.median_ms()});
    for (const auto& [k, pts] : series) {
      const Fit f = fit_power(pts);
      if (f.points < 2) continue;
      e.rows.push_back({std::get<0>(k), std::get<1>(k), std::get<2>(k), num(f.exponent), num(f.r2),
                        std::to_string(f.hp_min) + ".." + std::to_string(f.hp_max),
                        std::to_string(f.points)});
    }
    md << "### How the cost of a solve grows with hp\n\n"
          "Least-squares fit of log(median solve time) against log(hp) over the measured "
          "horizons: t ~ hp^a.\n\n"
       << e.markdown() << "\n";
    save_csv("scaling", e);

    // Crossovers.
    md << "### Dense vs sparse linear algebra: crossover\n\n";
    auto col = [&](const std::string& solver, const std::string& f, const std::string& start) {
      std::vector<double> v;
      for (int hp : hps) {
        const OcpRow* r = find_row(rows, solver, f, hp, start);
        v.push_back(r ? r->median_ms() : kNaN);
      }
      return v;
    };
    Table c{{"comparison", "start", "crossover"}, {}};
    for (const std::string solver : {"gpsqp", "ipopt", "ipopt-lbfgs"}) {
      for (const std::string start : {"warm", "cold"}) {
        const auto a = col(solver, "condensed", start), b = col(solver, "sparse", start);
        if (std::none_of(a.begin(), a.end(), [](double x) { return std::isfinite(x); })) continue;
        c.rows.push_back({solver + ": condensed (dense Hessian) vs sparse formulation", start,
                          crossover(hps, a, b, "condensed", "sparse")});
      }
    }
    {
      const auto a = col("gpsqp-dense", "sparse", "warm"),
                 b = col("gpsqp-cholmod", "sparse", "warm");
      c.rows.push_back(
          {"gpsqp on the sparse formulation: dense Eigen LLT vs CHOLMOD "
           "(linear_solver forced)",
           "warm", crossover(hps, a, b, "dense", "CHOLMOD")});
    }
    md << c.markdown() << "\n";
    save_csv("crossover", c);
    {
      Table d{{"hp", "gpsqp-dense ms", "gpsqp-cholmod ms", "gpsqp auto ms", "dense / cholmod"}, {}};
      for (int hp : hps) {
        const OcpRow* a = find_row(rows, "gpsqp-dense", "sparse", hp, "warm");
        const OcpRow* b = find_row(rows, "gpsqp-cholmod", "sparse", hp, "warm");
        const OcpRow* g = find_row(rows, "gpsqp", "sparse", hp, "warm");
        if (!a && !b) continue;
        d.rows.push_back({std::to_string(hp), a ? num(a->median_ms()) : "-",
                          b ? num(b->median_ms()) : "-", g ? num(g->median_ms()) : "-",
                          a && b ? num(a->median_ms() / b->median_ms()) : "-"});
      }
      if (!d.rows.empty()) {
        md << "gpsqp's linear algebra on the sparse formulation (warm, median ms; *auto* picks "
              "CHOLMOD from 300 variables when the Hessian is sparse enough):\n\n"
           << d.markdown() << "\n";
        save_csv("linear_algebra", d);
      }
    }

    // Plots.
    if (ppfc::plot::gnuplot_available()) {
      for (const std::string f : {"condensed", "sparse"}) {
        std::vector<Series> time_series, iter_series;
        for (const std::string solver :
             {"gpsqp", "ipopt", "ipopt-lbfgs", "gpsqp-dense", "gpsqp-cholmod"}) {
          for (const std::string start : {"warm", "cold"}) {
            Series ts{solver + " " + start, {}}, is{solver + " " + start, {}};
            for (int hp : hps) {
              const OcpRow* r = find_row(rows, solver, f, hp, start);
              if (!r) continue;
              ts.points.emplace_back(hp, r->median_ms());
              is.points.emplace_back(hp, r->bench->counter("inner_iterations"));
            }
            time_series.push_back(ts);
            iter_series.push_back(is);
          }
        }
        if (plot(out, "solve_time_" + f, "OCP solve time, " + f + " formulation (median)",
                 "solve time [ms]", true, time_series)) {
          written.push_back("solve_time_" + f + ".svg");
          md << "![solve time, " << f << "](solve_time_" << f << ".svg)\n\n";
        }
        if (plot(out, "iterations_" + f, "inner iterations per solve, " + f + " formulation",
                 "inner iterations (mean)", true, iter_series)) {
          written.push_back("iterations_" + f + ".svg");
          md << "![iterations, " << f << "](iterations_" << f << ".svg)\n\n";
        }
      }
    } else {
      md << "(gnuplot not found: no plots)\n\n";
    }
  }

  // --- derivatives ------------------------------------------------------------------
  {
    std::map<std::pair<std::string, int>, std::map<std::string, double>> d;
    for (const auto& b : benches) {
      const auto p = split(b.name, '/');
      if (p.size() >= 4 && p[0] == "Derivatives" && p[3].rfind("hp:", 0) == 0) {
        d[{p[2], std::atoi(p[3].c_str() + 3)}][p[1]] = b.real_ns * 1e-3;
      } else if (p.size() >= 3 && p[0] == "GaussNewton" && p[2].rfind("hp:", 0) == 0) {
        d[{p[1], std::atoi(p[2].c_str() + 3)}]["gauss_newton"] = b.real_ns * 1e-3;
      }
    }
    if (!d.empty()) {
      auto get = [](const std::map<std::string, double>& m, const std::string& k) {
        auto it = m.find(k);
        return it == m.end() ? kNaN : it->second;
      };
      Table t{{"formulation", "hp", "analytic us", "tool-space AD us", "forward FD us",
               "FD / analytic", "AD / analytic", "Gauss-Newton Hessian us"},
              {}};
      for (const auto& [k, m] : d) {
        const double a = get(m, "analytic"), ad = get(m, "tool_ad"), fd = get(m, "forward_fd");
        t.rows.push_back({k.first, std::to_string(k.second), num(a), num(ad), num(fd), num(fd / a),
                          num(ad / a), num(get(m, "gauss_newton"))});
      }
      md << "## Derivative evaluation (cost + gradient)\n\n"
            "At a recorded state with a random mu. *analytic*: the hand-derived terms; "
            "*tool-space AD*: lateral, axis and speed terms through problems/tool_residual.hpp "
            "(forward AD in tool space, analytic kinematics); *forward FD*: one cost "
            "evaluation per variable.\n\n"
         << t.markdown() << "\n";
      save_csv("derivatives", t);
    }
  }

  // --- HS problems ------------------------------------------------------------------
  {
    std::map<std::string, std::map<std::string, const Bench*>> hs;
    std::vector<std::string> names;
    for (const auto& b : benches) {
      const auto p = split(b.name, '/');
      if (p.size() >= 3 && p[0] == "HS") {
        if (!hs.count(p[2])) names.push_back(p[2]);
        hs[p[2]][p[1]] = &b;
      }
    }
    if (!names.empty()) {
      Table t{{"problem", "ipopt us", "ipopt it", "ipopt status", "gpsqp us", "gpsqp it",
               "gpsqp status", "ipopt / gpsqp", "gpsqp f error"},
              {}};
      std::vector<double> ratios;
      for (const auto& n : names) {
        const Bench* i = hs[n].count("ipopt") ? hs[n]["ipopt"] : nullptr;
        const Bench* g = hs[n].count("gpsqp") ? hs[n]["gpsqp"] : nullptr;
        const double ratio = i && g ? i->real_ns / g->real_ns : kNaN;
        if (std::isfinite(ratio)) ratios.push_back(ratio);
        t.rows.push_back({n, i ? num(i->real_ns * 1e-3) : "-",
                          i ? num(i->counter("solver_iterations")) : "-", i ? i->label : "-",
                          g ? num(g->real_ns * 1e-3) : "-",
                          g ? num(g->counter("solver_iterations")) : "-", g ? g->label : "-",
                          num(ratio), g ? num(g->counter("objective_error"), 2) : "-"});
      }
      md << "## Hock-Schittkowski problems\n\n"
            "Each problem from its standard start, default options (tolerance 1e-8, exact "
            "Hessian). Median ratio ipopt / gpsqp: "
         << num(median(ratios)) << ".\n\n"
         << t.markdown() << "\n";
      save_csv("hs", t);
    }
  }

  // --- other benchmarks (kinematics, bench_ocp, ...) ---------------------------------
  {
    Table t{{"executable", "benchmark", "time us", "cpu us", "counters"}, {}};
    for (const auto& b : benches) {
      const std::string first = split(b.name, '/')[0];
      if (first == "OcpSolve" || first == "Derivatives" || first == "GaussNewton" ||
          first == "HS") {
        continue;
      }
      std::string counters;
      for (const auto& [k, v] : b.counters)
        counters += (counters.empty() ? "" : "; ") + k + " " + num(v);
      t.rows.push_back(
          {b.executable, b.name, num(b.real_ns * 1e-3), num(b.cpu_ns * 1e-3), counters});
    }
    if (!t.rows.empty()) {
      md << "## Other benchmarks (kinematics, OCP evaluation)\n\n" << t.markdown() << "\n";
      save_csv("other_benchmarks", t);
    }
  }

  // --- closed loop --------------------------------------------------------------------
  if (!o.sims.empty()) {
    Table t{{"run", "controller", "solver", "completed", "simulated s", "lateral RMS mm",
             "axis RMS deg", "height RMS mm", "lateral max mm", "solve mean ms", "solve p99 ms",
             "iterations mean", "failures"},
            {}};
    for (const auto& dir : o.sims) {
      const fs::path file = fs::path(dir) / "summary.json";
      const json j = json::parse(read_text(file));
      auto stat = [&](const char* key, const char* field) {
        return j.contains(key) && j[key].contains(field) ? j[key][field].get<double>() : kNaN;
      };
      std::string run = fs::path(dir).filename().string();
      if (run.rfind("sim-", 0) == 0) run = run.substr(4);
      const std::string controller = j.value("controller", "?");
      const bool tracking = controller == "tracking";
      t.rows.push_back(
          {run, controller, tracking ? "-" : j.value("solver", "?"),
           j.value("completed", false) ? "yes" : "no", num(j.value("duration_s", kNaN), 4),
           num(stat("lateral_error_mm", "rms")), num(stat("axis_misalignment_deg", "rms")),
           num(stat("layer_height_error_mm", "rms")), num(stat("lateral_error_mm", "max")),
           tracking ? "-" : num(stat("solve_time_ms", "mean")),
           tracking ? "-" : num(stat("solve_time_ms", "p99")),
           tracking ? "-" : num(stat("iterations", "mean")),
           std::to_string(j.value("solver_failures", 0L))});
    }
    md << "## Closed loop (default bio-printing scenario)\n\n"
          "`ppfc simulate` per solver and with the time-parameterised tracking baseline. "
          "RMS figures ignore the settling time; solve times are per control period.\n\n"
       << t.markdown() << "\n";
    save_csv("closed_loop", t);
  }

  md << "## Files\n\n";
  for (const auto& w : written) md << "- `" << w << "`\n";
  md << "\nInputs:";
  for (const auto& f : o.bench) md << " `" << fs::path(f).filename().string() << "`";
  for (const auto& s : o.sims) md << " `" << fs::path(s).filename().string() << "/summary.json`";
  md << "\n";
  write_text(out / "report.md", md.str());
  std::cout << "wrote " << (out / "report.md").string();
  for (const auto& w : written) std::cout << ", " << w;
  std::cout << "\n";
  return 0;
}

const ppfc::app::CommandRegistration kReport{ppfc::app::Command{
    "report", "Solver comparison report from benchmark JSON files and simulation summaries",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ReportOptions>();
      sub.add_option("--bench", o->bench,
                     "Google Benchmark JSON file(s) (bench_solve, bench_ocp, kinematics)")
          ->check(CLI::ExistingFile);
      sub.add_option("--sim", o->sims,
                     "Folder(s) written by `ppfc simulate --out` (summary.json); the name "
                     "after sim- labels the run")
          ->check(CLI::ExistingDirectory);
      sub.add_option("--note", o->notes, "Line(s) added to the machine section");
      sub.add_option("--out", o->out, "Output folder (default: report)");
      return [o] { return run_report(*o); };
    }}};

}  // namespace
