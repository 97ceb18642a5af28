#include "ppfc/plot/run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "ppfc/plot/gnuplot.hpp"

namespace ppfc::plot {

std::vector<std::filesystem::path> write_run_plots(const std::vector<sim::PeriodRecord>& records,
                                                   const sim::World& world,
                                                   const sim::RunSummary& summary,
                                                   const std::filesystem::path& dir,
                                                   std::string& message) {
  std::vector<std::filesystem::path> written;
  if (!gnuplot_available()) {
    message = "gnuplot not found: no plots written (scripts/install-deps.sh installs it)";
    return written;
  }
  // Plot data in one small file (gnuplot reads whitespace-separated columns).
  std::ostringstream data;
  data << std::setprecision(9);
  data << "# t px py pz pdx pdy pdz lateral_mm axis_deg height_true_mm height_meas_mm "
          "solve_ms tool_speed_mm_s arc_length_rate_mm_s\n";
  for (const auto& r : records) {
    data << r.time << ' ' << r.position.x() << ' ' << r.position.y() << ' ' << r.position.z() << ' '
         << r.desired_point.x() << ' ' << r.desired_point.y() << ' ' << r.desired_point.z() << ' '
         << 1e3 * r.lateral_error << ' ' << r.axis_error_deg << ' '
         << (std::isfinite(r.height_true) ? 1e3 * r.height_true : NAN) << ' '
         << (std::isfinite(r.height_measured) ? 1e3 * r.height_measured : NAN) << ' '
         << 1e3 * r.solve_time << ' ' << 1e3 * r.tool_speed << ' ' << 1e3 * r.arc_length_rate
         << '\n';
  }
  std::ostringstream pathdata;
  pathdata << std::setprecision(9);
  for (const auto& p : world.path.points())
    pathdata << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  const auto data_file = dir / "plot_data.txt";
  const auto path_file = dir / "plot_path.txt";
  sim::write_text_file(data_file, data.str());
  sim::write_text_file(path_file, pathdata.str());

  std::ostringstream gp;
  gp << "set terminal svg size 1000,900 dynamic background rgb 'white' font 'sans,12'\n"
        "set datafile missing 'nan'\n"
        "set output 'path.svg'\n"
        "set title 'Desired and executed tool path (top view, mm) - "
     << summary.controller
     << "'\n"
        "set xlabel 'x [mm]'\n"
        "set ylabel 'y [mm]'\n"
        "set size ratio -1\n"
        "set grid\n"
        "plot 'plot_path.txt' using ($1*1e3):($2*1e3) with lines lw 2 lc rgb '#999999' title "
        "'desired path', 'plot_data.txt' using ($2*1e3):($3*1e3) with lines lw 1 lc rgb '#d62728' "
        "title 'executed'\n"
        "set size noratio\n"
        "unset title\n"
        "set output 'errors.svg'\n"
        "set multiplot layout 4,1 title 'Errors over time ("
     << summary.controller << ", " << summary.solver
     << ")'\n"
        "set xlabel 'time [s]'\n"
        "set ylabel 'lateral error [mm]'\n"
        "plot 'plot_data.txt' using 1:8 with lines lc rgb '#1f77b4' notitle\n"
        "set ylabel 'axis misalignment [deg]'\n"
        "plot 'plot_data.txt' using 1:9 with lines lc rgb '#2ca02c' notitle\n"
        "set ylabel 'layer height [mm]'\n"
        "plot 'plot_data.txt' using 1:11 with lines lc rgb '#bbbbbb' title 'measured', '' using "
        "1:10 with lines lw 2 lc rgb '#d62728' title 'true', "
     << summary.desired_height_mm
     << " with lines dt 2 lc rgb 'black' title 'h_d'\n"
        "set ylabel 'speed [mm/s]'\n"
        "plot 'plot_data.txt' using 1:14 with lines lc rgb '#bbbbbb' title 'arc-length rate', '' "
        "using 1:13 with lines lw 2 lc rgb '#9467bd' title 'tool speed e_k . J_p q''', "
     << summary.v_d_mm_s
     << " with lines dt 2 lc rgb 'black' title 'v_d'\n"
        "unset multiplot\n";
  if (summary.controller == "ppfc") {
    gp << "set output 'solve_time.svg'\n"
          "set title 'OCP solve time per period ("
       << summary.solver
       << ")'\n"
          "set xlabel 'solve time [ms]'\n"
          "set ylabel 'periods'\n"
          "set style fill solid 0.6\n"
          "binwidth = "
       << std::max(1e-3, summary.solve_time_ms.max_abs / 60.0)
       << "\n"
          "bin(x) = binwidth * floor(x / binwidth) + binwidth / 2\n"
          "plot 'plot_data.txt' using (bin($12)):(1.0) smooth frequency with boxes lc rgb "
          "'#1f77b4' notitle\n";
  }
  if (!run_gnuplot(dir, "plots.gp", gp.str(), message)) return written;
  for (const char* f : {"path.svg", "errors.svg", "solve_time.svg"}) {
    if (std::filesystem::exists(dir / f)) written.push_back(dir / f);
  }
  return written;
}

}  // namespace ppfc::plot
