// The plots of `ppfc report`: SVG through gnuplot (ppfc/plot/gnuplot.hpp), each with
// its data and script under OUT/plot-data so that the folder can be moved or committed.
#include <cmath>

#include "ppfc/plot/gnuplot.hpp"
#include "report.hpp"

namespace ppfc::app::report {
namespace {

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

}  // namespace

void write_ocp_plots(const std::vector<OcpRow>& rows, const std::vector<int>& hps,
                     ReportOutput& output) {
  if (rows.empty()) return;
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
      if (plot(output.out, "solve_time_" + f, "OCP solve time, " + f + " formulation (median)",
               "solve time [ms]", true, time_series)) {
        output.written.push_back("solve_time_" + f + ".svg");
        output.md << "![solve time, " << f << "](solve_time_" << f << ".svg)\n\n";
      }
      if (plot(output.out, "iterations_" + f, "inner iterations per solve, " + f + " formulation",
               "inner iterations (mean)", true, iter_series)) {
        output.written.push_back("iterations_" + f + ".svg");
        output.md << "![iterations, " << f << "](iterations_" << f << ".svg)\n\n";
      }
    }
  } else {
    output.md << "(gnuplot not found: no plots)\n\n";
  }
}

}  // namespace ppfc::app::report
