// ppfc.campaign's C++ half: one randomised run (sim::run_campaign_run, a function of
// (seed, index) only) and the campaign's tables from a list of runs. CampaignRun pickles
// (every field), so Dask workers in other processes can return them
// (python/ppfc/_campaign.py spreads the runs over a client).
#include <pybind11/stl.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/sim/campaign.hpp"
#include "ppfc/sim/scenario.hpp"

namespace ppfc::python {

namespace {

template <class V>
void visit(sim::Statistic& s, V& v) {
  v(s.rms), v(s.mean), v(s.std), v(s.max_abs), v(s.p99), v(s.median), v(s.count);
}

// Every field of a RunSummary, once: the pickled state is this sequence.
template <class V>
void visit(sim::RunSummary& s, V& v) {
  v(s.scenario), v(s.controller), v(s.solver), v(s.formulation), v(s.completed), v(s.outcome);
  v(s.outcome_detail), v(s.duration), v(s.periods), v(s.settling_time), v(s.path_length);
  v(s.progress), visit(s.lateral_error_mm, v), visit(s.axis_error_deg, v);
  visit(s.height_error_mm, v), visit(s.solve_time_ms, v), v(s.control_period_ms);
  v(s.solves_over_period), visit(s.tool_speed_mm_s, v), visit(s.tool_speed_error_mm_s, v);
  visit(s.arc_length_rate_mm_s, v), visit(s.iterations, v), visit(s.outer_iterations, v);
  v(s.solve_phase_ms), v(s.solver_counters), v(s.v_d_mm_s), v(s.desired_height_mm);
  v(s.solver_failures), v(s.modes), v(s.limited_commands), v(s.jerk_limited_commands);
  v(s.min_joint_margin);
  v(s.joint_limit_violations), v(s.velocity_limit_violations);
  v(s.acceleration_limit_violations), v(s.jerk_limit_violations), v(s.max_velocity_ratio);
  v(s.max_acceleration_ratio), v(s.max_jerk_ratio), v(s.undecoupled_periods);
  v(s.nonviable_periods), v(s.limit_active_periods), v(s.speed_capped_periods);
  v(s.saturated_commands), v(s.invalid_readings), v(s.late_solves), v(s.external_holds);
  v(s.faults), v(s.nonfinite_commands), v(s.machine), v(s.process_metrics);
  v(s.plant), v(s.controller_mode), visit(s.preparation_time_ms, v);
  v(s.plant_figures.torque_limit_violations), v(s.plant_figures.max_torque_ratio);
  v(s.plant_figures.torque_rate_limited), v(s.mean_command_delay_ms);
}

template <class V>
void visit(sim::CampaignRun& r, V& v) {
  v(r.index), v(r.seed), v(r.surface), v(r.translation_mm), v(r.rotation_deg);
  v(r.path_length_mm), v(r.faults), v(r.limit_binding), v(r.failure), v(r.message);
  v(r.started), visit(r.summary, v);
}

struct Writer {
  py::list state;
  template <class T>
  void operator()(const T& x) {
    state.append(py::cast(x));
  }
};

struct Reader {
  py::list state;
  std::size_t next = 0;
  template <class T>
  void operator()(T& x) {
    x = state[next++].cast<T>();
  }
};

sim::CampaignOptions campaign_options(const py::dict& d) {
  sim::CampaignOptions o;
  for (const auto& [key, value] : d) {
    const std::string k = key.cast<std::string>();
    if (k == "runs") {
      o.runs = value.cast<int>();
    } else if (k == "seed") {
      o.seed = value.cast<std::uint64_t>();
    } else if (k == "solver") {
      o.solver = value.cast<std::string>();
    } else if (k == "max_translation_mm") {
      o.max_translation_mm = value.cast<double>();
    } else if (k == "max_rotation_deg") {
      o.max_rotation_deg = value.cast<double>();
    } else if (k == "faults") {
      o.faults = value.cast<bool>();
    } else if (k == "segment_switching") {
      if (!value.is_none()) {
        o.segment_switching = sim::parse_enum<problems::SegmentSwitching>(value.cast<std::string>(),
                                                                          "segment_switching");
      }
    } else if (k == "robot_from") {
      if (!value.is_none()) o.robot_from = value.cast<sim::Scenario>();
    } else if (k == "limit_binding_share") {
      o.limit_binding_share = value.cast<double>();
    } else if (k == "max_duration") {
      o.max_duration = value.cast<double>();
    } else {
      throw py::type_error("campaign: unknown option \"" + k +
                           "\" (known: runs, seed, solver, max_translation_mm, "
                           "max_rotation_deg, faults, segment_switching, robot_from, "
                           "limit_binding_share, max_duration)");
    }
  }
  if (o.runs < 0) throw py::value_error("campaign: runs must be >= 0");
  return o;
}

}  // namespace

void bind_campaign(py::module_& m) {
  py::class_<sim::CampaignRun>(m, "CampaignRun",
                               "What was drawn for one campaign run, and how it went.")
      .def_readonly("index", &sim::CampaignRun::index)
      .def_readonly("seed", &sim::CampaignRun::seed)
      .def_readonly("surface", &sim::CampaignRun::surface)
      .def_readonly("translation_mm", &sim::CampaignRun::translation_mm)
      .def_readonly("rotation_deg", &sim::CampaignRun::rotation_deg)
      .def_readonly("path_length_mm", &sim::CampaignRun::path_length_mm)
      .def_readonly("faults", &sim::CampaignRun::faults)
      .def_readonly("limit_binding", &sim::CampaignRun::limit_binding)
      .def_readonly("failure", &sim::CampaignRun::failure)
      .def_readonly("message", &sim::CampaignRun::message)
      .def_readonly("started", &sim::CampaignRun::started)
      .def_property_readonly(
          "summary",
          [](const sim::CampaignRun& r) { return json_loads(sim::summary_json(r.summary)); },
          "The run's summary.json as a dict.")
      .def(py::pickle(
          [](const sim::CampaignRun& r) {
            Writer w;
            visit(const_cast<sim::CampaignRun&>(r), w);
            return w.state;
          },
          [](const py::list& state) {
            sim::CampaignRun r;
            Reader rd{state};
            visit(r, rd);
            if (rd.next != py::len(state)) throw py::value_error("CampaignRun: bad pickled state");
            return r;
          }));
  m.def(
      "campaign_run",
      [](const py::dict& options, int index) {
        const sim::CampaignOptions o = campaign_options(options);
        py::gil_scoped_release release;
        return sim::run_campaign_run(o, index);
      },
      py::arg("options"), py::arg("index"),
      "Draws and runs run `index` of a campaign (a function of options['seed'] and index "
      "only). options: the keywords of ppfc.campaign.");
  m.def(
      "campaign_tables",
      [](const std::vector<sim::CampaignRun>& runs, const py::dict& options) {
        const sim::CampaignOptions o = campaign_options(options);
        const sim::CampaignSummary s = sim::summarize(runs);
        py::dict d;
        d["csv"] = sim::campaign_csv(runs);
        d["json"] = sim::campaign_json(s, o);
        d["table"] = sim::campaign_table(s, o);
        return d;
      },
      py::arg("runs"), py::arg("options"),
      "campaign.csv, campaign.json and the printed table of a list of runs.");
  m.def(
      "campaign_replay",
      [](const py::dict& options, int index) {
        sim::CampaignRun drawn;
        return sim::random_scenario(campaign_options(options), index, drawn);
      },
      py::arg("options"), py::arg("index"), "The scenario of run `index` (to replay it).");
}

}  // namespace ppfc::python
