// The tables of `ppfc report` (markdown in report.md, one CSV each) and the small text
// helpers they share. bench/README.md documents the benchmark names and counters read
// here.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <stdexcept>
#include <tuple>

#include "report.hpp"

namespace ppfc::app::report {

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

std::string num(double v, int digits) {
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

std::string Table::markdown() const {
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

std::string Table::csv() const {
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

void ReportOutput::save_csv(const std::string& name, const Table& t) {
  write_text(out / (name + ".csv"), t.csv());
  written.push_back(name + ".csv");
}

// ---- OCP solves --------------------------------------------------------------------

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

std::vector<int> horizons(const std::vector<OcpRow>& rows) {
  std::vector<int> hps;
  for (const auto& r : rows) hps.push_back(r.hp);
  std::sort(hps.begin(), hps.end());
  hps.erase(std::unique(hps.begin(), hps.end()), hps.end());
  return hps;
}

namespace {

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

// Every OcpSolve benchmark, one row each.
void write_ocp_solve_table(const std::vector<OcpRow>& rows, ReportOutput& output) {
  output.md
      << "## PPFC OCP solve (Algorithm 2) on a recorded closed-loop trajectory\n\n"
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
         "iteration. *mu err* is |mu - mu_ref|_inf on the same state (median / max over the "
         "solves with a reference). *mu_ref* per state is the first of: Ipopt at tolerance "
         "1e-10 (150 iterations, 1 s), Ipopt at 1e-8 (300 iterations, 4 s), gpsqp at 1e-10; "
         "the *reference* column counts the states per source and, when the tight one "
         "failed, Ipopt's status (time_budget: the 1 s ran out, e.g. on a loaded machine; "
         "max_iterations: the 150 iterations). *vars*: NLP variables.\n\n";
  Table t{{"solver", "formulation", "hp", "start", "vars", "median ms", "p95 ms", "max ms",
           "mean ms", "inner it", "outer it", "cost", "mu err median", "mu err max", "violation",
           "unconverged", "failures", "reference"},
          {}};
  for (const auto& r : rows) {
    const Bench& b = *r.bench;
    const std::string ref = b.label.rfind("ref: ", 0) == 0 ? b.label.substr(5) : "-";
    t.rows.push_back({r.solver, r.formulation, std::to_string(r.hp), r.start,
                      num(b.counter("variables"), 4), num(b.counter("t_median_ms")),
                      num(b.counter("t_p95_ms")), num(b.counter("t_max_ms")), num(b.real_ns * 1e-6),
                      num(b.counter("inner_iterations")), num(b.counter("outer_iterations")),
                      num(b.counter("cost")), num(b.counter("mu_error"), 2),
                      num(b.counter("mu_error_max"), 2), num(b.counter("violation"), 2),
                      num(b.counter("unconverged"), 4),
                      num(b.counter("failures"), 4) + "/" + num(b.counter("solves"), 4), ref});
  }
  output.md << t.markdown() << "\n";
  output.save_csv("ocp_solve", t);
}

void write_speedup_table(const std::vector<OcpRow>& rows, const std::vector<int>& hps,
                         ReportOutput& output) {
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
  output.md << "### Speed-up of gpsqp over Ipopt (same run, median solve time)\n\n"
            << s.markdown() << "\n";
  output.save_csv("speedup", s);
}

void write_scaling_table(const std::vector<OcpRow>& rows, ReportOutput& output) {
  Table e{{"solver", "formulation", "start", "exponent a (t ~ hp^a)", "R^2", "hp range", "points"},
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
  output.md << "### How the cost of a solve grows with hp\n\n"
               "Least-squares fit of log(median solve time) against log(hp) over the measured "
               "horizons: t ~ hp^a.\n\n"
            << e.markdown() << "\n";
  output.save_csv("scaling", e);
}

// Where the condensed formulation stops being faster than the sparse one, and gpsqp's
// dense linear algebra than CHOLMOD.
void write_crossover_tables(const std::vector<OcpRow>& rows, const std::vector<int>& hps,
                            ReportOutput& output) {
  output.md << "### Dense vs sparse linear algebra: crossover\n\n";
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
    const auto a = col("gpsqp-dense", "sparse", "warm"), b = col("gpsqp-cholmod", "sparse", "warm");
    c.rows.push_back(
        {"gpsqp on the sparse formulation: dense Eigen LLT vs CHOLMOD "
         "(linear_solver forced)",
         "warm", crossover(hps, a, b, "dense", "CHOLMOD")});
  }
  output.md << c.markdown() << "\n";
  output.save_csv("crossover", c);
}

// gpsqp on the sparse formulation with each linear solver forced, and its automatic pick.
void write_linear_algebra_table(const std::vector<OcpRow>& rows, const std::vector<int>& hps,
                                ReportOutput& output) {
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
    output.md << "gpsqp's linear algebra on the sparse formulation (warm, median ms; *auto* picks "
                 "CHOLMOD from 300 variables when the Hessian is sparse enough):\n\n"
              << d.markdown() << "\n";
    output.save_csv("linear_algebra", d);
  }
}

}  // namespace

void write_ocp_tables(const std::vector<OcpRow>& rows, const std::vector<int>& hps,
                      ReportOutput& output) {
  if (rows.empty()) return;
  write_ocp_solve_table(rows, output);
  write_speedup_table(rows, hps, output);
  write_scaling_table(rows, output);
  write_crossover_tables(rows, hps, output);
  write_linear_algebra_table(rows, hps, output);
}

// ---- the other benchmarks and the closed loop --------------------------------------

void write_derivatives_table(const std::vector<Bench>& benches, ReportOutput& output) {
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
    output.md
        << "## Derivative evaluation (cost + gradient)\n\n"
           "At a recorded state with a random mu. *analytic*: the hand-derived terms; "
           "*tool-space AD*: lateral, axis and speed terms through problems/tool_residual.hpp "
           "(forward AD in tool space, analytic kinematics); *forward FD*: one cost "
           "evaluation per variable.\n\n"
        << t.markdown() << "\n";
    output.save_csv("derivatives", t);
  }
}

void write_hs_table(const std::vector<Bench>& benches, ReportOutput& output) {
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
    output.md << "## Hock-Schittkowski problems\n\n"
                 "Each problem from its standard start, default options (tolerance 1e-8, exact "
                 "Hessian). Median ratio ipopt / gpsqp: "
              << num(median(ratios)) << ".\n\n"
              << t.markdown() << "\n";
    output.save_csv("hs", t);
  }
}

// Kinematics, bench_ocp, ...: whatever no other table shows.
void write_other_benchmarks_table(const std::vector<Bench>& benches, ReportOutput& output) {
  Table t{{"executable", "benchmark", "time us", "cpu us", "counters"}, {}};
  for (const auto& b : benches) {
    const std::string first = split(b.name, '/')[0];
    if (first == "OcpSolve" || first == "Derivatives" || first == "GaussNewton" || first == "HS") {
      continue;
    }
    std::string counters;
    for (const auto& [k, v] : b.counters)
      counters += (counters.empty() ? "" : "; ") + k + " " + num(v);
    t.rows.push_back({b.executable, b.name, num(b.real_ns * 1e-3), num(b.cpu_ns * 1e-3), counters});
  }
  if (!t.rows.empty()) {
    output.md << "## Other benchmarks (kinematics, OCP evaluation)\n\n" << t.markdown() << "\n";
    output.save_csv("other_benchmarks", t);
  }
}

// The closed-loop row's solve-time cells against the control period: the solves over
// it (count and share), p99 / period; `late` says whether the row gets the mark.
struct PeriodCells {
  std::string period, over, p99_ratio;
  bool late = false;
};

PeriodCells period_cells(const json& j, double p99_ms) {
  PeriodCells c{"-", "-", "-"};
  if (!j.contains("control_period_ms") || !j["control_period_ms"].is_number()) return c;
  const double period = j["control_period_ms"].get<double>();
  const long over = j.value("solves_over_period", 0L);
  const double solved = j.contains("solve_time_ms") ? j["solve_time_ms"].value("count", 0.0) : 0.0;
  c.period = num(period);
  c.over = std::to_string(over) +
           (solved > 0 ? " (" + num(100.0 * static_cast<double>(over) / solved, 2) + " %)" : "");
  c.p99_ratio = num(p99_ms / period, 2);
  c.late = over > 0 || p99_ms > period;
  return c;
}

void write_closed_loop_table(const std::vector<SimRun>& sims, ReportOutput& output) {
  if (sims.empty()) return;
  Table t{{"run", "controller", "solver", "completed", "simulated s", "lateral RMS mm",
           "axis RMS deg", "height RMS mm", "lateral max mm", "solve mean ms", "solve p99 ms",
           "period ms", "solves over period", "p99 / period", "iterations mean", "failures"},
          {}};
  bool any_late = false;
  for (const auto& sim : sims) {
    const json& j = sim.summary;
    auto stat = [&](const char* key, const char* field) {
      return j.contains(key) && j[key].contains(field) ? j[key][field].get<double>() : kNaN;
    };
    std::string run = fs::path(sim.dir).filename().string();
    if (run.rfind("sim-", 0) == 0) run = run.substr(4);
    const std::string controller = j.value("controller", "?");
    const bool tracking = controller == "tracking";
    PeriodCells p =
        tracking ? PeriodCells{"-", "-", "-"} : period_cells(j, stat("solve_time_ms", "p99"));
    if (p.late) run += " (!)";
    any_late = any_late || p.late;
    t.rows.push_back(
        {run, controller, tracking ? "-" : j.value("solver", "?"),
         j.value("completed", false) ? "yes" : "no", num(j.value("duration_s", kNaN), 4),
         num(stat("lateral_error_mm", "rms")), num(stat("axis_misalignment_deg", "rms")),
         num(stat("layer_height_error_mm", "rms")), num(stat("lateral_error_mm", "max")),
         tracking ? "-" : num(stat("solve_time_ms", "mean")),
         tracking ? "-" : num(stat("solve_time_ms", "p99")), p.period, p.over, p.p99_ratio,
         tracking ? "-" : num(stat("iterations", "mean")),
         std::to_string(j.value("solver_failures", 0L))});
  }
  output.md << "## Closed loop (default bio-printing scenario)\n\n"
               "`ppfc simulate` per solver and with the time-parameterised tracking baseline. "
               "RMS figures ignore the settling time; solve times are per control period. "
               "*period*: the control period (ocp.dt); *solves over period*: solved periods "
               "whose solve took longer (count and share of the solved periods); *p99 / "
               "period*: above 1, more than 1 % of the solves miss the period.\n\n"
            << t.markdown() << "\n";
  if (any_late) {
    output.md << "(!) Solves longer than the control period: the simulation waits for them "
                 "(the plant does not move on while the controller computes), so these runs' "
                 "tracking figures are what the controller achieves with unlimited time per "
                 "period; on a real robot these periods would miss their deadline (see "
                 "`controller.solve_deadline`, docs/scenario.md, to simulate that).\n\n";
  }
  output.save_csv("closed_loop", t);
}

}  // namespace ppfc::app::report
