// Output of a closed-loop run: CSV log, JSON summary, a readable table (the plots are drawn
// by the programs, apps/plot).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "ppfc/problems/path.hpp"
#include "ppfc/sim/closed_loop.hpp"

namespace ppfc::sim {

namespace {

std::filesystem::path temporary_name(const std::filesystem::path& file) {
  return file.string() + ".partial";
}

nlohmann::ordered_json stat_json(const Statistic& s) {
  return {{"rms", s.rms}, {"mean", s.mean},     {"std", s.std},    {"max", s.max_abs},
          {"p99", s.p99}, {"median", s.median}, {"count", s.count}};
}

}  // namespace

// RFC 4180 field: quoted when it holds a separator, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  const auto tmp = temporary_name(file);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(file.string() + ": cannot be written");
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(file.string() + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(file.string() + ": cannot be written (" + ec.message() + ")");
  }
}

void write_records_csv(const std::vector<PeriodRecord>& records,
                       const std::filesystem::path& file) {
  std::ostringstream os;
  os << std::setprecision(10);
  const int n = records.empty() ? 0 : static_cast<int>(records.front().q.size());
  os << "time";
  for (int a = 1; a <= n; ++a) os << ",q" << a;
  for (int a = 1; a <= n; ++a) os << ",qd" << a;
  os << ",px,py,pz,nx,ny,nz,pdx,pdy,pdz,ndx,ndy,ndz,segment,lambda,arc_length,height_valid,"
        "height_measured,height_true,lateral_error,axis_error_deg,height_error,tool_speed,"
        "arc_length_rate,solve_time,iterations,outer_iterations,status,mode,limited_joints,normal_"
        "velocity,"
        "fault,event";
  const bool delay = !records.empty() && std::isfinite(records.front().command_delay);
  os << (delay ? ",command_delay\n" : "\n");
  for (const auto& r : records) {
    os << r.time;
    for (int a = 0; a < n; ++a) os << ',' << r.q[a];
    for (int a = 0; a < n; ++a) os << ',' << r.qd[a];
    for (const auto* v : {&r.position, &r.axis, &r.desired_point, &r.desired_axis}) {
      os << ',' << (*v)[0] << ',' << (*v)[1] << ',' << (*v)[2];
    }
    os << ',' << r.segment << ',' << r.lambda << ',' << r.arc_length << ','
       << (r.height_valid ? 1 : 0) << ',' << r.height_measured << ',' << r.height_true << ','
       << r.lateral_error << ',' << r.axis_error_deg << ',' << r.height_error << ',' << r.tool_speed
       << ',' << r.arc_length_rate << ',' << r.solve_time << ',' << r.iterations << ','
       << r.outer_iterations << ',' << r.solve_status << ',' << control::to_string(r.mode) << ','
       << r.limited_joints << ',' << r.normal_velocity << ',' << csv_field(r.fault) << ','
       << csv_field(r.event);
    if (delay) os << ',' << r.command_delay;
    os << '\n';
  }
  write_text_file(file, os.str());
}

std::string summary_json(const RunSummary& s) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["controller"] = s.controller;
  j["solver"] = s.solver;
  j["formulation"] = s.formulation;
  j["completed"] = s.completed;
  j["outcome"] = s.outcome;
  j["outcome_detail"] = s.outcome_detail;
  j["duration_s"] = s.duration;
  j["periods"] = s.periods;
  j["settling_time_s"] = s.settling_time;
  j["path_length_m"] = s.path_length;
  j["progress_m"] = s.progress;
  j["lateral_error_mm"] = stat_json(s.lateral_error_mm);
  j["axis_misalignment_deg"] = stat_json(s.axis_error_deg);
  j["layer_height_error_mm"] = stat_json(s.height_error_mm);
  j["desired_speed_mm_s"] = s.v_d_mm_s;
  j["tool_speed_mm_s"] = stat_json(s.tool_speed_mm_s);
  j["tool_speed_error_mm_s"] = stat_json(s.tool_speed_error_mm_s);
  j["arc_length_rate_mm_s"] = stat_json(s.arc_length_rate_mm_s);
  j["speed_window"] = speed_window_description();
  j["desired_layer_height_mm"] = s.desired_height_mm;
  j["controller_mode"] = s.controller_mode;
  j["solve_time_ms"] = stat_json(s.solve_time_ms);
  if (s.controller_mode == "rti") j["preparation_time_ms"] = stat_json(s.preparation_time_ms);
  j["control_period_ms"] = s.control_period_ms;
  j["solves_over_period"] = s.solves_over_period;
  j["iterations"] = stat_json(s.iterations);
  j["outer_iterations"] = stat_json(s.outer_iterations);
  if (!s.solve_phase_ms.empty()) j["solve_phase_ms_mean"] = s.solve_phase_ms;
  if (!s.solver_counters.empty()) j["solver_counters_mean"] = s.solver_counters;
  j["solver_failures"] = s.solver_failures;
  j["modes"] = s.modes;
  j["limited_commands"] = s.limited_commands;
  j["jerk_limited_commands"] = s.jerk_limited_commands;
  j["min_joint_limit_margin_rad"] = s.min_joint_margin;
  j["joint_limit_violations"] = s.joint_limit_violations;
  j["velocity_limit_violations"] = s.velocity_limit_violations;
  j["acceleration_limit_violations"] = s.acceleration_limit_violations;
  j["jerk_limit_violations"] = s.jerk_limit_violations;
  j["max_velocity_ratio"] = s.max_velocity_ratio;
  j["max_acceleration_ratio"] = s.max_acceleration_ratio;
  j["max_jerk_ratio"] = s.max_jerk_ratio;
  j["undecoupled_periods"] = s.undecoupled_periods;
  j["nonviable_periods"] = s.nonviable_periods;
  j["limit_active_periods"] = s.limit_active_periods;
  j["speed_capped_periods"] = s.speed_capped_periods;
  j["robot_velocity_saturations"] = s.saturated_commands;
  j["invalid_sensor_readings"] = s.invalid_readings;
  j["late_solves"] = s.late_solves;
  j["external_controller_holds"] = s.external_holds;
  j["nonfinite_commands"] = s.nonfinite_commands;
  j["faults_injected_periods"] = s.faults;
  j["machine"] = s.machine;
  if (!s.process_metrics.empty()) j["process_metrics"] = s.process_metrics;
  if (s.plant != "kinematic") {
    j["plant"] = {{"kind", s.plant},
                  {"torque_limit_violations", s.plant_figures.torque_limit_violations},
                  {"max_torque_ratio", s.plant_figures.max_torque_ratio},
                  {"torque_rate_limited", s.plant_figures.torque_rate_limited},
                  {"mean_command_delay_ms", s.mean_command_delay_ms}};
  }
  return j.dump(2) + "\n";
}

std::string summary_table(const RunSummary& s) {
  std::ostringstream os;
  os << std::fixed;
  os << "scenario " << s.scenario << " | controller " << s.controller << " | solver " << s.solver
     << " (" << s.formulation << ")\n";
  os << "path " << std::setprecision(1) << 1e3 * s.progress << " of " << 1e3 * s.path_length
     << " mm in " << std::setprecision(2) << s.duration << " s (" << s.periods
     << " periods): " << (s.completed ? "completed" : "NOT completed: " + s.outcome) << "\n";
  if (!s.completed) os << "  " << s.outcome_detail << "\n";
  os << "statistics after a settling phase of " << s.settling_time << " s\n\n";
  os << std::left << std::setw(30) << "" << std::right << std::setw(11) << "RMS" << std::setw(11)
     << "std" << std::setw(11) << "max" << std::setw(11) << "mean"
     << "\n";
  auto row = [&](const std::string& name, const Statistic& st, int prec) {
    if (st.count == 0) {
      os << std::left << std::setw(30) << name << std::right << std::setw(11) << "n/a"
         << "  (no valid sample)\n";
      return;
    }
    os << std::left << std::setw(30) << name << std::right << std::setprecision(prec)
       << std::setw(11) << st.rms << std::setw(11) << st.std << std::setw(11) << st.max_abs
       << std::setw(11) << st.mean << "\n";
  };
  row("lateral error [mm]", s.lateral_error_mm, 4);
  row("axis misalignment [deg]", s.axis_error_deg, 4);
  row("layer height error [mm]", s.height_error_mm, 4);
  row("tool speed along path [mm/s]", s.tool_speed_mm_s, 3);
  row("  minus v_d [mm/s]", s.tool_speed_error_mm_s, 3);
  row("arc-length rate [mm/s]", s.arc_length_rate_mm_s, 3);
  os << std::left << std::setw(30) << "  desired speed v_d [mm/s]" << std::right
     << std::setprecision(3) << std::setw(11) << s.v_d_mm_s << "\n";
  if (s.controller == "ppfc") {
    const bool rti = s.controller_mode == "rti";
    os << (rti ? "\nRTI feedback latency [ms]: median " : "\nsolve time [ms]: median ")
       << std::setprecision(3) << s.solve_time_ms.median << ", mean " << s.solve_time_ms.mean
       << ", std " << s.solve_time_ms.std << ", p99 " << s.solve_time_ms.p99 << ", max "
       << s.solve_time_ms.max_abs << "  (" << s.machine << ")\n";
    if (rti) {
      os << "RTI preparation [ms]: median " << std::setprecision(3) << s.preparation_time_ms.median
         << ", mean " << s.preparation_time_ms.mean << ", p99 " << s.preparation_time_ms.p99
         << ", max " << s.preparation_time_ms.max_abs << "\n";
    }
    if (s.solves_over_period > 0) {
      os << "solves over the " << std::setprecision(3) << s.control_period_ms
         << " ms control period: " << s.solves_over_period << " of " << s.solve_time_ms.count
         << "\n";
    }
    os << "iterations per period: mean " << std::setprecision(2) << s.iterations.mean << ", max "
       << std::setprecision(0) << s.iterations.max_abs << "; Algorithm 2 outer iterations: mean "
       << std::setprecision(2) << s.outer_iterations.mean << ", max " << std::setprecision(0)
       << s.outer_iterations.max_abs << "\n";
    if (!s.solve_phase_ms.empty()) {
      os << "solve time by phase [ms, mean]:";
      for (const auto& [name, v] : s.solve_phase_ms)
        os << " " << name << " " << std::setprecision(3) << v;
      os << "\n";
    }
    os << "solver failures: " << s.solver_failures;
    if (s.late_solves > 0) os << " (late: " << s.late_solves << ")";
    os << "\n";
  }
  if (!s.faults.empty()) {
    os << "injected faults (periods):";
    for (const auto& [k, v] : s.faults) os << " " << k << " " << v;
    os << "\n";
  }
  if (s.external_holds > 0 || s.invalid_readings > 0) {
    os << "external controller held " << s.external_holds << " periods (invalid readings "
       << s.invalid_readings << ")\n";
  }
  os << "modes:";
  for (const auto& [k, v] : s.modes) os << " " << k << " " << v;
  os << "\nminimum joint-limit margin " << std::setprecision(4) << s.min_joint_margin
     << " rad, joint-limit violations " << s.joint_limit_violations
     << ", commands limited for safety " << s.limited_commands << " (by the jerk bound "
     << s.jerk_limited_commands << ")\n";
  os << "limit violations (1 ms samples): position " << s.joint_limit_violations << ", velocity "
     << s.velocity_limit_violations << ", acceleration " << s.acceleration_limit_violations
     << ", jerk " << s.jerk_limit_violations << "; peak / limit: velocity " << std::setprecision(3)
     << s.max_velocity_ratio << ", acceleration " << s.max_acceleration_ratio << ", jerk "
     << s.max_jerk_ratio << "\n";
  if (s.limit_active_periods > 0) {
    os << "a limit was active in " << s.limit_active_periods << " of " << s.periods
       << " periods (within 5 mrad of a position limit or at 98 % of a rate limit)\n";
  }
  if (s.speed_capped_periods > 0) {
    os << "the command was slowed to the tool speed cap in " << s.speed_capped_periods
       << " periods\n";
  }
  if (s.undecoupled_periods > 0 || s.nonviable_periods > 0) {
    os << "normal velocity not kept at a limit in " << s.undecoupled_periods
       << " periods; a joint unable to stop in range in " << s.nonviable_periods << "\n";
  }
  if (!s.process_metrics.empty()) {
    os << "\nprocess metrics:\n";
    for (const auto& [k, v] : s.process_metrics) {
      os << "  " << std::left << std::setw(34) << k << std::right << std::setprecision(4)
         << std::setw(12) << v << "\n";
    }
  }
  return os.str();
}

std::string machine_description() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown CPU";
}

}  // namespace ppfc::sim
