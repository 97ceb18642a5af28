#include "ppfc/plot/run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "ppfc/plot/gnuplot.hpp"
#include "ppfc/sim/world.hpp"

namespace ppfc::plot {

namespace {

// "[lo:hi]" of the finite values with t >= t_s, widened by 10 % (and to a small span
// for a constant series): the error panels show the settled run, so the start
// transient (millimetres) does not hide the steady state (micrometres).
std::string settled_range(const std::vector<sim::PeriodRecord>& records, double t_s,
                          double (*value)(const sim::PeriodRecord&)) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& r : records) {
    const double v = value(r);
    if (r.time < t_s || !std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) return "[*:*]";
  const double pad = std::max(0.1 * (hi - lo), 1e-6 * std::max(1.0, std::abs(hi)));
  std::ostringstream os;
  os << std::setprecision(6) << '[' << lo - pad << ':' << hi + pad << ']';
  return os.str();
}

double mm_or_nan(double metres) {
  return std::isfinite(metres) ? 1e3 * metres : NAN;
}

// The magnification that shows the settled lateral error's 99th percentile as about
// 2 mm in the top view: a power of ten (>= 1).
double lateral_magnification(const sim::RunSummary& summary) {
  const double p99_mm = summary.lateral_error_mm.p99;
  if (!(p99_mm > 0.0)) return 1.0;
  return std::max(1.0, std::pow(10.0, std::floor(std::log10(2.0 / p99_mm))));
}

void write_data(const std::vector<sim::PeriodRecord>& records, const sim::World& world,
                double magnification, const std::filesystem::path& dir) {
  std::ostringstream data;
  data << std::setprecision(9);
  data << "# t px py pz pdx pdy pdz lateral_mm axis_deg height_true_mm height_meas_mm "
          "solve_ms tool_speed_mm_s arc_length_rate_mm_s magnified_x_mm magnified_y_mm\n";
  for (const auto& r : records) {
    // The desired point moved by the lateral error alone (w_k, magnified): the intended
    // offset along the tilted tool axis is not an error and is left out.
    const Eigen::Vector3d magnified =
        r.desired_point +
        magnification * r.lateral_error * world.path.lateral_error_gradient(r.segment);
    data << r.time << ' ' << r.position.x() << ' ' << r.position.y() << ' ' << r.position.z() << ' '
         << r.desired_point.x() << ' ' << r.desired_point.y() << ' ' << r.desired_point.z() << ' '
         << 1e3 * r.lateral_error << ' ' << r.axis_error_deg << ' ' << mm_or_nan(r.height_true)
         << ' ' << mm_or_nan(r.height_measured) << ' ' << 1e3 * r.solve_time << ' '
         << 1e3 * r.tool_speed << ' ' << 1e3 * r.arc_length_rate << ' ' << 1e3 * magnified.x()
         << ' ' << 1e3 * magnified.y() << '\n';
  }
  std::ostringstream pathdata;
  pathdata << std::setprecision(9);
  for (const auto& p : world.path.points())
    pathdata << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  sim::write_text_file(dir / "plot_data.txt", data.str());
  sim::write_text_file(dir / "plot_path.txt", pathdata.str());
}

void path_plots(std::ostream& gp, const std::string& title, double magnification, double t_s) {
  gp << "set output 'path.svg'\n"
        "set title 'Desired and executed tool path (top view) - "
     << title
     << "'\n"
        "set xlabel 'x [mm]'\n"
        "set ylabel 'y [mm]'\n"
        "set size ratio -1\n"
        "set grid\n"
        "plot 'plot_path.txt' using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#999999' title "
        "'desired path', 'plot_data.txt' using ($2*1e3):($3*1e3) with lines lw 1 lc rgb '#d62728' "
        "title 'executed (includes the intended offset along the tilted axis)'\n"
        "set output 'path_error.svg'\n"
        "set title 'Lateral error magnified "
     << magnification << "x (top view) - " << title
     << "'\n"
        "plot 'plot_path.txt' using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#999999' title "
        "'desired path', 'plot_data.txt' using ($1 >= "
     << t_s << " ? $15 : NaN):16 with lines lw 1 lc rgb '#d62728' title 'desired point + "
     << magnification << " x lateral error w_k, t >= t_s = " << t_s
     << " s'\n"
        "set size noratio\n";
}

void error_plots(std::ostream& gp, const std::vector<sim::PeriodRecord>& records,
                 const sim::RunSummary& summary, const std::string& title) {
  const double t_s = summary.settling_time;
  const auto range = [&](double (*value)(const sim::PeriodRecord&)) {
    return settled_range(records, t_s, value);
  };
  gp << "set output 'errors.svg'\n"
        "unset title\n"
        "set multiplot layout 4,1 title 'Errors over time - "
     << title << " (y zoomed on t >= t_s = " << t_s
     << " s, the statistics window)'\n"
        "set xlabel 'time [s]'\n"
        "set arrow 1 from "
     << t_s << ", graph 0 to " << t_s
     << ", graph 1 nohead dt 2 lc rgb '#555555'\n"
        "set label 1 't_s' at "
     << t_s
     << ", graph 0.92 offset 0.5,0 tc rgb '#555555'\n"
        "set ylabel 'lateral error [mm]'\n"
        "set yrange "
     << range([](const sim::PeriodRecord& r) { return 1e3 * r.lateral_error; })
     << "\n"
        "plot 'plot_data.txt' using 1:8 with lines lc rgb '#1f77b4' notitle\n"
        "set ylabel 'axis misalignment [deg]'\n"
        "set yrange "
     << range([](const sim::PeriodRecord& r) { return r.axis_error_deg; })
     << "\n"
        "plot 'plot_data.txt' using 1:9 with lines lc rgb '#2ca02c' notitle\n"
        "set ylabel 'layer height [mm]'\n"
        "set yrange "
     << range([](const sim::PeriodRecord& r) { return mm_or_nan(r.height_true); })
     << "\n"
        "plot 'plot_data.txt' using 1:11 with lines lc rgb '#bbbbbb' title 'measured', '' using "
        "1:10 with lines lw 2 lc rgb '#d62728' title 'true', "
     << summary.desired_height_mm
     << " with lines dt 2 lc rgb 'black' title 'h_d'\n"
        "set ylabel 'speed [mm/s]'\n"
        "set yrange "
     << range([](const sim::PeriodRecord& r) { return 1e3 * r.tool_speed; })
     << "\n"
        "plot 'plot_data.txt' using 1:14 with lines lc rgb '#bbbbbb' title 'arc-length rate', '' "
        "using 1:13 with lines lw 2 lc rgb '#9467bd' title 'tool speed e_k . J_p q''', "
     << summary.v_d_mm_s
     << " with lines dt 2 lc rgb 'black' title 'v_d'\n"
        "unset multiplot\n"
        "unset arrow 1\n"
        "unset label 1\n"
        "set yrange [*:*]\n";
}

// Solve times on log-spaced bins with a log count axis, so that the rare slow solves
// (the tail that matters for a real-time controller) show next to the bulk, and the
// control period drawn as the deadline. The bins are counted here (plot_solve_time.txt:
// bin low, bin high, periods).
void solve_time_plot(std::ostream& gp, const std::vector<sim::PeriodRecord>& records,
                     const sim::RunSummary& summary, const std::string& title,
                     const std::filesystem::path& dir) {
  double lo = INFINITY, hi = 0.0;
  for (const auto& r : records) {
    if (r.solve_time > 0.0) {
      lo = std::min(lo, 1e3 * r.solve_time);
      hi = std::max(hi, 1e3 * r.solve_time);
    }
  }
  const double period = summary.control_period_ms;
  const double top = 1.0001 * std::max(hi, period);
  constexpr int kBins = 50;
  const double step = std::log10(top / lo) / kBins;
  std::vector<long> counts(kBins, 0);
  for (const auto& r : records) {
    if (!(r.solve_time > 0.0)) continue;
    const int b = static_cast<int>(std::log10(1e3 * r.solve_time / lo) / step);
    ++counts[static_cast<std::size_t>(std::clamp(b, 0, kBins - 1))];
  }
  std::ostringstream bins;
  bins << std::setprecision(9);
  for (int b = 0; b < kBins; ++b) {
    if (counts[static_cast<std::size_t>(b)] == 0) continue;
    bins << lo * std::pow(10.0, b * step) << ' ' << lo * std::pow(10.0, (b + 1) * step) << ' '
         << counts[static_cast<std::size_t>(b)] << '\n';
  }
  sim::write_text_file(dir / "plot_solve_time.txt", bins.str());
  gp << "set output 'solve_time.svg'\n"
        "set title 'OCP solve time per period ("
     << summary.solver << ") - " << title
     << "'\n"
        "set xlabel 'solve time [ms] (log)'\n"
        "set ylabel 'periods (log)'\n"
        "set logscale xy\n"
        "set xrange ["
     << 0.8 * lo << ':' << 1.25 * top
     << "]\n"
        "set yrange [0.8:*]\n"
        "set style fill solid 0.6\n"
        "set arrow 2 from "
     << period << ", graph 0 to " << period
     << ", graph 1 nohead lw 2 dt 2 lc rgb '#d62728'\n"
        "set label 2 'control period "
     << period << " ms (" << summary.solves_over_period << " solves longer)' at " << period
     << ", graph 0.95 right offset -0.5,0 tc rgb '#d62728'\n"
        "plot 'plot_solve_time.txt' using (sqrt($1*$2)):3:1:2:(0.8):3 with boxxyerror "
        "lc rgb '#1f77b4' notitle\n"
        "unset logscale\n";
}

}  // namespace

std::string robot_label(const sim::RobotConfig& robot) {
  if (robot.urdf == "embedded:panda") return "Franka Panda (embedded)";
  return std::filesystem::path(robot.urdf).stem().string();
}

std::vector<std::filesystem::path> write_run_plots(const std::vector<sim::PeriodRecord>& records,
                                                   const sim::World& world,
                                                   const sim::Scenario& scenario,
                                                   const sim::RunSummary& summary,
                                                   const std::filesystem::path& dir,
                                                   std::string& message) {
  std::vector<std::filesystem::path> written;
  if (!gnuplot_available()) {
    message = "gnuplot not found: no plots written (scripts/install-deps.sh installs it)";
    return written;
  }
  const double magnification = lateral_magnification(summary);
  write_data(records, world, magnification, dir);
  // gnuplot's single-quoted strings end at a quote: the scenario's name may hold one.
  std::string title = scenario.name + " on " + robot_label(scenario.robot) + ", " +
                      summary.controller + " controller";
  std::replace(title.begin(), title.end(), '\'', '`');

  std::ostringstream gp;
  gp << "set terminal svg size 1000,900 dynamic background rgb 'white' font 'sans,12'\n"
        "set datafile missing 'nan'\n";
  path_plots(gp, title, magnification, summary.settling_time);
  error_plots(gp, records, summary, title);
  const bool timed = std::any_of(records.begin(), records.end(),
                                 [](const sim::PeriodRecord& r) { return r.solve_time > 0.0; });
  std::filesystem::remove(dir / "solve_time.svg");  // a stale one from an earlier timed run
  if (summary.controller == "ppfc" && timed) solve_time_plot(gp, records, summary, title, dir);
  if (!run_gnuplot(dir, "plots.gp", gp.str(), message)) return written;
  for (const char* f : {"path.svg", "path_error.svg", "errors.svg", "solve_time.svg"}) {
    if (std::filesystem::exists(dir / f)) written.push_back(dir / f);
  }
  return written;
}

}  // namespace ppfc::plot
