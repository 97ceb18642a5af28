// The closed loop's scenario sections (docs/scenario.md): external_controller,
// controller, faults, sensor; strict, like the rest of scenario_reader.cpp.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "ppfc/sim/scenario.hpp"
#include "scenario_json.hpp"
#include "scenario_sections.hpp"

namespace ppfc::sim::detail {

// A kind that is not built in names a registered (plugin) controller: the ClosedLoop
// checks it and its params against RunOptions::external_controllers.
void read_external(Reader r, ExternalControllerConfig& c) {
  std::string kind = to_string(c.kind);
  r.string("kind", kind);
  if (const auto builtin = enum_from_name<ExternalControllerKind>(kind)) {
    c.kind = *builtin;
  } else if (kind.empty() || kind == "registered") {
    r.fail_at(r.child("kind"), "unknown value \"" + kind +
                                   "\" (known: " + enum_names<ExternalControllerKind>() +
                                   ", or a kind a plugin registers)");
  } else {
    c.kind = ExternalControllerKind::kRegistered;
    c.registered = kind;
  }
  if (const json* params = r.get("params")) {
    const std::string pp = r.child("params");
    if (c.kind != ExternalControllerKind::kRegistered) {
      r.fail_at(pp, "only for a registered (plugin) kind; \"" + kind + "\" has its own keys");
    }
    if (!params->is_object()) {
      r.fail_at(pp, "expected an object of numbers, got " + std::string(type_name(*params)));
    }
    c.params.clear();
    for (auto it = params->begin(); it != params->end(); ++it) {
      c.params[it.key()] = r.number_value(it.value(), pp + "." + it.key());
    }
  }
  r.number("k_h", c.k_h, kNonNegative, "must be >= 0");
  r.number("h_d", c.h_d, kNonNegative, "must be >= 0");
  r.number("k_i", c.k_i, kNonNegative, "must be >= 0 (0: the letter's proportional eq. 22)");
  r.number("integral_limit", c.integral_limit, kPositive, "must be > 0");
  r.number("stiffness", c.stiffness, kPositive, "must be > 0");
  r.number("desired_force", c.desired_force, kNonNegative, "must be >= 0");
  r.number("gain", c.gain, kNonNegative, "must be >= 0");
  r.number("noise", c.noise, kNonNegative, "must be >= 0");
  r.number("max_speed", c.max_speed, kPositive, "must be > 0");
  r.number("max_reading_age", c.max_reading_age, kPositive, "must be > 0");
  r.number("outlier_gate", c.outlier_gate, kPositive, "must be > 0");
  r.finish();
}

void read_controller(Reader r, ControllerConfig& c) {
  r.choice("kind", c.kind);
  r.choice("mode", c.mode);
  r.choice("projection", c.projection);
  r.number("external_damping", c.external_damping, kNonNegative, "must be >= 0");
  r.number(
      "brake_fraction", c.brake_fraction, [](double x) { return x > 0.0 && x <= 1.0; },
      "must be in (0, 1]");
  r.number("stop_time", c.stop_time, kPositive, "must be > 0");
  r.number("stall_time", c.stall_time, kPositive, "must be > 0");
  r.number("held_drift", c.held_drift, kPositive, "must be > 0");
  r.number(
      "max_tool_speed_factor", c.max_tool_speed_factor, [](double x) { return x >= 1.0; },
      "must be >= 1 (a multiple of v_d)");
  r.number("max_lateral_error", c.max_lateral_error, kPositive, "must be > 0");
  r.number("position_gain", c.position_gain, kNonNegative, "must be >= 0");
  r.number("orientation_gain", c.orientation_gain, kNonNegative, "must be >= 0");
  r.number("tracking_damping", c.tracking_damping, kNonNegative, "must be >= 0");
  r.number("solve_deadline", c.solve_deadline, kNonNegative, "must be >= 0 (0: no deadline)");
  r.choice("deadline_clock", c.deadline_clock);
  r.finish();
}

// faults: [{"kind": name, "start": t0, "end": t1, "magnitude": m}, ...]
void read_faults(Reader& r, const json& v, std::vector<FaultWindow>& out) {
  const std::string p = r.child("faults");
  if (!v.is_array()) r.fail_at(p, "expected an array of {kind, start, end, magnitude}");
  out.clear();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string pi = p + "[" + std::to_string(i) + "]";
    if (!v[i].is_object()) {
      r.fail_at(pi, "expected an object, got " + std::string(type_name(v[i])));
    }
    Reader e(r.source(), v[i], pi);
    FaultWindow w;
    std::string kind;
    if (!e.has("kind")) e.fail_at(e.child("kind"), "required");
    e.string("kind", kind);
    try {
      w.kind = fault_kind_from_string(kind);
    } catch (const std::exception& ex) {
      e.fail_at(e.child("kind"), ex.what());
    }
    if (!e.has("start")) e.fail_at(e.child("start"), "required");
    if (!e.has("end")) e.fail_at(e.child("end"), "required");
    e.number("start", w.start, kNonNegative, "must be >= 0");
    e.number("end", w.end);
    if (!(w.end >= w.start)) {
      e.fail_at(e.child("end"),
                "must be >= start (" + Reader::repr(w.start) + "), got " + Reader::repr(w.end));
    }
    e.number("magnitude", w.magnitude, kNonNegative, "must be >= 0 (0: the default)");
    e.finish();
    out.push_back(w);
  }
}

void read_plant(Reader r, PlantConfig& c) {
  std::string kind = to_string(c.kind);
  r.string("kind", kind);
  c.kind = parse_enum<PlantKind>(kind, r.child("kind"));
  r.number("tool_mass", c.tool_mass, kNonNegative, "must be >= 0");
  r.number("payload_mass", c.payload_mass, kNonNegative, "must be >= 0");
  r.number("stiffness", c.stiffness, kNonNegative, "must be >= 0");
  r.number("damping", c.damping, kNonNegative, "must be >= 0");
  r.numbers("torque_limits", c.torque_limits);
  for (std::size_t i = 0; i < c.torque_limits.size(); ++i) {
    if (!(c.torque_limits[i] > 0.0)) {
      r.fail_at(r.child("torque_limits") + "[" + std::to_string(i) + "]",
                "must be > 0, got " + Reader::repr(c.torque_limits[i]));
    }
  }
  r.number("torque_rate_limit", c.torque_rate_limit, kPositive, "must be > 0");
  r.number("friction_scale", c.friction_scale, kNonNegative, "must be >= 0");
  r.boolean("friction_compensation", c.friction_compensation);
  if (r.has("friction_model_scale")) {
    double scale = 0.0;
    r.number("friction_model_scale", scale, kNonNegative, "must be >= 0");
    c.friction_model_scale = scale;
  }
  r.number("latency_periods", c.latency_periods, kNonNegative, "must be >= 0");
  r.number("noise_q", c.noise_q, kNonNegative, "must be >= 0");
  r.number("noise_qd", c.noise_qd, kNonNegative, "must be >= 0");
  r.unsigned64("seed", c.seed);
  r.finish();
}

void read_sensor(Reader r, SensorOptions& o) {
  r.number("noise_std", o.noise_std, kNonNegative, "must be >= 0");
  r.number("rate_hz", o.rate_hz, kNonNegative, "must be >= 0 (0: every call)");
  r.integer(
      "decimation", o.decimation, [](int x) { return x >= 1; }, "must be >= 1");
  r.number("min_range", o.min_range);
  r.number("max_range", o.max_range);
  if (!(o.min_range < o.max_range)) {
    r.fail_at(r.child("max_range"), "must be > min_range (" + Reader::repr(o.min_range) +
                                        "), got " + Reader::repr(o.max_range));
  }
  r.boolean("report_penetration", o.report_penetration);
  r.unsigned64("seed", o.seed);
  r.number("dropout_probability", o.dropout_probability, kProbability, "must be in [0, 1]");
  if (const json* w = r.get("dropout_windows")) {
    const std::string p = r.child("dropout_windows");
    if (!w->is_array()) r.fail_at(p, "expected an array of [t0, t1] pairs");
    o.dropout_windows.clear();
    for (std::size_t i = 0; i < w->size(); ++i) {
      const std::string pi = p + "[" + std::to_string(i) + "]";
      const auto x = r.numbers_value((*w)[i], pi);
      if (x.size() != 2) r.fail_at(pi, "expected [t0, t1]");
      if (x[1] < x[0]) r.fail_at(pi, "t1 must be >= t0");
      o.dropout_windows.emplace_back(x[0], x[1]);
    }
  }
  r.number("outlier_probability", o.outlier_probability, kProbability, "must be in [0, 1]");
  r.number("outlier_magnitude", o.outlier_magnitude, kNonNegative, "must be >= 0");
  r.finish();
}

}  // namespace ppfc::sim::detail
